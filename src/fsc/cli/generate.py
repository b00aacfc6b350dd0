"""``fsc generate FILE [--target cpp|python|cabsl|DIR] [-o OUTDIR]``: generate code (SPEC
section 6).

The target is ``--target``, else the platform profile's, else ``cpp``; the output folder is
``-o``, else the profile's ``output`` (relative to the design; for the profile's own target),
else ``FILE-TARGET`` beside the design. The design is checked first: errors stop generation
(exit 1); an unusable file, target or output folder exits 2.
User-owned files (actions, Makefile) that exist already are kept (generation gap). A file in
the output folder that fsc did not write (its first line is not the one fsc would write, as
with ``-o .`` beside the user's own ``main.py``) is never replaced without ``--force``.
"""

from __future__ import annotations

import sys

import click

from fsc.app.codegen import Stop, foreign_files, generate, prepare, report
from fsc.cli.common import CONTEXT_SETTINGS, EXIT_ERRORS, EXIT_UNUSABLE

__all__ = ["command", "force_option", "generate_or_exit", "outdir_option", "target_option"]


target_option = click.option(
    "--target", "target_ref", metavar="cpp|python|cabsl|DIR",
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
    try:
        prepared = prepare(file, target_ref, outdir)
        for d in prepared.warnings:
            click.echo(d.format(), err=True)
        foreign = [] if force else foreign_files(prepared)
        if foreign:
            names = ", ".join(str(p) for p in foreign)
            raise Stop([f"error: not replacing {names}: fsc did not write "
                        f"{'it' if len(foreign) == 1 else 'them'}; choose "
                        "another folder with -o, or --force"], unusable=True)
        result = generate(prepared)
    except Stop as stop:
        for line in stop.lines:
            click.echo(line, err=True)
        sys.exit(EXIT_UNUSABLE if stop.unusable else EXIT_ERRORS)
    click.echo(report(result))
    return prepared, result
