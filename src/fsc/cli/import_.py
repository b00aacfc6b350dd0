"""``fsc import IN.scxml [-o OUT.fsc]``: standard SCXML into an ``.fsc`` design.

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
from fsc.io.fsc_format import save_fsc
from fsc.io.scxml import import_scxml
from fsc.layout import apply_layout, auto_layout

EPILOG = """\b
Examples:
  fsc import robot.scxml                 # writes robot.fsc beside it
  fsc import robot.scxml -o designs/robot.fsc --auto-layout

\b
Exit status: 0 imported (what does not map onto an FSC is reported with its
line), 2 refused: not SCXML, unreadable, or an output that cannot be written."""


@click.command("import", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("source", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="The .fsc file to write (default: SOURCE with the suffix .fsc).")
@click.option("--auto-layout", "relayout", is_flag=True,
              help="Lay out every state automatically.")
@click.option("--quiet", "-q", is_flag=True, help="Print errors only.")
def command(source: str, output: str | None, relayout: bool, quiet: bool) -> None:
    """Import a standard SCXML file into an .fsc design."""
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
