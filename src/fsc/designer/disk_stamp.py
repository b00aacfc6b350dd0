"""Noticing that a design file changed on disk behind a window's back.

Two windows (of one designer or of two) on one file, or another program writing it, would each
save over the other's work without a word. A window notes the file's :class:`DiskStamp` when
it reads or writes the file; before saving over it, a different stamp means someone else wrote
it since, and the window asks before replacing it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class DiskStamp:
    """What identifies one version of a file on disk: its inode, size and modification time
    (nanoseconds). An atomic save gives a new inode, so even a same-size rewrite within one
    clock tick shows."""

    inode: int
    size: int
    mtime_ns: int

    @classmethod
    def of(cls, path: str | os.PathLike[str]) -> DiskStamp | None:
        """The file's stamp now; None when there is no such file."""
        try:
            status = Path(path).stat()
        except OSError:
            return None
        return cls(status.st_ino, status.st_size, status.st_mtime_ns)


def changed_since(path: str | os.PathLike[str], stamp: DiskStamp | None) -> bool:
    """Whether ``path`` is not the version ``stamp`` noted (a file that appeared or vanished
    counts as changed; no stamp noted: nothing to compare with, not changed)."""
    if stamp is None:
        return False
    return DiskStamp.of(path) != stamp
