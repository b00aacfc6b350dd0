"""The condition language's syntax tree: small immutable nodes, each with its source span.

``start`` and ``end`` are 0-based character offsets into the condition text (``end``
exclusive), so a diagnostic can underline exactly the part it is about. Operators are stored in
their C spelling (``!``, ``&&``, ``||``); ``spelling`` keeps what was written (``not``) for
messages. Spans, spellings and parentheses do not take part in equality: ``a and b`` equals
``a && b``.
"""

from __future__ import annotations

from dataclasses import dataclass, field


def _meta(default):
    return field(default=default, compare=False)


@dataclass(frozen=True, slots=True)
class Literal:
    value: bool | int | float
    start: int = _meta(0)
    end: int = _meta(0)
    parens: bool = _meta(False)


@dataclass(frozen=True, slots=True)
class Name:
    """A possibly dotted name: ``threshold`` or ``robot.ball.distance``."""

    parts: tuple[str, ...]
    start: int = _meta(0)
    end: int = _meta(0)
    parens: bool = _meta(False)

    @property
    def dotted(self) -> str:
        return ".".join(self.parts)

    @property
    def is_robot(self) -> bool:
        return self.parts[0] == "robot"

    @property
    def field(self) -> str:
        """The robot field named (``ball.distance`` for ``robot.ball.distance``)."""
        return ".".join(self.parts[1:])


@dataclass(frozen=True, slots=True)
class Unary:
    op: str
    """``!``, ``-`` or ``+`` (unary plus: a numeric no-op, as in C and Python)."""
    operand: Expr
    start: int = _meta(0)
    end: int = _meta(0)
    parens: bool = _meta(False)
    spelling: str = _meta("")


@dataclass(frozen=True, slots=True)
class Binary:
    op: str
    """One of ``|| && == != < <= > >= + - * / %``."""
    left: Expr
    right: Expr
    start: int = _meta(0)
    end: int = _meta(0)
    parens: bool = _meta(False)
    spelling: str = _meta("")
    op_start: int = _meta(0)


@dataclass(frozen=True, slots=True)
class Call:
    func: str
    args: tuple[Expr, ...]
    start: int = _meta(0)
    end: int = _meta(0)
    parens: bool = _meta(False)
    name_end: int = _meta(0)


Expr = Literal | Name | Unary | Binary | Call

LOGICAL = frozenset({"&&", "||"})
EQUALITY = frozenset({"==", "!="})
RELATIONAL = frozenset({"<", "<=", ">", ">="})
COMPARISON = EQUALITY | RELATIONAL
ARITHMETIC = frozenset({"+", "-", "*", "/", "%"})


def walk(expr: Expr):
    """Every node of ``expr``, parents before children, left to right."""
    yield expr
    if isinstance(expr, Unary):
        yield from walk(expr.operand)
    elif isinstance(expr, Binary):
        yield from walk(expr.left)
        yield from walk(expr.right)
    elif isinstance(expr, Call):
        for arg in expr.args:
            yield from walk(arg)
