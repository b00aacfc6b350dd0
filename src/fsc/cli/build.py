"""``fsc build FILE``: generate, then run the platform's build command (push-button build).

The command is ``--command``, else the profile's ``[build] command`` (when the target is the
profile's own), else the target's (``make`` for C++, byte-compiling for Python); it runs in the
profile's build folder, else the output folder. Output streams as it
comes; at the end every compiler diagnostic that points into the design is printed again as
``FILE.fsc:LINE:COL: error: in transition ID: message``. Exit 0 on success, 1 when the design
has errors or the build fails or times out, 2 when the input is unusable or the command cannot
start, 130 when interrupted (Ctrl-C stops the build command and its children).
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.app.codegen import build_command, build_command_origin
from fsc.cli.common import CONTEXT_SETTINGS, EXIT_ERRORS, EXIT_INTERRUPTED, EXIT_OK, EXIT_UNUSABLE
from fsc.cli.generate import force_option, generate_or_exit, outdir_option, target_option

EPILOG = """\b
Examples:
  fsc build striker.fsc                 # C++ with make, as the profile says
  fsc build striker.fsc --target python
  fsc build striker.fsc --command "make -j2" --timeout 120

\b
Compiler errors in generated code are reported against the design:
  striker.fsc:12:30: error: in transition CloseEnoughT: ...
Exit status: 0 built, 1 the design has errors or the build failed or timed out,
2 unusable input or a command that cannot start, 130 interrupted."""


@click.command("build", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("file", type=click.Path(dir_okay=False))
@target_option
@outdir_option
@force_option
@click.option("--command", "command_override", metavar="CMD",
              help="Build command (default: the profile's, else the target's: make).")
@click.option("--timeout", type=click.FloatRange(min=0, min_open=True), default=600.0,
              metavar="SECONDS", show_default=True,
              help="Seconds before the build is stopped.")
def command(file: str, target_ref: str | None, outdir: str | None, force: bool,
            command_override: str | None, timeout: float) -> None:
    """Generate code for FILE, then build it, mapping compiler errors back to FILE."""
    from fsc.codegen import Build

    prepared, result = generate_or_exit(file, target_ref, outdir, force=force)
    shell_command, cwd = build_command(prepared, result, command_override)
    if not shell_command.strip():
        click.echo("the target has nothing to build")
        sys.exit(EXIT_OK)
    if not Path(cwd).is_dir():  # else the shell cannot even start, with an OS message
        click.echo(f"fsc build: error: the build folder {cwd} does not exist (the profile's "
                   "[build] cwd, relative to the design)", err=True)
        sys.exit(EXIT_UNUSABLE)
    origin = build_command_origin(prepared, command_override)
    click.echo(f"$ {shell_command}  (in {cwd}; {origin})")
    build = Build(shell_command, cwd, timeout=timeout, design_path=prepared.design,
                  machine=prepared.machine, generated=result.outdir)
    interrupted = False
    try:
        for line in build.lines():
            click.echo(line)
    except KeyboardInterrupt:
        interrupted = True
        build.cancel()
        build.wait()
    outcome = build.wait()  # the lines have all been read: the result is there at once
    design_diagnostics = [d for d in outcome.diagnostics if d.element is not None
                          or d.code == "missing-action"]
    for d in design_diagnostics:
        click.echo(d.format(), err=True)
    click.echo(outcome.summary(), err=not outcome.ok)
    if interrupted:
        click.echo("fsc build: interrupted", err=True)
        sys.exit(EXIT_INTERRUPTED)
    if outcome.status == "error":
        sys.exit(EXIT_UNUSABLE)
    sys.exit(EXIT_OK if outcome.ok else EXIT_ERRORS)
