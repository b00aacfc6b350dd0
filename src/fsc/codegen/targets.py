"""Targets: a folder of Jinja2 templates plus a short description, ``target.toml``.

The description names the paper's three templates (controller, state, transition), the files to
render (``[[output]]``: template, output path, ``user_owned`` for generation-gap files created
once), a folder of static files copied verbatim, the condition translator to use, the build
command and how to run the built program. Built-in targets live in ``fsc/codegen/templates/``;
a user's own folder is named with ``--target DIR`` or by the platform profile.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import jinja2

from fsc.errors import DesignLoadError, FscError
from fsc.platform.profile import ProfileError, _KeyLines, load_toml

BUILTIN_DIR = Path(__file__).parent / "templates"
"""Built-in target folders (named so that the package data pattern ``templates/**/*`` ships
them in a wheel)."""


class CodegenError(FscError):
    """Code generation refused: a bad target, an id that cannot become a name, a condition the
    target cannot translate. Carries the diagnostics when there are several, and the place
    (``file``, ``line``, ``column``) when the fault is in a file such as ``target.toml``."""

    def __init__(self, message: str, diagnostics: list | None = None, *,
                 file: str | None = None, line: int | None = None,
                 column: int | None = None) -> None:
        super().__init__(message)
        self.message, self.diagnostics = message, list(diagnostics or [])
        self.file, self.line, self.column = file, line, column

    # "FILE:LINE:COL: message" when located, as a design file's errors read
    __str__ = DesignLoadError.__str__


@dataclass(frozen=True)
class Output:
    template: str
    path: str
    """Output path relative to the output folder; itself a template (``{{ actions_header }}``)."""
    user_owned: bool = False


@dataclass(frozen=True)
class Target:
    name: str
    folder: Path
    description: str
    conditions: str
    """Which condition translator: ``"cpp"`` or ``"python"``."""
    keywords: str
    templates: dict[str, str]
    outputs: tuple[Output, ...]
    static: Path | None = None
    build: str = "make"
    run: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict, compare=False)


def builtin_target_names() -> list[str]:
    return sorted(p.name for p in BUILTIN_DIR.iterdir() if (p / "target.toml").is_file())


def load_target(ref: str | Path, *, base: Path | None = None) -> Target:
    """A built-in target by name (``cpp``, ``python``) or a folder (relative to ``base``)."""
    ref_text = str(ref)
    if ref_text in builtin_target_names():
        folder = BUILTIN_DIR / ref_text
    else:
        folder = Path(ref_text)
        if not folder.is_absolute() and base is not None:
            folder = base / folder
        if not (folder / "target.toml").is_file():
            known = ", ".join(builtin_target_names())
            raise CodegenError(
                f"target {ref_text!r}: neither a built-in target ({known}) nor a folder with a "
                f"target.toml (looked in {folder})")
    description = folder / "target.toml"
    try:
        text = description.read_text(encoding="utf-8")
        data = load_toml(text, str(description))
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise CodegenError(f"cannot read: {reason}", file=str(description)) from None
    except ProfileError as exc:  # a syntax error at its line, or nesting too deep
        raise CodegenError(exc.message, file=exc.file, line=exc.line,
                           column=exc.column) from None
    return _target_from(data, folder, description, _KeyLines(text))


def _target_from(data: dict, folder: Path, description: Path, keys: _KeyLines) -> Target:
    def fail(key: tuple[str, ...], message: str) -> CodegenError:
        line, column = keys.find(key)
        return CodegenError(message, file=str(description), line=line, column=column)

    def need(key: str, kind: type):
        value = data.get(key)
        if not isinstance(value, kind):
            raise fail((key,), f"'{key}' must be a {kind.__name__}")
        return value

    templates = need("templates", dict)
    missing = [k for k in ("controller", "state", "transition") if k not in templates]
    if missing:
        raise fail(("templates",), f"[templates] lacks {', '.join(missing)}")
    outputs = []
    for i, entry in enumerate(need("output", list), 1):
        if not isinstance(entry, dict) or not {"template", "path"} <= entry.keys():
            raise fail(("output",), f"[[output]] #{i} needs 'template' and 'path'")
        outputs.append(Output(str(entry["template"]), str(entry["path"]),
                              bool(entry.get("user_owned", False))))
    named = [(("templates", k), v) for k, v in templates.items()] + \
        [(("output",), o.template) for o in outputs]
    for key, name in named:
        if not (folder / name).is_file():
            raise fail(key, f"template {name!r} not found in {folder}")
    conditions = need("conditions", str)
    if conditions not in ("cpp", "python"):
        raise fail(("conditions",), "'conditions' must be \"cpp\" or \"python\"")
    static = data.get("static")
    run = data.get("run", [])
    # the short templates of target.toml are checked now, so a mistake in one is an error at
    # its line when the target is loaded, not a crash when the build starts
    strings = [(("build",), data.get("build", "make"))] + [(("run",), a) for a in run] + \
        [(("output",), o.path) for o in outputs]
    for key, text in strings:
        try:
            jinja2.Environment().parse(str(text))
        except jinja2.TemplateSyntaxError as exc:
            raise fail(key, f"'{key[0]}' {str(text)!r} is not a valid template: "
                       f"{exc.message}") from None
    known = {"name", "description", "conditions", "keywords", "templates", "output", "static",
             "build", "run"}
    return Target(
        name=str(data.get("name", folder.name)),
        folder=folder,
        description=str(data.get("description", "")),
        conditions=conditions,
        keywords=str(data.get("keywords", conditions)),
        templates={k: str(v) for k, v in templates.items()},
        outputs=tuple(outputs),
        static=(folder / static) if static else None,
        build=str(data.get("build", "make")),
        run=tuple(str(a) for a in run),
        extra={k: v for k, v in data.items() if k not in known},
    )
