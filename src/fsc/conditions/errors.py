"""Errors of the condition language."""

from __future__ import annotations

from fsc.errors import FscError


class ConditionError(FscError):
    """A condition that cannot be used; ``start``/``end`` are offsets into its text."""

    def __init__(self, message: str, start: int = 0, end: int | None = None,
                 code: str = "condition") -> None:
        super().__init__(message)
        self.message = message
        self.start = start
        self.end = start + 1 if end is None else end
        self.code = code

    def __str__(self) -> str:
        return f"{self.message} (at offset {self.start})"


class ConditionSyntaxError(ConditionError):
    """The text is not a condition of the language (SPEC section 4)."""

    def __init__(self, message: str, start: int = 0, end: int | None = None,
                 code: str = "condition-syntax") -> None:
        super().__init__(message, start, end, code)


class ConditionRuntimeError(ConditionError):
    """Evaluating a condition failed (division by zero, a robot field missing, ...)."""

    def __init__(self, message: str, start: int = 0, end: int | None = None,
                 code: str = "condition-runtime") -> None:
        super().__init__(message, start, end, code)
