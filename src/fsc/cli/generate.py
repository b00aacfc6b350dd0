"""``fsc generate FILE [--target cpp|python|DIR] [-o OUTDIR]``: generate code (SPEC section 6).

The target is ``--target``, else the platform profile's, else ``cpp``; the output folder is
``-o``, else the profile's ``output`` (relative to the design; for the profile's own target),
else ``FILE-TARGET`` beside the design. The design is checked first: errors stop generation
(exit 1); an unusable file, target or output folder exits 2.
User-owned files (actions, Makefile) that exist already are kept (generation gap). A file in
the output folder that fsc did not write (its first line is not the one fsc would write, as
with ``-o .`` beside the user's own ``main.py``) is never replaced without ``--force``.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from fsc.cli.common import (
    CONTEXT_SETTINGS,
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_UNUSABLE,
    error_message,
    error_place,
    not_a_folder,
    os_reason,
)
from fsc.diagnostics import Diagnostic, error, sort_key
from fsc.errors import DesignLoadError, FscError
from fsc.model import Machine

__all__ = ["EXIT_ERRORS", "EXIT_OK", "EXIT_UNUSABLE", "Prepared", "Stop", "command",
           "generate_or_exit", "prepare", "report", "run_generate"]


class Stop(Exception):
    """Generation cannot go on: the exit status and the lines that say why."""

    def __init__(self, status: int, lines: list[str]) -> None:
        super().__init__("\n".join(lines))
        self.status = status
        self.lines = lines


@dataclass
class Prepared:
    machine: Machine
    profile: Any
    target: Any
    outdir: Path
    design: Path
    warnings: list[Diagnostic]
    profile_target: bool = False
    """True when the target is the profile's own, so the profile's build command applies."""


def prepare(file: str, target_ref: str | None, outdir: str | None) -> Prepared:
    """Load and check the design, choose target and output folder; Stop on failure."""
    from fsc.checker import check
    from fsc.cli.check import load_profile_for, scxml_hint
    from fsc.codegen import load_target
    from fsc.io.fsc_format import read_fsc

    design = Path(file)
    try:
        loaded = read_fsc(design)
    except DesignLoadError as exc:
        raise Stop(EXIT_UNUSABLE, [error(exc.message, file=exc.file or file, line=exc.line,
                                         column=exc.column).format()]) from None
    profile, found = load_profile_for(loaded.machine, design, file)
    found += [d.at(file) for d in loaded.diagnostics]
    found += check(loaded.machine, profile=profile, file=file)
    found.sort(key=sort_key)
    errors = [d for d in found if d.is_error]
    if errors:
        raise Stop(EXIT_ERRORS, [d.format() for d in errors + scxml_hint(file, errors)])
    base = Path(getattr(profile, "path", None) or design).parent if profile else design.parent
    ref = target_ref or getattr(profile, "target", None) or "cpp"
    try:
        target = load_target(ref, base=Path.cwd() if target_ref else base)
    except FscError as exc:
        raise Stop(EXIT_UNUSABLE, [_target_problem(exc, profile if not target_ref else None)]) \
            from None
    if outdir is None:
        # the profile's folder is for the profile's target: another target must not mix in
        output = getattr(profile, "output", None) if not target_ref else None
        outdir = str(design.parent / output) if output else \
            str(design.parent / f"{design.stem}-{target.name}")
    problem = not_a_folder(outdir)
    if problem:
        raise Stop(EXIT_UNUSABLE, [f"error: cannot generate into {outdir}: {problem}"])
    return Prepared(loaded.machine, profile, target, Path(outdir), design,
                    [d for d in found if not d.is_error],
                    profile_target=profile is not None and not target_ref)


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


def _located(exc: FscError) -> str:
    """``FILE:LINE:COL: error: message`` for an error that knows its file."""
    file, line, column = error_place(exc)
    return error(error_message(exc), file=file, line=line, column=column).format()


def _refused(exc, prepared: Prepared) -> Stop:
    """Exit 1 for a CodegenError: the design's diagnostics, or the template's (or
    target.toml's) own mistake at its line there, not at the design."""
    lines = [d.at(str(prepared.design)).format() for d in exc.diagnostics] or \
        [_located(exc) if exc.file else f"{prepared.design}: error: {exc}"]
    return Stop(EXIT_ERRORS, lines)


def run_generate(prepared: Prepared):
    from fsc.codegen import CodegenError, generate

    try:
        return generate(prepared.machine, prepared.target, prepared.outdir,
                        design_path=prepared.design, profile=prepared.profile)
    except CodegenError as exc:
        raise _refused(exc, prepared) from None
    except OSError as exc:  # a read-only or vanished output folder, a full disk
        where = exc.filename or prepared.outdir
        raise Stop(EXIT_UNUSABLE, [f"error: cannot write into {prepared.outdir}: "
                                   f"{os_reason(exc, where)}"]) from None


def foreign_files(prepared: Prepared) -> list[Path]:
    """Files generation would replace that fsc did not write: their first line is neither a
    "generated from ... by fsc" header nor the first line fsc writes there (a runtime's)."""
    from fsc.codegen.generator import render_outputs

    _, rendered = render_outputs(prepared.machine, prepared.target, prepared.outdir,
                                 profile=prepared.profile, design_path=prepared.design)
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


def report(result) -> str:
    parts = [f"{len(result.written)} written", f"{len(result.unchanged)} unchanged"]
    if result.kept:
        parts.append(f"{len(result.kept)} yours, kept ({', '.join(p.name for p in result.kept)})")
    return f"generated {result.target.name} code in {result.outdir}: {', '.join(parts)}"


target_option = click.option(
    "--target", "target_ref", metavar="cpp|python|DIR",
    help="Built-in target or a folder with target.toml (default: the profile's, else cpp).")
outdir_option = click.option("-o", "--output", "outdir", metavar="OUTDIR",
                             help="Output folder (default: the profile's, else FILE-TARGET).")
force_option = click.option("--force", is_flag=True,
                            help="Replace files in OUTDIR that fsc did not write.")


EPILOG = """\b
Examples:
  fsc generate striker.fsc                      # the profile's target, else C++
  fsc generate striker.fsc --target python -o striker-py
  fsc generate striker.fsc --target my_templates/

\b
Exit status: 0 generated, 1 the design has errors (nothing is written), 2 an
unusable design file, target or output folder."""


@click.command("generate", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("file", type=click.Path(dir_okay=False))
@target_option
@outdir_option
@force_option
def command(file: str, target_ref: str | None, outdir: str | None, force: bool) -> None:
    """Generate code for FILE from a target's templates."""
    generate_or_exit(file, target_ref, outdir, force=force)


def generate_or_exit(file: str, target_ref: str | None, outdir: str | None, *,
                     force: bool = False):
    """Check and generate, printing warnings and the outcome; exits on failure.
    Returns (Prepared, GenerateResult) for ``fsc build``."""
    from fsc.codegen import CodegenError

    try:
        prepared = prepare(file, target_ref, outdir)
        for d in prepared.warnings:
            click.echo(d.format(), err=True)
        try:
            foreign = [] if force else foreign_files(prepared)
        except CodegenError as exc:  # rendering to compare: a template mistake shows here
            raise _refused(exc, prepared) from None
        if foreign:
            names = ", ".join(str(p) for p in foreign)
            raise Stop(EXIT_UNUSABLE, [f"error: not replacing {names}: fsc did not write "
                                       f"{'it' if len(foreign) == 1 else 'them'}; choose "
                                       "another folder with -o, or --force"])
        result = run_generate(prepared)
    except Stop as stop:
        for line in stop.lines:
            click.echo(line, err=True)
        sys.exit(stop.status)
    click.echo(report(result))
    return prepared, result
