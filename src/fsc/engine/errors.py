"""Errors the engine raises: at load (the design cannot run) and during a step."""

from __future__ import annotations

from fsc.errors import DesignLoadError, FscError
from fsc.quoting import brief


class EngineError(FscError):
    """Base class of the engine's errors."""


class EngineLoadError(EngineError, DesignLoadError):
    """The design cannot run on the engine: a raw-code condition, an unknown target, ...

    Carries ``file``, ``line`` and ``column`` when the element has a source position, and the
    id of the element concerned in ``element``.
    """

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 column: int | None = None, element: str | None = None) -> None:
        super().__init__(message, file=file, line=line, column=column)
        self.element = element


class StepError(EngineError):
    """An action or a condition raised during a step.

    ``step`` (0-based; None when a bare plain ``step()`` failed: it numbers nothing),
    ``state`` (the active leaf), ``kind`` (``"action"`` or ``"transition"``), ``element`` (the
    action or transition id) and ``owner`` (the state that holds it: the leaf or one of its
    ancestors) say where; ``__cause__`` is the original exception.
    """

    def __init__(self, *, step: int | None, state: str, kind: str, element: str, owner: str,
                 detail: str, cause: BaseException) -> None:
        self.step = step
        self.state = state
        self.kind = kind
        self.element = element
        self.owner = owner
        self.detail = detail
        where = f"step {step}, state {state}" if step is not None else f"state {state}"
        held = "" if owner == state else f" (of state {owner})"
        what = f"action {element}{held}" if kind == "action" else \
            f"transition {element}{held}, condition {brief(detail)}"
        super().__init__(f"{where}: {what} raised {type(cause).__name__}: {cause}")
