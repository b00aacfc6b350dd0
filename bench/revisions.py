"""The revisions a bench's ``--against REV`` measures side by side: REV's sources checked out
in a temporary git worktree (removed afterwards), then the working tree's."""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path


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
            pick: Callable[[Iterable[float]], float] = statistics.median
            ) -> tuple[dict[str, dict[str, float]], tuple[float, float]]:
    """Run ``script --json ARGS`` ``runs`` times per revision, the revisions taking turns
    (both meet the same load), each in a fresh process with that revision's ``src`` first on
    the path; the script prints its figures as one JSON object on its last line. Returns
    each revision's medians of its figures (or what ``pick`` makes of the runs' figures:
    ``min``, the fastest) and the lowest and highest load average seen."""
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
