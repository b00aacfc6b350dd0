"""The functions conditions may call: the built-in table and what a profile declares.

:data:`BUILTIN_FUNCTIONS` is the one place that says what each built-in function does and how
every back end spells it: the implementation (the engine's evaluator and translated Python
call it), the Python name, the C++ callee, the ECMAScript callee (SCXML export) and its reading
by the guard analysis's solver. Adding a built-in function is one row here plus a test (and,
for a function a target language lacks, its helper in that target's runtime under
``fsc/codegen/templates``).

A parameter or return type ``"number"`` means int or float: the result is int when every
argument is int, float otherwise (C's usual arithmetic conversions).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class FunctionDecl:
    """A function that conditions may call."""

    name: str
    params: tuple[str, ...]
    """Parameter types: ``"bool"``, ``"int"``, ``"float"`` or ``"number"``."""
    returns: str
    description: str = ""
    cpp: str = ""
    """C++ spelling of the callee."""
    python: str = ""
    """Name the translated Python calls (a built-in's, or ``_fsc_fn_NAME`` for a platform
    function the host supplies, see :mod:`fsc.conditions.runtime`)."""
    ecmascript: str = ""
    """ECMAScript spelling of the callee (SCXML export); empty: the design cannot be exported."""
    builtin: bool = False
    implementation: Callable[..., Any] | None = field(default=None, compare=False, hash=False)
    """What a built-in computes (the evaluator and translated Python call it)."""
    solver: Callable[..., Any] | None = field(default=None, compare=False, hash=False)
    """The function over the guard analysis's solver terms: ``solver(ite, *args)``, with
    ``ite(condition, then, else)`` the solver's if-then-else (None: an uninterpreted function,
    as a platform's are)."""
    cpp_common_type: bool = False
    """The C++ callee is a template over one type (``std::min``): name the arguments' common
    type, since ``std::min(int64_t, double)`` does not deduce."""
    extra: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def signature(self) -> str:
        params = ", ".join(self.params)
        return f"{self.name}({params}) -> {self.returns}"


BUILTIN_FUNCTIONS: dict[str, FunctionDecl] = {
    f.name: f
    for f in (
        FunctionDecl("abs", ("number",), "number", "absolute value", cpp="std::abs",
                     python="abs", ecmascript="Math.abs", builtin=True, implementation=abs,
                     solver=lambda ite, x: ite(x >= 0, x, -x)),
        FunctionDecl("min", ("number", "number"), "number", "the smaller of two numbers",
                     cpp="std::min", python="min", ecmascript="Math.min", builtin=True,
                     implementation=min, cpp_common_type=True,
                     solver=lambda ite, x, y: ite(x <= y, x, y)),
        FunctionDecl("max", ("number", "number"), "number", "the larger of two numbers",
                     cpp="std::max", python="max", ecmascript="Math.max", builtin=True,
                     implementation=max, cpp_common_type=True,
                     solver=lambda ite, x, y: ite(x >= y, x, y)),
    )
}
"""Available in every design, with or without a platform."""


def builtin_implementations() -> dict[str, Callable[..., Any]]:
    """Python name -> implementation of every built-in (the namespace translations run in)."""
    return {f.python: f.implementation for f in BUILTIN_FUNCTIONS.values()
            if f.implementation is not None}
