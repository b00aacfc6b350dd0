"""Atomic file writes: a crash or a full disk mid-save never damages the file already on disk.

The data goes to a temporary file in the same folder (so the final rename stays on one file
system), is flushed and fsync'ed, and only then renamed over the target; the folder is fsync'ed
too so the rename itself survives a power cut. On any failure the temporary file is removed
and the old file is left exactly as it was.

The temporary file is never a name someone could plant beforehand: where the system offers it
(Linux, ``O_TMPFILE``) it has no name at all while the data is written, so a killed process
leaves nothing behind, and it gets a random name only for the instant between linking and
renaming; elsewhere it is created with ``O_EXCL`` under an unpredictable name (``mkstemp``).
Neither way follows a symbolic link, and the rename replaces a link at the target rather than
writing through it, so no write ever lands outside the folder it was aimed at.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import secrets
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

PRIVATE = 0o600
"""Mode for files only their owner may read (recovery copies)."""


def atomic_write(path: str | os.PathLike[str], data: bytes, *, mode: int | None = None) -> None:
    """Replace ``path`` with ``data`` atomically; raises OSError and leaves ``path`` intact.

    ``mode``: the new file's permissions; by default those of the file replaced, else the
    umask's."""
    with atomic_open(path, mode=mode) as handle:
        handle.write(data)


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], *, mode: int | None = None
                ) -> Iterator[BinaryIO]:
    """A binary file to write ``path``'s new content into, as it comes (a long trace);
    it replaces ``path`` when the block ends normally and vanishes when it raises."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if mode is None:
        mode = _mode_of(target)
    temp = _Temporary(folder, target.name, mode)
    try:
        with os.fdopen(temp.fd, "wb", closefd=False) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        temp.commit(target)
    finally:
        temp.close()
    _fsync_folder(folder)


def _mode_of(target: Path) -> int:
    """The permissions of the file being replaced (a link: not what it points at)."""
    try:
        status = os.lstat(target)
    except FileNotFoundError:
        status = None
    if status is not None and not os.path.islink(target):
        return status.st_mode & 0o7777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


class _Temporary:
    """The file being written: unnamed (``O_TMPFILE``) or under a fresh random name."""

    def __init__(self, folder: Path, name: str, mode: int) -> None:
        self.folder, self.prefix, self.name = folder, f".{name}.", None
        flags = getattr(os, "O_TMPFILE", 0) if _LIBC is not None else 0
        self.fd = -1
        if flags:
            try:
                self.fd = os.open(folder, flags | os.O_RDWR | getattr(os, "O_CLOEXEC", 0),
                                  mode & 0o777)
            except OSError:  # a file system without unnamed files: use a named one
                self.fd = -1
        if self.fd < 0:
            self.fd, self.name = tempfile.mkstemp(prefix=self.prefix, suffix=".tmp", dir=folder)
        os.fchmod(self.fd, mode)  # mkstemp makes 0600, O_TMPFILE applies the umask

    def commit(self, target: Path) -> None:
        if self.name is None:  # give the unnamed file a name only now, then rename it
            self.name = self._link() or self._copy()
        os.replace(self.name, target)
        self.name = None  # renamed: nothing left to remove

    def _link(self) -> str | None:
        """A fresh random name linked to the unnamed file; None where linking is refused."""
        for _ in range(100):
            candidate = str(self.folder / f"{self.prefix}{secrets.token_hex(8)}.tmp")
            result = _linkat(f"/proc/self/fd/{self.fd}", candidate)
            if result == 0:
                return candidate
            if result != errno.EEXIST:
                return None
        raise FileExistsError(f"no free temporary name in {self.folder}")

    def _copy(self) -> str:
        """The unnamed file's data copied into a named temporary (no /proc, no linkat)."""
        fd, name = tempfile.mkstemp(prefix=self.prefix, suffix=".tmp", dir=self.folder)
        try:
            os.fchmod(fd, os.fstat(self.fd).st_mode & 0o7777)
            offset = 0
            while chunk := os.pread(self.fd, 1 << 20, offset):
                os.write(fd, chunk)
                offset += len(chunk)
            os.fsync(fd)
        except BaseException:
            os.close(fd)
            os.unlink(name)
            raise
        os.close(fd)
        return name

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1
        if self.name is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(self.name)
            self.name = None


def _linkat(source: str, destination: str) -> int:
    """``linkat(source, destination, AT_SYMLINK_FOLLOW)``: 0, or the errno. Python's
    ``os.link`` links the ``/proc/self/fd`` entry itself instead of the file it stands for."""
    function = getattr(_LIBC, "linkat", None)
    if function is None:
        return errno.ENOSYS
    at_fdcwd, at_symlink_follow = -100, 0x400
    if function(at_fdcwd, os.fsencode(source), at_fdcwd, os.fsencode(destination),
                at_symlink_follow) == 0:
        return 0
    return ctypes.get_errno() or errno.EIO


try:
    _LIBC: ctypes.CDLL | None = ctypes.CDLL(None, use_errno=True)
except OSError:  # no C library to call: named temporaries only
    _LIBC = None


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
