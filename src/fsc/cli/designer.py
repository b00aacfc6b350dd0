"""``fsc designer [FILE] [--screenshot OUT.png]``: open the visual designer."""

from __future__ import annotations

import sys
from pathlib import Path

import click


@click.command("designer")
@click.argument("file", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--screenshot", "screenshot", type=click.Path(dir_okay=False, path_type=Path),
              help="Render the window offscreen to this PNG and exit.")
def command(file: Path | None, screenshot: Path | None) -> None:
    """Open the visual designer, optionally on FILE."""
    from fsc.designer.app import display_available, probe_platform

    if file is not None and not file.is_file():
        click.echo(f"fsc designer: {file}: no such file", err=True)
        sys.exit(2)
    if screenshot is None and not display_available():
        click.echo(
            "fsc designer: no display available (neither DISPLAY nor WAYLAND_DISPLAY is set).\n"
            "Run it in a desktop session, set QT_QPA_PLATFORM=offscreen to run without one, "
            "or use --screenshot OUT.png to render the window to a picture.", err=True)
        sys.exit(2)
    if screenshot is None:
        problem = probe_platform()
        if problem is not None:
            click.echo(f"fsc designer: Qt cannot open a window here: {problem}\n"
                       "Use --screenshot OUT.png to render the window offscreen instead.",
                       err=True)
            sys.exit(2)
    if file is not None and screenshot is not None:
        # a design that cannot be read: say why on the terminal, not in a dialog nobody sees
        from fsc.errors import DesignLoadError
        from fsc.io.fsc_format import read_fsc

        try:
            read_fsc(file)
        except (DesignLoadError, OSError) as exc:
            click.echo(f"fsc designer: {exc}", err=True)
            sys.exit(2)
    from fsc.designer.app import main

    status = main(file, screenshot)
    if screenshot is not None and status == 0:
        click.echo(f"wrote {screenshot}")
    sys.exit(status)
