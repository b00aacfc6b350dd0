"""``fsc check FILE...``: parse and check designs (SPEC section 7).

Prints one line per diagnostic, ``FILE:LINE:COL: error|warning: message``, sorted by position,
then exits 0 (clean or warnings only), 1 (errors in a design) or 2 (a file that cannot be used
at all: unreadable, not UTF-8, not XML, wrong root, refused DOCTYPE). With several files the
worst outcome wins. Colour only when writing to a terminal.

The guard analysis (:mod:`fsc.analysis`: dead, shadowed and overlapping transitions, stuck and
unreachable states, proved with z3) runs unless ``--no-solver``; ``--format json`` writes one
JSON object for tools: ``{"diagnostics": [...], "summary": {...}, "exit": N}``, each
diagnostic with its code, element, ``related`` elements and ``witness`` inputs.
"""

from __future__ import annotations

import json
import sys
from typing import Any

import click

from fsc.app.design import PlatformOptionError, load_platform_option, open_design
from fsc.cli.common import CONTEXT_SETTINGS, EXIT_ERRORS, EXIT_OK, EXIT_UNUSABLE, fail
from fsc.diagnostics import Diagnostic, Severity, error
from fsc.errors import DesignLoadError

__all__ = ["check_file", "command", "platform_option_profile"]


def platform_option_profile(ref: str, command: str) -> Any:
    """The profile ``--platform NAME|PATH`` names; a usage error (exit 2) when it is unusable,
    after the located line in the profile when the fault is inside it."""
    try:
        return load_platform_option(ref)
    except PlatformOptionError as exc:
        if exc.located:
            click.echo(exc.located, err=True)
        fail(command, str(exc))


def check_file(path: str, platform: Any = None, *, solver: bool = False,
               solver_timeout_ms: int | None = None) -> tuple[list[Diagnostic], int]:
    """All diagnostics for one file and the exit code it deserves; ``platform`` overrides
    the design's own platform (a built-in name, a profile path or a loaded profile);
    ``solver`` adds the guard analysis."""
    try:
        opened = open_design(path, platform, solver=solver,
                             solver_timeout_ms=solver_timeout_ms)
    except DesignLoadError as exc:
        return [error(exc.message, file=path, line=exc.line, column=exc.column,
                      code="unusable-input")], EXIT_UNUSABLE
    return opened.diagnostics, EXIT_OK if opened.ok else EXIT_ERRORS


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
  fsc check striker.fsc --format json
  fsc check big.fsc --no-solver

\b
Each diagnostic is one line, FILE:LINE:COL: error|warning|note: message.
Exit status: 0 clean or warnings only, 1 errors in a design, 2 a file that
cannot be used at all (missing, unreadable, not XML) or a bad option.

\b
The solver (z3) proves what the guards do: dead-transition,
shadowed-transition (with the covering transitions), overlapping-transitions
(a note, with inputs that make both true), stuck-state, unreachable-state;
floats are read as reals. A query that runs out of time claims nothing."""


@click.command("check", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=True))
@click.option("--color/--no-color", default=None,
              help="Colour the output (default: only on a terminal).")
@click.option("--quiet", "-q", is_flag=True, help="Print errors only.")
@click.option("--platform", "platform", metavar="NAME|PATH", default=None,
              help="Check against this platform profile instead of the design's own.")
@click.option("--solver/--no-solver", default=True, show_default=True,
              help="Prove what the guards do with the SMT solver (--no-solver: the "
                   "structural checks only).")
@click.option("--solver-timeout", "solver_timeout", type=click.IntRange(1, 600_000),
              default=None, metavar="MS",
              help="Time limit of each solver query in milliseconds (default 500).")
@click.option("--format", "output_format", type=click.Choice(["text", "json"]),
              default="text", show_default=True,
              help="text: one line per diagnostic; json: one object for tools.")
def command(files: tuple[str, ...], color: bool | None, quiet: bool,
            platform: str | None, solver: bool, solver_timeout: int | None,
            output_format: str) -> None:
    """Parse and check designs; exit 0 clean/warnings, 1 errors, 2 unusable input."""
    profile = platform_option_profile(platform, "check") if platform is not None else None
    show = _printer(color)
    worst = EXIT_OK
    shown: list[Diagnostic] = []
    for path in files:
        diagnostics, code = check_file(path, profile, solver=solver,
                                       solver_timeout_ms=solver_timeout)
        worst = max(worst, code)
        for d in diagnostics:
            if not quiet or d.is_error:
                if output_format == "json":
                    shown.append(d)
                else:
                    show(d)
    if output_format == "json":
        summary = {str(s): sum(1 for d in shown if d.severity is s) for s in Severity}
        click.echo(json.dumps({"diagnostics": [d.to_json_dict() for d in shown],
                               "summary": summary, "exit": worst}, indent=2))
    sys.exit(worst)
