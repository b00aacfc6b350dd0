"""The code-generation pipeline: prepare (open and check the design, choose target and output
folder), generate, and the build command, as ``fsc generate``/``fsc build`` and the designer's
Build panel run them.

Failures raise :class:`Stop` with the lines to show and whether the input was unusable (an
unreadable design, target or output folder) or the design has errors.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fsc.app.design import open_design
from fsc.diagnostics import Diagnostic, error
from fsc.errors import (
    DesignLoadError,
    FscError,
    error_message,
    error_place,
    not_a_folder,
    os_reason,
)
from fsc.model import Machine

if TYPE_CHECKING:
    from fsc.codegen import CodegenError, GenerateResult
    from fsc.codegen.targets import Target


class Stop(FscError):
    """Generation cannot go on: the lines that say why; ``unusable`` when the input (design
    file, target, output folder) cannot be used, else the design has errors."""

    def __init__(self, lines: list[str], *, unusable: bool) -> None:
        super().__init__("\n".join(lines))
        self.lines = lines
        self.unusable = unusable


@dataclass
class Prepared:
    machine: Machine
    profile: Any
    target: Target
    outdir: Path
    design: Path
    warnings: list[Diagnostic]
    profile_target: bool = False
    """True when the target is the profile's own, so the profile's build command applies."""


def prepare(file: str | Path, target_ref: str | None = None, outdir: str | Path | None = None
            ) -> Prepared:
    """Open and check the design, choose target and output folder; :class:`Stop` on failure.

    The target is ``target_ref``, else the profile's, else ``cpp``; the output folder is
    ``outdir``, else the profile's ``output`` (relative to the design; for the profile's own
    target), else ``FILE-TARGET`` beside the design."""
    from fsc.codegen import load_target

    file = str(file)
    design = Path(file)
    try:
        opened = open_design(design)
    except DesignLoadError as exc:
        raise Stop([error(exc.message, file=exc.file or file, line=exc.line,
                          column=exc.column).format()], unusable=True) from None
    if not opened.ok:
        raise Stop([d.format() for d in opened.refusal()], unusable=False)
    profile = opened.profile
    base = Path(getattr(profile, "path", None) or design).parent if profile else design.parent
    ref = target_ref or getattr(profile, "target", None) or "cpp"
    try:
        target = load_target(ref, base=Path.cwd() if target_ref else base)
    except FscError as exc:
        raise Stop([_target_problem(exc, profile if not target_ref else None)],
                   unusable=True) from None
    if outdir is None:
        # the profile's folder is for the profile's target: another target must not mix in
        output = getattr(profile, "output", None) if not target_ref else None
        if output:
            _inside_design_folder(profile, design, output, ("codegen", "output"))
        outdir = str(design.parent / output) if output else \
            str(design.parent / f"{design.stem}-{target.name}")
    build_dir = getattr(profile, "build_dir", None)
    if build_dir and not target_ref:
        _inside_design_folder(profile, design, build_dir, ("build", "cwd"))
    problem = not_a_folder(outdir)
    if problem:
        raise Stop([f"error: cannot generate into {outdir}: {problem}"], unusable=True)
    # a target that keeps the design's structure (cabsl: an include is an option call) gets
    # the design as written, every other one the runnable, flattened machine
    machine = opened.as_read if target.extra.get("design") == "as-written" else opened.machine
    return Prepared(machine, profile, target, Path(outdir), design, opened.warnings,
                    profile_target=profile is not None and not target_ref)


def _inside_design_folder(profile: Any, design: Path, folder: str, key: tuple[str, str]
                          ) -> None:
    """A profile may write and build only inside the design's folder: someone else's profile
    must not aim the generator at ``../../.ssh``. The user can, with ``-o`` on the command
    line."""
    root = design.parent.resolve()
    if (root / folder).resolve().is_relative_to(root):
        return
    message = (f"the profile's {'.'.join(key)} {folder!r} leads outside the design's folder "
               f"{root}; a profile may only name a folder inside it (give -o OUTDIR to "
               "generate elsewhere)")
    raise Stop([_at_profile_key(profile, key, message)], unusable=True)


def _at_profile_key(profile: Any, key: tuple[str, ...], message: str) -> str:
    """``PROFILE:LINE:COL: error: message`` at the line of ``key`` in a user's profile."""
    path = getattr(profile, "path", None)
    line = column = None
    if path is not None and not profile.builtin:
        from fsc.platform.profile import _KeyLines

        try:
            line, column = _KeyLines(Path(path).read_text("utf-8")).find(key)
        except (OSError, UnicodeDecodeError):  # changed since it was read: name the file only
            pass
    return error(message, file=str(path) if path else None, line=line, column=column).format()


