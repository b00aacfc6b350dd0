"""Atomic file writes: a crash or a full disk mid-save never damages the file already on disk.

The data goes to a temporary file in the same folder (so the final rename stays on one file
system), is flushed and fsync'ed, and only then renamed over the target; the folder is fsync'ed
too so the rename itself survives a power cut. On any failure the temporary file is removed
and the old file is left exactly as it was.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Replace ``path`` with ``data`` atomically; raises OSError and leaves ``path`` intact."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    # Keep the permissions of the file being replaced (mkstemp creates it 0600).
    try:
        mode = target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, temp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(temp_name, mode)
        os.replace(temp_name, target)
    except BaseException:
        try:
            os.unlink(temp_name)
        except FileNotFoundError:
            pass
        raise
    _fsync_folder(folder)


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # some platforms cannot open folders; the rename is still atomic
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
