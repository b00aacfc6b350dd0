"""Diagnostics: what the checker, the readers and the condition checker say about a design.

A diagnostic names where (file, line, column; 1-based) and what element (a state or transition
id) it concerns, so that the command line can print ``FILE:LINE:COL: error: message`` and the
designer can select the element.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from enum import StrEnum

from fsc.quoting import shorten


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class Diagnostic:
    severity: Severity
    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    element: str | None = None
    """Id of the state or transition concerned (None: the machine or the file)."""
    code: str = ""
    """Short stable rule name, e.g. ``unreachable-state``; tests and filters use it."""
    related: tuple[str, ...] = ()
    """Other elements the diagnostic speaks of (the transitions that shadow this one...)."""
    witness: tuple[tuple[str, bool | int | float], ...] = ()
    """Inputs that show the finding (``(("robot.ballknown", True), ...)``), when it has some."""

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def at(self, file: str | None) -> Diagnostic:
        """The same diagnostic attributed to ``file``."""
        return replace(self, file=file)

    def format(self) -> str:
        """``FILE:LINE:COL: severity: message`` (SPEC section 7); missing parts are left out."""
        where = ":".join(str(p) for p in (self.file, self.line, self.column) if p is not None)
        prefix = f"{where}: " if where else ""
        return f"{prefix}{self.severity}: {shorten(self.message)}"

    def __str__(self) -> str:
        return self.format()

    def to_json_dict(self) -> dict:
        """The diagnostic for tools (``fsc check --format json``); absent places are null."""
        return {"file": self.file, "line": self.line, "column": self.column,
                "severity": str(self.severity), "code": self.code, "element": self.element,
                "message": self.message, "related": list(self.related),
                "witness": dict(self.witness)}


def error(message: str, **where) -> Diagnostic:
    return Diagnostic(Severity.ERROR, message, **where)


def warning(message: str, **where) -> Diagnostic:
    return Diagnostic(Severity.WARNING, message, **where)


def note(message: str, **where) -> Diagnostic:
    return Diagnostic(Severity.NOTE, message, **where)


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.is_error for d in diagnostics)


def sort_key(d: Diagnostic) -> tuple:
    return (d.file or "", d.line or 0, d.column or 0, d.severity.value, d.message)
