"""The one exception hierarchy of the package (every error we raise on purpose is an FscError)
and how an error is put in words for a user: its place, its message, an OS error's reason."""

from __future__ import annotations

import errno
import os
from pathlib import Path


class FscError(Exception):
    """Base class of every error FSC Designer raises on purpose."""


class ModelError(FscError, ValueError):
    """An edit that would make the design invalid (duplicate id, invalid identifier, ...)."""


class DesignLoadError(FscError):
    """A design file that cannot be used at all (unreadable, not XML, wrong root)."""

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 column: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.column = column

    def __str__(self) -> str:
        where = ":".join(str(p) for p in (self.file, self.line, self.column) if p is not None)
        return f"{where}: {self.message}" if where else self.message


def error_place(exc: BaseException) -> tuple[str | None, int | None, int | None]:
    """The ``(file, line, column)`` an error carries (DesignLoadError, CodegenError, ...);
    Nones for an error that carries no place. Read by name since these classes share no base
    that declares the attributes."""
    return getattr(exc, "file", None), getattr(exc, "line", None), getattr(exc, "column", None)


def error_message(exc: BaseException) -> str:
    """An error's message without its place (``message`` when it has one), else ``str(exc)``."""
    return getattr(exc, "message", None) or str(exc)


def os_reason(exc: OSError, path: str | os.PathLike[str] | None = None) -> str:
    """Why an OSError happened, in words, without ``[Errno N]`` or temporary file names.

    With ``path`` (the file the user named), a missing or non-folder parent is named, since
    "No such file or directory" does not say which part is missing.
    """
    if path is not None and exc.errno in (errno.ENOENT, errno.ENOTDIR):
        parent = Path(path).parent
        for folder in (parent, *parent.parents):
            if folder.is_file():
                return f"{folder} is a file, not a folder"
            if folder.is_dir():
                if folder != parent:
                    missing = parent.relative_to(folder).parts[0]
                    return f"folder {folder / missing} does not exist"
                break
    if exc.errno == errno.EISDIR:
        return "it is a folder, not a file"
    return exc.strerror or str(exc)


def not_a_folder(path: str | os.PathLike[str]) -> str | None:
    """Why ``path`` cannot be (or become) a folder because a file is in the way, or None."""
    target = Path(path)
    for folder in (target, *target.parents):
        if folder.is_dir():
            return None
        if folder.exists():
            return "it is a file, not a folder" if folder == target else \
                f"{folder} is a file, not a folder"
    return None