def _target_problem(exc: FscError, profile: Any) -> str:
    """The one line for a target that cannot be loaded: at the line of its ``target.toml``
    when the fault is there, else at the profile's ``target =`` line when the profile named
    it, else unlocated."""
    if error_place(exc)[0]:
        return _located(exc)
    message = error_message(exc)
    path = getattr(profile, "path", None)
    if path is not None and not profile.builtin:
        from fsc.platform.profile import _KeyLines

        try:
            text = Path(path).read_text("utf-8")
        except (OSError, UnicodeDecodeError):  # changed since it was read: name the file only
            line, column = None, None
        else:
            line, column = _KeyLines(text).find(("codegen", "target"))
        return error(message, file=str(path), line=line, column=column).format()
    return error(message).format()


def _located(exc: BaseException) -> str:
    """``FILE:LINE:COL: error: message`` for an error that knows its file."""
    file, line, column = error_place(exc)
    return error(error_message(exc), file=file, line=line, column=column).format()


def refused(exc: CodegenError, prepared: Prepared) -> Stop:
    """A CodegenError as a Stop: the design's diagnostics, or the template's (or
    target.toml's) own mistake at its line there, not at the design."""
    lines = [d.at(str(prepared.design)).format() for d in exc.diagnostics] or \
        [_located(exc) if exc.file else f"{prepared.design}: error: {exc}"]
    return Stop(lines, unusable=False)


def generate(prepared: Prepared) -> GenerateResult:
    """Write the code; :class:`Stop` when the generator refuses or the folder is unwritable."""
    from fsc.codegen import CodegenError
    from fsc.codegen import generate as generate_code

    try:
        return generate_code(prepared.machine, prepared.target, prepared.outdir,
                             design_path=prepared.design, profile=prepared.profile)
    except CodegenError as exc:
        raise refused(exc, prepared) from None
    except OSError as exc:  # a read-only or vanished output folder, a full disk
        where = exc.filename or prepared.outdir
        raise Stop([f"error: cannot write into {prepared.outdir}: "
                    f"{os_reason(exc, where)}"], unusable=True) from None


def foreign_files(prepared: Prepared) -> list[Path]:
    """Files generation would replace that fsc did not write: their first line is neither a
    "generated from ... by fsc" header nor the first line fsc writes there (a runtime's).
    :class:`Stop` when a template cannot be rendered to compare."""
    from fsc.codegen import CodegenError
    from fsc.codegen.generator import render_outputs

    try:
        _, rendered = render_outputs(prepared.machine, prepared.target, prepared.outdir,
                                     profile=prepared.profile, design_path=prepared.design)
    except CodegenError as exc:  # rendering to compare: a template mistake shows here
        raise refused(exc, prepared) from None
    planned = [(prepared.outdir / relative, text.encode("utf-8"))
               for relative, text, user_owned in rendered if not user_owned]
    static = prepared.target.static
    if static is not None and static.is_dir():
        planned += [(prepared.outdir / source.relative_to(static), source.read_bytes())
                    for source in sorted(static.rglob("*")) if source.is_file()]
    foreign = []
    for path, data in planned:
        if not path.is_file():
            continue
        with open(path, "rb") as existing:
            first = existing.readline()
        if first not in (data.split(b"\n", 1)[0] + b"\n", data) and not GENERATED.search(first):
            foreign.append(path)
    return foreign


GENERATED = re.compile(rb"generated from .* by fsc\b")
"""The header of every generated file (whichever design it was generated from)."""


def report(result: GenerateResult) -> str:
    """One line on what generation did."""
    parts = [f"{len(result.written)} written", f"{len(result.unchanged)} unchanged"]
    if result.kept:
        parts.append(f"{len(result.kept)} yours, kept ({', '.join(p.name for p in result.kept)})")
    return f"generated {result.target.name} code in {result.outdir}: {', '.join(parts)}"


def build_command_origin(prepared: Prepared, override: str | None = None) -> str:
    """Where the build command comes from, said before it runs: a profile's command is code
    from whoever wrote the profile."""
    if override:
        return "--command"
    profile = prepared.profile if prepared.profile_target else None
    if profile is not None and getattr(profile, "build_command", None):
        where = "built-in" if profile.builtin else str(profile.path)
        return f"[build] command of platform profile {profile.name!r} ({where})"
    return f"the {prepared.target.name} target's build command"


def build_command(prepared: Prepared, result: GenerateResult, override: str | None = None
                  ) -> tuple[str, Path]:
    """(shell command, working folder) for the build: ``override``, else the profile's
    ``[build] command`` (when the target is the profile's own), else the target's; in the
    profile's build folder (relative to the design), else the output folder."""
    from fsc.codegen.environment import fill_placeholders, render_string

    profile = prepared.profile if prepared.profile_target else None
    values = dict(result.view, python=sys.executable)
    given = override or getattr(profile, "build_command", None)
    if given:  # a profile's or the user's command line: only {{ program }} and the like
        command = fill_placeholders(given, values)
    else:  # the target's own, a (sandboxed) template of its target.toml
        command = render_string(result.target.folder, result.target.build, values)
    cwd = result.outdir
    build_dir = getattr(profile, "build_dir", None)
    if build_dir:
        cwd = prepared.design.parent / build_dir
    return command, Path(cwd)
