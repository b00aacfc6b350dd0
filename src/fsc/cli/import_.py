"""``fsc import IN.scxml [-o OUT.fsc]``: standard SCXML into an ``.fsc`` design.

Takes what maps onto an FSC and prints a diagnostic, with its line, for every construct that
does not (docs/scxml.md lists them). States without positions are laid out automatically;
``--auto-layout`` lays out every state even when the file has a layout. Exit 0 imported
(warnings are printed), 2 refused (not XML, not SCXML, unreadable) with the reason.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.diagnostics import error, sort_key
from fsc.errors import DesignLoadError, FscError
from fsc.io.fsc_format import save_fsc
from fsc.io.scxml import import_scxml
from fsc.layout import apply_layout, auto_layout


@click.command("import")
@click.argument("source", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="The .fsc file to write (default: SOURCE with the suffix .fsc).")
@click.option("--auto-layout", "relayout", is_flag=True,
              help="Lay out every state automatically.")
@click.option("--quiet", "-q", is_flag=True, help="Print errors only.")
def command(source: str, output: str | None, relayout: bool, quiet: bool) -> None:
    """Import a standard SCXML file into an .fsc design."""
    try:
        result = import_scxml(source)
    except DesignLoadError as exc:
        click.echo(error(exc.message, file=source, line=exc.line, column=exc.column,
                         code="unusable-input").format(), err=True)
        sys.exit(2)
    machine = result.machine
    if relayout:
        apply_layout(machine, auto_layout(machine))
    for d in sorted((d.at(source) for d in result.diagnostics), key=sort_key):
        if not quiet or d.is_error:
            click.echo(d.format(), err=True)
    target = Path(output) if output else Path(source).with_suffix(".fsc")
    try:
        save_fsc(machine, target)
    except (OSError, FscError) as exc:
        click.echo(f"{target}: error: cannot write: {exc}", err=True)
        sys.exit(2)
    states = sum(1 for _ in machine.all_states())
    transitions = sum(1 for _ in machine.all_transitions())
    click.echo(f"wrote {target}: {states} states, {transitions} transitions, "
               f"{len(result.diagnostics)} diagnostics", err=True)
