"""``fsc export FILE --to scxml|dot|mermaid|svg|png OUT``: standard SCXML, Graphviz, pictures.

SCXML export needs a design without errors (a standard processor would refuse it or run it
differently): the checker's errors are printed and the exit code is 1. Pictures are drawn
even for a design with errors, which is when a picture helps most. ``OUT`` may be ``-`` for
standard output (text formats only). Exit codes as ``fsc check``: 0 written, 1 the design
cannot be exported, 2 unusable input. Nothing here needs a display.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.checker import check
from fsc.cli.check import load_profile_for
from fsc.diagnostics import Diagnostic, error, has_errors, sort_key
from fsc.errors import DesignLoadError, FscError
from fsc.io.atomic import atomic_write
from fsc.io.fsc_format import read_fsc

FORMATS = ("scxml", "dot", "mermaid", "svg", "png")
TEXT_FORMATS = ("scxml", "dot", "mermaid", "svg")


def _render(fmt: str, machine, profile, scale: float) -> bytes:
    if fmt == "scxml":
        from fsc.io.scxml import export_scxml

        return export_scxml(machine, profile)
    from fsc.io import pictures

    if fmt == "dot":
        return pictures.to_dot(machine).encode("utf-8")
    if fmt == "mermaid":
        return pictures.to_mermaid(machine).encode("utf-8")
    if fmt == "svg":
        return pictures.to_svg(machine)
    return pictures.to_png(machine, scale=scale)


def _show(diagnostics: list[Diagnostic]) -> None:
    for d in sorted(diagnostics, key=sort_key):
        click.echo(d.format(), err=True)


@click.command("export")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--to", "fmt", required=True, type=click.Choice(FORMATS),
              help="What to write: standard SCXML, Graphviz DOT, Mermaid, SVG or PNG.")
@click.argument("out", type=click.Path(dir_okay=False, allow_dash=True))
@click.option("--scale", type=click.FloatRange(0.1, 10.0), default=1.0, show_default=True,
              help="PNG only: pixels per scene unit.")
def command(file: str, fmt: str, out: str, scale: float) -> None:
    """Export a design to standard SCXML, Graphviz DOT, Mermaid, SVG or PNG."""
    try:
        loaded = read_fsc(file)
    except DesignLoadError as exc:
        _show([error(exc.message, file=file, line=exc.line, column=exc.column,
                     code="unusable-input")])
        sys.exit(2)
    machine = loaded.machine
    profile, found = load_profile_for(machine, Path(file), file)
    found += [d.at(file) for d in loaded.diagnostics]
    if fmt == "scxml":
        found += check(machine, profile=profile, file=file)
        if has_errors(found):
            _show(found)
            click.echo(f"{file}: not exported: fix the errors above first", err=True)
            sys.exit(1)
    _show([d for d in found if not d.is_error or fmt != "scxml"])
    try:
        data = _render(fmt, machine, profile, scale)
    except FscError as exc:
        click.echo(f"{file}: error: {exc}", err=True)
        sys.exit(1)
    if out == "-":
        if fmt not in TEXT_FORMATS:
            click.echo("error: PNG cannot go to standard output; name a file", err=True)
            sys.exit(2)
        click.echo(data.decode("utf-8"), nl=False)
        return
    try:
        atomic_write(out, data)
    except OSError as exc:
        click.echo(f"{out}: error: cannot write: {exc.strerror or exc}", err=True)
        sys.exit(2)
    click.echo(f"wrote {out} ({fmt}, {len(data)} bytes)", err=True)
