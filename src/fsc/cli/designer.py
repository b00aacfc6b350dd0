"""``fsc designer [FILE] [--attach HOST:PORT ...] [--screenshot OUT.png]``: open the visual
designer (attached to running controllers, as the Run panel's Attach to robot… does).

Whatever keeps the window from opening (no display, a missing file, a screenshot that cannot
be written) is said on the terminal, in one line, with exit 2: a dialog nobody sees would not
help. Once the window is open, problems with the design are shown in it.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.cli.common import CONTEXT_SETTINGS, EXIT_UNUSABLE, check_output_file, fail

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")
"""What ``--screenshot`` can write (Qt's built-in image writers)."""

EPILOG = """\b
Examples:
  fsc designer
  fsc designer examples/striker.fsc
  fsc designer examples/striker.fsc --screenshot window.png   # no display needed
  fsc designer examples/striker.fsc --attach robot1:5555 --attach robot2:5555

\b
Exit status: 0 closed normally, 2 the window cannot open here (no display) or
FILE cannot be opened."""


@click.command("designer", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("file", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--screenshot", "screenshot", type=click.Path(dir_okay=False, path_type=Path),
              help="Render the window offscreen to this PNG and exit.")
@click.option("--attach", "attach", multiple=True, metavar="HOST:PORT",
              help="Follow the controller publishing there (fsc run --link, a generated "
                   "program with --link), as Run ▸ Attach to robot… does; repeatable.")
def command(file: Path | None, screenshot: Path | None, attach: tuple[str, ...]) -> None:
    """Open the visual designer, optionally on FILE."""
    from fsc.designer.app import display_available, probe_platform
    from fsc.link import parse_address
    from fsc.link.viewer import LinkError

    for address in attach:
        try:
            parse_address(address)
        except LinkError as exc:
            fail("designer", f"--attach {exc}")

    if file is not None and not file.is_file():
        fail("designer", f"{file}: no such file")
    if screenshot is not None:
        if screenshot.suffix.lower() not in IMAGE_SUFFIXES:
            fail("designer", f"--screenshot {screenshot}: name a picture file "
                 f"({', '.join(IMAGE_SUFFIXES)})")
        check_output_file(screenshot, "--screenshot", "designer")
    if screenshot is None and not display_available():
        fail("designer", "no display available (neither DISPLAY nor WAYLAND_DISPLAY is set): "
             "run it in a desktop session, or render the window to a picture with "
             "--screenshot OUT.png")
    if screenshot is None:
        problem = probe_platform()
        if problem is not None:
            fail("designer", f"Qt cannot open a window here ({problem}): render it offscreen "
                 "with --screenshot OUT.png instead")
    if file is not None and screenshot is not None:
        # a design that cannot be read: say why on the terminal, not in a dialog nobody sees
        from fsc.errors import DesignLoadError
        from fsc.io.fsc_format import read_fsc

        try:
            read_fsc(file)
        except DesignLoadError as exc:
            where = ":".join(str(p) for p in (exc.file or file, exc.line, exc.column)
                             if p is not None)
            click.echo(f"{where}: error: {exc.message}", err=True)
            sys.exit(EXIT_UNUSABLE)
    from fsc.designer.app import main

    status = main(file, screenshot, attach=attach)
    if screenshot is not None:
        if status != 0:
            fail("designer", f"cannot write --screenshot {screenshot}")
        click.echo(f"wrote {screenshot}")
    sys.exit(status)
