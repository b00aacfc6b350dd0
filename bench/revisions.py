"""The revisions a bench's ``--against REV`` measures side by side: REV's sources checked out
in a temporary git worktree (removed afterwards), then the working tree's."""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable, Container, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
"""The project: the working tree's ``src`` is measured ("now"); ``tests.helpers`` makes the
designs."""


@contextmanager
def sources(root: Path, against: str | None) -> Iterator[list[tuple[str, Path]]]:
    """(column name, ``src`` folder) of each revision to measure: REV's first when
    ``against`` names one, then "now", the working tree under ``root``."""
    now = ("now", root / "src")
    if not against:
        yield [now]
        return
    tmp = tempfile.mkdtemp(prefix="fsc-bench-")
    subprocess.run(["git", "-C", str(root), "worktree", "add", "--detach", tmp, against],
                   check=True, capture_output=True)
    try:
        yield [(against[:10], Path(tmp) / "src"), now]
    finally:
        subprocess.run(["git", "-C", str(root), "worktree", "remove", "--force", tmp],
                       capture_output=True)


def medians(script: str, root: Path, against: str | None, runs: int, args: list[str],
            fastest: bool = False) -> tuple[dict[str, dict[str, float]], tuple[float, float]]:
    """Run ``script --json ARGS`` ``runs`` times per revision, the revisions taking turns
    (both meet the same load), each in a fresh process with that revision's ``src`` first on
    the path; the script prints its figures as one JSON object on its last line. Returns
    each revision's medians of its figures (``fastest``: the fastest run's) and the lowest
    and highest load average seen."""
    pick: Callable[[Iterable[float]], float] = min if fastest else statistics.median
    loads = [os.getloadavg()[0]]
    with sources(root, against) as revisions:
        samples: dict[str, list[dict[str, float]]] = {name: [] for name, _ in revisions}
        for _ in range(runs):
            for name, src in revisions:
                env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(src), str(root)]))
                out = subprocess.run([sys.executable, script, "--json", *args], env=env,
                                     check=True, capture_output=True, text=True).stdout
                samples[name].append(json.loads(out.strip().splitlines()[-1]))
                loads.append(os.getloadavg()[0])
    columns = {name: {key: pick(t[key] for t in taken if key in t) for key in taken[0]}
               for name, taken in samples.items()}
    return columns, (min(loads), max(loads))


def bench_arguments(description: str, runs: int = 1) -> argparse.ArgumentParser:
    """The options every side-by-side bench takes: ``--states``, ``--seed``, ``--against``,
    ``--runs``, ``--fastest`` and the ``--json`` of one measuring run (hidden)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--states", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--against", metavar="REV", help="also measure this git revision")
    parser.add_argument("--runs", type=int, default=runs, help="runs per revision (medians)")
    parser.add_argument("--fastest", action="store_true",
                        help="the fastest of the runs instead of their median (what the code "
                             "costs when the machine's speed does not vary)")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    return parser


def side_by_side(script: str, args: argparse.Namespace, *extra: str
                 ) -> tuple[dict[str, dict[str, float]], tuple[float, float]]:
    """:func:`medians` of ``script``, run with the options of :func:`bench_arguments` it was
    given (``args``) and ``extra`` ones of its own."""
    return medians(script, ROOT, args.against, args.runs,
                   ["--states", str(args.states), "--seed", str(args.seed), *extra],
                   fastest=args.fastest)


def runs_said(args: argparse.Namespace, loads: tuple[float, float]) -> str:
    """How the figures were taken, for a bench's title: "median of 3 run(s) each; ..."."""
    return (f"{'fastest' if args.fastest else 'median'} of {args.runs} run(s) each; "
            f"load average {loads[0]:.1f}-{loads[1]:.1f}")


def print_columns(title: str, columns: dict[str, dict[str, float]], digits: int = 3,
                  counts: Container[str] = ()) -> None:
    """``title``, then each figure of the last revision with every revision's value side by
    side and, for two, the ratio of the first to the second; the ``counts`` (numbers of
    things, not times) as whole numbers without a ratio."""
    names = list(columns)
    width = max(len(key) for key in columns[names[-1]]) + 2
    print(title)
    print(f"  {'':{width}}" + "".join(f"{n:>12}" for n in names)
          + ("       ratio" if len(names) == 2 else ""))
    for key in columns[names[-1]]:
        values = [columns[n].get(key) for n in names]
        shown = 0 if key in counts else digits
        cells = "".join(f"{v:12.{shown}f}" if v is not None else f"{'-':>12}"
                        for v in values)
        ratio = ""
        if len(names) == 2 and key not in counts and values[0] and values[1]:
            ratio = f"{values[0] / values[1]:11.1f}x"
        print(f"  {key:{width}}{cells}{ratio}")
