"""The revisions a bench's ``--against REV`` measures side by side: REV's sources checked out
in a temporary git worktree (removed afterwards), then the working tree's."""

from __future__ import annotations

import subprocess
import tempfile
from collections.abc import Iterator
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
