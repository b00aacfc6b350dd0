"""``fsc export FILE --to scxml|dot|mermaid|svg|png OUT``: standard SCXML, Graphviz, pictures.

SCXML export needs a design without errors (a standard processor would refuse it or run it
differently): the checker's errors are printed and the exit code is 1. Pictures are drawn
even for a design with errors, which is when a picture helps most. ``OUT`` may be ``-`` for
standard output (text formats only). Without ``--to`` the format is the one ``OUT``'s suffix
names; a suffix that names another format is warned about. Exit codes as ``fsc check``: 0
written, 1 the design cannot be exported, 2 unusable input or an output that cannot be
written. Nothing here needs a display.
"""

from __future__ import annotations

import sys

import click

from fsc.app.design import open_design
from fsc.app.export import EXPORT_FORMATS, all_suffixes, format_of
from fsc.cli.common import (
    CONTEXT_SETTINGS,
    EXIT_ERRORS,
    EXIT_UNUSABLE,
    check_output_file,
    fail,
    refuse_overwriting,
    write_file,
)
from fsc.diagnostics import Diagnostic, error
from fsc.errors import DesignLoadError, FscError


class FormatChoice(click.Choice):
    """``--to``'s choices: the formats of the table as they are when the command runs."""

    def __init__(self) -> None:
        super().__init__(tuple(EXPORT_FORMATS))

    @property  # type: ignore[override]
    def choices(self):
        return tuple(EXPORT_FORMATS)

    @choices.setter
    def choices(self, _value) -> None:
        """Fixed by the table."""


def choose_format(fmt: str | None, out: str) -> str:
    """``--to``, else the format OUT's suffix names; exits 2 when neither says."""
    named = format_of(out) if out != "-" else None
    if fmt is None:
        if named is None:
            fail("export", f"which format for {out}? Give --to {'|'.join(EXPORT_FORMATS)} "
                 f"(or an OUT ending in {', '.join(all_suffixes())})")
        return named
    if named is not None and named != fmt:
        click.echo(f"fsc export: warning: writing {fmt} into {out}, whose suffix says {named}",
                   err=True)
    return fmt


def _show(diagnostics: list[Diagnostic]) -> None:
    for d in diagnostics:  # in file order already (open_design sorts them)
        click.echo(d.format(), err=True)


EPILOG = """\b
Examples:
  fsc export striker.fsc --to scxml striker.scxml
  fsc export striker.fsc --to png striker.png --scale 2
  fsc export striker.fsc --to dot - | dot -Tpdf -o striker.pdf
  fsc export striker.fsc striker.svg            # format from the suffix

\b
Exit status: 0 written, 1 the design cannot be exported (SCXML needs a design
without errors), 2 unusable input or an output that cannot be written."""


@click.command("export", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--to", "fmt", type=FormatChoice(),
              help="What to write: standard SCXML, Graphviz DOT, Mermaid, SVG or PNG "
                   "(default: as OUT's suffix says).")
@click.argument("out", type=click.Path(dir_okay=False, allow_dash=True))
@click.option("--scale", type=click.FloatRange(0.1, 10.0), default=1.0, show_default=True,
              metavar="FACTOR",
              help="PNG only: pixels per scene unit.")
def command(file: str, fmt: str | None, out: str, scale: float) -> None:
    """Export a design to standard SCXML, Graphviz DOT, Mermaid, SVG or PNG."""
    fmt = choose_format(fmt, out)
    export = EXPORT_FORMATS[fmt]
    if out == "-" and not export.text:
        fail("export", f"{export.title} cannot go to standard output; name a file")
    check_output_file(out, "OUT", "export")
    refuse_overwriting(out, "OUT", "export", file)
    try:
        opened = open_design(file, check=export.needs_valid_design)
    except DesignLoadError as exc:
        _show([error(exc.message, file=file, line=exc.line, column=exc.column,
                     code="unusable-input")])
        sys.exit(EXIT_UNUSABLE)
    _show(opened.diagnostics)
    # the profile is read too: exporting over it would destroy it
    refuse_overwriting(out, "OUT", "export", getattr(opened.profile, "path", None))
    if export.needs_valid_design and not opened.ok:
        click.echo(f"{file}: not exported: fix the errors above first", err=True)
        sys.exit(EXIT_ERRORS)
    try:
        data = export.render(opened, scale)
    except FscError as exc:
        click.echo(f"{file}: error: {exc}", err=True)
        sys.exit(EXIT_ERRORS)
    if out == "-":
        click.echo(data.decode("utf-8"), nl=False)
        return
    write_file(out, data, "export")
    click.echo(f"wrote {out} ({fmt}, {len(data)} bytes)", err=True)
