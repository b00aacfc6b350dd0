"""``fsc diff OLD.fsc NEW.fsc``: what changed in the behaviour, as a user thinks of it.

Three ways in:

* ``fsc diff OLD NEW [--format text|json]``: the changes, one line each; exit 0 when the
  designs are the same, 1 when they differ, 2 when one cannot be read;
* ``fsc diff --textconv FILE``: the design as an outline (git's ``textconv``, so ``git diff``,
  ``git log -p`` and ``git blame`` show behaviour lines instead of XML);
* git's external diff calling convention (seven arguments: ``PATH OLD-FILE OLD-HEX OLD-MODE
  NEW-FILE NEW-HEX NEW-MODE``, as ``diff.fsc.command`` passes them): the changes under a
  ``diff --fsc a/PATH b/PATH`` header, exit 0 (git stops on any other status).

Setting it up in a repository is in ``docs/diff.md``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from fsc.cli.common import CONTEXT_SETTINGS, EXIT_ERRORS, EXIT_OK, EXIT_UNUSABLE
from fsc.errors import DesignLoadError
from fsc.model import Machine

GIT_ARGUMENTS = 7
NULL_FILE = "/dev/null"
"""What git passes for the missing side of an added or deleted file."""


def load_machine(path: str) -> Machine:
    """The design in ``path`` (an empty one for git's /dev/null); exits 2 when unusable."""
    from fsc.io.fsc_format import read_fsc

    if path == NULL_FILE:
        return Machine()
    try:
        return read_fsc(path).machine
    except DesignLoadError as exc:
        where = ":".join(str(p) for p in (exc.file or path, exc.line, exc.column) if p)
        click.echo(f"{where}: error: {exc.message}", err=True)
        sys.exit(EXIT_UNUSABLE)


def _profile(machine: Machine, path: str):
    """The new design's profile for the solver's field types (None when it has none or it
    cannot be loaded: the solver then reasons without them)."""
    if not machine.platform or path == NULL_FILE:
        return None
    from fsc.errors import FscError
    from fsc.platform import load_profile

    try:
        return load_profile(machine.platform, design_path=Path(path))
    except FscError:
        return None


EPILOG = """\b
Examples:
  fsc diff striker.fsc striker_better.fsc
  fsc diff old.fsc new.fsc --format json
  fsc diff --textconv striker.fsc

\b
In git (see docs/diff.md):
  git config diff.fsc.textconv "fsc diff --textconv"
  git config diff.fsc.command "fsc diff"
  git config merge.fsc.driver "fsc merge %O %A %B -o %A"
  echo '*.fsc diff=fsc merge=fsc' >> .gitattributes

\b
Exit status: 0 same, 1 different, 2 unusable input."""


@click.command("diff", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("files", nargs=-1, type=click.Path(dir_okay=False))
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text",
              show_default=True, help="Lines for people or one JSON object.")
@click.option("--textconv", is_flag=True,
              help="Print one design (FILE) as an outline, for git's textconv.")
@click.option("--no-solver", is_flag=True,
              help="Do not ask the solver whether a changed condition means the same.")
def command(files: tuple[str, ...], fmt: str, textconv: bool, no_solver: bool) -> None:
    """Show what changed in behaviour between two designs (OLD NEW)."""
    from fsc.diff import diff_lines, diff_machines, outline
    from fsc.diff.semantic import solver_prover

    if textconv:
        if len(files) != 1:
            raise click.UsageError("--textconv takes one FILE")
        click.echo(outline(load_machine(files[0])), nl=False)
        return
    git = len(files) == GIT_ARGUMENTS
    if git:
        path, old_path, new_path = files[0], files[1], files[4]
    elif len(files) == 2:
        path, (old_path, new_path) = None, files
    else:
        raise click.UsageError("give OLD.fsc NEW.fsc (or git's seven diff arguments)")
    old, new = load_machine(old_path), load_machine(new_path)
    prover = None if no_solver else solver_prover(_profile(new, new_path))
    diff = diff_machines(old, new, prove_equivalent=prover)
    if fmt == "json":
        data = {"old": path or old_path, "new": path or new_path, **diff.to_json_dict()}
        click.echo(json.dumps(data, indent=2))
    else:
        if git:
            click.echo(f"diff --fsc a/{path} b/{path}")
        for line in diff_lines(diff):
            click.echo(line)
    sys.exit(EXIT_OK if git or diff.same else EXIT_ERRORS)
