"""Targets: a folder of Jinja2 templates plus a short description, ``target.toml``.

The description names the paper's three templates (controller, state, transition), the files to
render (``[[output]]``: template, output path, ``user_owned`` for generation-gap files created
once), a folder of static files copied verbatim, the condition translator to use, the build
command and how to run the built program. Built-in targets live in ``fsc/codegen/templates/``;
a user's own folder is named with ``--target DIR`` or by the platform profile.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from fsc.errors import FscError

BUILTIN_DIR = Path(__file__).parent / "templates"
"""Built-in target folders (named so that the package data pattern ``templates/**/*`` ships
them in a wheel)."""


class CodegenError(FscError):
    """Code generation refused: a bad target, an id that cannot become a name, a condition the
    target cannot translate. Carries the diagnostics when there are several."""

    def __init__(self, message: str, diagnostics: list | None = None) -> None:
        super().__init__(message)
        self.diagnostics = list(diagnostics or [])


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
        data = tomllib.loads(description.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise CodegenError(f"{description}: {exc}") from None
    return _target_from(data, folder, description)


def _target_from(data: dict, folder: Path, description: Path) -> Target:
    def need(key: str, kind: type):
        value = data.get(key)
        if not isinstance(value, kind):
            raise CodegenError(f"{description}: '{key}' must be a {kind.__name__}")
        return value

    templates = need("templates", dict)
    missing = [k for k in ("controller", "state", "transition") if k not in templates]
    if missing:
        raise CodegenError(f"{description}: [templates] lacks {', '.join(missing)}")
    outputs = []
    for i, entry in enumerate(need("output", list), 1):
        if not isinstance(entry, dict) or not {"template", "path"} <= entry.keys():
            raise CodegenError(f"{description}: [[output]] #{i} needs 'template' and 'path'")
        outputs.append(Output(str(entry["template"]), str(entry["path"]),
                              bool(entry.get("user_owned", False))))
    for name in list(templates.values()) + [o.template for o in outputs]:
        if not (folder / name).is_file():
            raise CodegenError(f"{description}: template {name!r} not found in {folder}")
    conditions = need("conditions", str)
    if conditions not in ("cpp", "python"):
        raise CodegenError(f"{description}: 'conditions' must be \"cpp\" or \"python\"")
    static = data.get("static")
    run = data.get("run", [])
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
