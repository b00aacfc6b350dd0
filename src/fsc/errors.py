"""The one exception hierarchy of the package: every error we raise on purpose is an FscError."""

from __future__ import annotations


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
