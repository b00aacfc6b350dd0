"""``fsc merge BASE OURS THEIRS [-o OUT]``: three-way merge of designs (git's merge driver).

Writes the merged design to OUT (default: OURS, as git's ``%A``) only when the merge is clean
and the result passes ``fsc check``; otherwise it writes nothing, says why (the conflicting
regions, or the checker's errors in what the merge would have been, with what each side
changed) and exits 1, so git reports a conflict and the working file stays a valid design.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from fsc.cli.common import CONTEXT_SETTINGS, EXIT_ERRORS, EXIT_UNUSABLE, fail, write_file
from fsc.errors import DesignLoadError

EPILOG = """\b
Examples:
  fsc merge base.fsc mine.fsc theirs.fsc -o merged.fsc
  fsc merge base.fsc mine.fsc theirs.fsc

\b
As git's merge driver for designs (see docs/diff.md):
  git config merge.fsc.name "FSC designs"
  git config merge.fsc.driver "fsc merge %O %A %B -o %A --path %P"
  echo '*.fsc merge=fsc' >> .gitattributes

\b
Exit status: 0 merged and written, 1 refused (conflict or an invalid result; nothing
written), 2 unusable input."""


def _read(path: str) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        fail("merge", f"cannot read {path}: {exc.strerror or exc}")


@click.command("merge", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("base", type=click.Path(dir_okay=False))
@click.argument("ours", type=click.Path(dir_okay=False))
@click.argument("theirs", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False), metavar="OUT",
              help="Where the merged design goes (default: OURS).")
@click.option("--path", "design_path", metavar="PATH",
              help="Where the design lives in the work tree (git's %P), for messages and "
                   "for finding its platform profile (default: OURS).")
def command(base: str, ours: str, theirs: str, output: str | None,
            design_path: str | None) -> None:
    """Merge THEIRS into OURS since BASE, refusing to write an invalid design."""
    from fsc.diff import diff_lines, diff_machines
    from fsc.diff.merge import MergeUnavailable, merge_designs
    from fsc.io.fsc_format import read_fsc_bytes

    path = design_path or ours
    data = {name: _read(p) for name, p in (("base", base), ("ours", ours), ("theirs", theirs))}
    try:
        result = merge_designs(data["base"], data["ours"], data["theirs"], path=path)
    except DesignLoadError as exc:
        where = ":".join(str(p) for p in (exc.file or path, exc.line, exc.column) if p)
        click.echo(f"{where}: error: {exc.message}", err=True)
        sys.exit(EXIT_UNUSABLE)
    except MergeUnavailable as exc:
        fail("merge", str(exc))
    if result.ok:
        assert result.data is not None
        write_file(output or ours, result.data, "merge")
        click.echo(f"fsc merge: {path}: merged", err=True)
        return
    if result.conflicts:
        click.echo(f"fsc merge: error: {path}: both sides changed the same part "
                   f"({result.conflicts} conflicting region(s)); nothing written", err=True)
    else:
        for d in result.diagnostics:
            click.echo(d.format(), err=True)
        click.echo(f"fsc merge: error: {path}: the merged design would not pass fsc check; "
                   "nothing written", err=True)
    base_machine = read_fsc_bytes(data["base"], file=base).machine
    for name in ("ours", "theirs"):
        side = read_fsc_bytes(data[name], file=name).machine
        lines = diff_lines(diff_machines(base_machine, side)) or ["nothing"]
        click.echo(f"{name} changed:", err=True)
        for line in lines:
            click.echo(f"  {line}", err=True)
    sys.exit(EXIT_ERRORS)
