"""Functions every profile offers to conditions, with their Python and C++ spellings.

This is the one place that says how ``abs``, ``min`` and ``max`` are written in each back end.
A parameter or return type ``"number"`` means int or float: the result is int when every
argument is int, float otherwise (C's usual arithmetic conversions).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class FunctionDecl:
    """A function that conditions may call."""

    name: str
    params: tuple[str, ...]
    """Parameter types: ``"bool"``, ``"int"``, ``"float"`` or ``"number"``."""
    returns: str
    description: str = ""
    cpp: str = ""
    """C++ spelling of the callee; for ``number`` functions, a template taking the type."""
    python: str = ""
    """Name the translated Python calls; the engine provides it (see fsc.conditions.runtime)."""
    builtin: bool = False
    extra: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def signature(self) -> str:
        params = ", ".join(self.params)
        return f"{self.name}({params}) -> {self.returns}"


BUILTIN_FUNCTIONS: dict[str, FunctionDecl] = {
    f.name: f
    for f in (
        FunctionDecl("abs", ("number",), "number", "absolute value", cpp="std::abs",
                     python="abs", builtin=True),
        FunctionDecl("min", ("number", "number"), "number", "the smaller of two numbers",
                     cpp="std::min", python="min", builtin=True),
        FunctionDecl("max", ("number", "number"), "number", "the larger of two numbers",
                     cpp="std::max", python="max", builtin=True),
    )
}
"""Available in every design, with or without a platform."""
