"""``fsc check FILE...``: parse and check designs (SPEC section 7).

Prints one line per diagnostic, ``FILE:LINE:COL: error|warning: message``, sorted by position,
then exits 0 (clean or warnings only), 1 (errors in a design) or 2 (a file that cannot be used
at all: unreadable, not UTF-8, not XML, wrong root, refused DOCTYPE). With several files the
worst outcome wins. Colour only when writing to a terminal.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from fsc.checker import check
from fsc.cli.common import (
    CONTEXT_SETTINGS,
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_UNUSABLE,
    error_message,
    error_place,
    fail,
)
from fsc.diagnostics import Diagnostic, Severity, error, has_errors, note, sort_key
from fsc.errors import DesignLoadError, FscError
from fsc.io.fsc_format import read_fsc

__all__ = ["EXIT_ERRORS", "EXIT_OK", "EXIT_UNUSABLE", "check_file", "command",
           "load_profile_for", "platform_option_profile", "scxml_hint"]


def scxml_hint(path: str, diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """A standard SCXML file given where a design belongs fails with many errors (events,
    executable content): say, after them, how to turn it into a design."""
    if Path(path).suffix.lower() != ".scxml" or not has_errors(diagnostics):
        return []
    return [note(f"this looks like standard SCXML, not an .fsc design: 'fsc import {path}' "
                 "turns it into one", file=path, code="scxml-input")]


def platform_option_profile(ref: str, command: str) -> Any:
    """The profile a ``--platform NAME|PATH`` option names: a built-in name, or a path
    relative to the working folder (not to the design, as the design's own attribute is).
    An option that names no usable profile is a usage error: exit 2 with the reason."""
    from fsc.platform import load_profile

    try:
        return load_profile(ref)
    except FscError as exc:
        message = error_message(exc)
        file, line, column = error_place(exc)
        if line is not None and file:
            where = ":".join(str(p) for p in (file, line, column) if p is not None)
            click.echo(f"{where}: error: {message}", err=True)
            fail(command, f"--platform {ref}: the profile has errors")
        fail(command, f"--platform {ref}: {message}")


def load_profile_for(machine: Any, design: Path, file: str) -> tuple[Any | None, list[Diagnostic]]:
    """The platform profile the design names, if the platform part is installed."""
    if machine.platform is None:
        return None, []
    try:
        from fsc.platform import load_profile
    except ImportError:  # the platform part is not there yet: check without a profile
        return None, []
    try:
        return load_profile(machine.platform, design_path=design), []
    except FscError as exc:
        message = error_message(exc)
        at_file, at_line, at_column = error_place(exc)
        if at_line is not None and at_file:
            # An error inside the profile file: point at its line there.
            return None, [error(f"platform {machine.platform!r}: {message}", file=at_file,
                                line=at_line, column=at_column, code="bad-profile")]
        source = machine.source
        line, column = source.of("platform") if source else (None, None)
        if machine.platform not in message:
            message = f"platform {machine.platform!r}: {message}"
        return None, [error(message, file=file, line=line, column=column,
                            code="unknown-platform")]


def check_file(path: str, platform: Any = None) -> tuple[list[Diagnostic], int]:
    """All diagnostics for one file and the exit code it deserves; ``platform`` overrides
    the design's own platform (a built-in name, a profile path or a loaded profile)."""
    try:
        loaded = read_fsc(path)
    except DesignLoadError as exc:
        return [error(exc.message, file=path, line=exc.line, column=exc.column,
                      code="unusable-input")], EXIT_UNUSABLE
    found: list[Diagnostic]
    if platform is not None and not isinstance(platform, str):  # loaded from --platform
        profile, found = platform, []
    else:
        if platform is not None:
            loaded.machine.platform = platform
        profile, found = load_profile_for(loaded.machine, Path(path), path)
    found += [d.at(path) for d in loaded.diagnostics]
    found += check(loaded.machine, profile=profile, file=path)
    found.sort(key=sort_key)
    found += scxml_hint(path, found)
    return found, EXIT_ERRORS if has_errors(found) else EXIT_OK


STYLES = {Severity.ERROR: "bold red", Severity.WARNING: "yellow", Severity.NOTE: "cyan"}


def _printer(color: bool | None):
    if color is None:
        color = sys.stdout.isatty()
    if not color:
        return lambda d: click.echo(d.format())
    from rich.console import Console
    from rich.markup import escape

    console = Console(highlight=False, soft_wrap=True, force_terminal=True)

    def show(d: Diagnostic) -> None:
        where = ":".join(str(p) for p in (d.file, d.line, d.column) if p is not None)
        console.print(f"[bold]{escape(where)}:[/bold] "
                      f"[{STYLES[d.severity]}]{d.severity}:[/] {escape(d.message)}")

    return show


EPILOG = """\b
Examples:
  fsc check examples/striker.fsc
  fsc check designs/*.fsc --quiet
  fsc check striker.fsc --platform my_robot.platform.toml

\b
Each diagnostic is one line, FILE:LINE:COL: error|warning|note: message.
Exit status: 0 clean or warnings only, 1 errors in a design, 2 a file that
cannot be used at all (missing, unreadable, not XML) or a bad option."""


@click.command("check", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True))
@click.option("--color/--no-color", default=None,
              help="Colour the output (default: only on a terminal).")
@click.option("--quiet", "-q", is_flag=True, help="Print errors only.")
@click.option("--platform", "platform", metavar="NAME|PATH", default=None,
              help="Check against this platform profile instead of the design's own.")
def command(files: tuple[str, ...], color: bool | None, quiet: bool,
            platform: str | None) -> None:
    """Parse and check designs; exit 0 clean/warnings, 1 errors, 2 unusable input."""
    profile = platform_option_profile(platform, "check") if platform is not None else None
    show = _printer(color)
    worst = EXIT_OK
    for path in files:
        diagnostics, code = check_file(path, profile)
        worst = max(worst, code)
        for d in diagnostics:
            if not quiet or d.is_error:
                show(d)
    sys.exit(worst)
