"""``fsc import IN.scxml [-o OUT.fsc]``: standard SCXML into an ``.fsc`` design;
``fsc import IN.xabsl|FOLDER --from xabsl [-o FOLDER]``, ``fsc import IN.cpp|FOLDER --from
cabsl [-o FOLDER]``: an XABSL or CABSL behaviour into one ``.fsc`` per option and a generated
platform profile (docs/import.md).

Takes what maps onto an FSC and prints a diagnostic, with its line, for every construct that
does not (docs/scxml.md lists them). States without positions are laid out automatically;
``--auto-layout`` lays out every state even when the file has a layout. Without ``-o`` the
design goes beside SOURCE and an existing file there is never replaced (name it with ``-o`` to
replace it); SOURCE itself is never overwritten. Exit 0 imported (warnings are printed), 2
refused (not XML, not SCXML, unreadable, an output that cannot be written) with the reason.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.cli.common import CONTEXT_SETTINGS, EXIT_UNUSABLE, check_output_file, fail, os_reason
from fsc.diagnostics import error, sort_key
from fsc.errors import DesignLoadError, FscError
from fsc.io import cabsl, xabsl
from fsc.io.fsc_format import save_fsc
from fsc.io.scxml import import_scxml
from fsc.layout import apply_layout, auto_layout

EPILOG = """\b
Examples:
  fsc import robot.scxml                 # writes robot.fsc beside it
  fsc import robot.scxml -o designs/robot.fsc --auto-layout
  fsc import Behavior/agents.xabsl -o imported/   # one .fsc per option
  fsc import SkillBehaviorControl/ --from cabsl -o imported/

\b
Exit status: 0 imported (what does not map onto an FSC is reported with its
line), 2 refused: not SCXML, unreadable, or an output that cannot be written."""


@click.command("import", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("source", type=click.Path())
@click.option("-o", "--output", type=click.Path(),
              help="The .fsc file to write (default: SOURCE with the suffix .fsc); for XABSL "
                   "or CABSL the folder (default: SOURCE without its suffix, plus -fsc).")
@click.option("--from", "language", type=click.Choice(["scxml", "xabsl", "cabsl"]),
              help="The source language (default: guessed from the file).")
@click.option("--auto-layout", "relayout", is_flag=True,
              help="Lay out every state automatically.")
@click.option("--quiet", "-q", is_flag=True, help="Print errors only.")
def command(source: str, output: str | None, language: str | None, relayout: bool,
            quiet: bool) -> None:
    """Import a standard SCXML file or an XABSL or CABSL behaviour into .fsc designs."""
    language = language or _guess(Path(source))
    if language in ("xabsl", "cabsl"):
        _import_behaviour(xabsl if language == "xabsl" else cabsl, Path(source),
                          Path(output) if output else None, quiet)
        return
    if Path(source).is_dir():
        fail("import", f"{source} is a folder: name an SCXML file, or --from xabsl|cabsl")
    target = Path(output) if output else Path(source).with_suffix(".fsc")
    if Path(source).exists() and target.exists() and target.resolve() == Path(source).resolve():
        fail("import", f"{target} is the file being imported; name another with -o OUT.fsc")
    if output is None and target.exists():
        fail("import", f"{target} exists already: name the output with -o "
             f"(-o {target} replaces it)")
    check_output_file(target, "-o", "import")
    try:
        result = import_scxml(source)
    except DesignLoadError as exc:
        click.echo(error(exc.message, file=source, line=exc.line, column=exc.column,
                         code="unusable-input").format(), err=True)
        sys.exit(EXIT_UNUSABLE)
    machine = result.machine
    if relayout:
        apply_layout(machine, auto_layout(machine))
    for d in sorted((d.at(source) for d in result.diagnostics), key=sort_key):
        if not quiet or d.is_error:
            click.echo(d.format(), err=True)
    try:
        save_fsc(machine, target)
    except OSError as exc:
        fail("import", f"cannot write {target}: {os_reason(exc, target)}")
    except FscError as exc:
        fail("import", f"cannot write {target}: {exc}")
    states = sum(1 for _ in machine.all_states())
    transitions = sum(1 for _ in machine.all_transitions())
    click.echo(f"wrote {target}: {states} states, {transitions} transitions, "
               f"{len(result.diagnostics)} diagnostics", err=True)


def _guess(source: Path) -> str:
    """The language of SOURCE: its suffix, or its first few kilobytes (a folder: the first
    behaviour file found under it)."""
    if source.is_dir():
        for path in sorted(source.rglob("*")):
            if path.suffix == xabsl.SUFFIX:
                return "xabsl"
            if path.suffix in cabsl.SUFFIXES and path.is_file() and \
                    cabsl.looks_like_cabsl(_head(path)):
                return "cabsl"
        return "xabsl"
    if source.suffix == xabsl.SUFFIX:
        return "xabsl"
    head = _head(source)
    if head.lstrip().startswith("<"):
        return "scxml"
    if cabsl.looks_like_cabsl(head):
        return "cabsl"
    if source.suffix in cabsl.SUFFIXES:
        return "cabsl"
    return "xabsl" if xabsl.looks_like_xabsl(head) else "scxml"


def _head(path: Path) -> str:
    try:
        with path.open(encoding="utf-8", errors="replace") as stream:
            return stream.read(65536)
    except OSError:
        return ""


def _import_behaviour(language, source: Path, output: Path | None, quiet: bool) -> None:
    """XABSL or CABSL (``language`` the module: import_NAME, write_import)."""
    if not source.exists():
        fail("import", f"{source}: no such file or folder")
    folder = output or source.with_name(source.stem + "-fsc")
    if folder.exists() and not folder.is_dir():
        fail("import", f"{folder} is a file: name a folder with -o")
    try:
        result = (language.import_xabsl(source) if language is xabsl
                  else language.import_cabsl(source))
    except DesignLoadError as exc:
        click.echo(error(exc.message, file=exc.file or str(source), line=exc.line,
                         column=exc.column, code="unusable-input").format(), err=True)
        sys.exit(EXIT_UNUSABLE)
    for d in sorted(result.diagnostics, key=sort_key):
        if not quiet or d.is_error:
            click.echo(d.format(), err=True)
    if any(d.is_error for d in result.diagnostics) and not result.designs:
        sys.exit(EXIT_UNUSABLE)
    try:
        written = language.write_import(result, folder)
    except OSError as exc:
        fail("import", f"cannot write into {folder}: {os_reason(exc, folder)}")
    click.echo(f"wrote {folder}: {len(written) - 1} designs and {written[0].name}; "
               f"{result.portable_transitions} of {result.transitions} transitions portable, "
               f"{result.mapped_arguments} of {result.arguments} arguments mapped, "
               f"{len(result.diagnostics)} diagnostics", err=True)
