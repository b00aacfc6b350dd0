"""Parse condition text into the syntax tree of :mod:`fsc.conditions.nodes`.

The grammar (``grammar.lark``) is parsed by Lark's LALR parser with the tree built inline, which
keeps one parse well under a millisecond. Lark's exceptions are turned into
:class:`ConditionSyntaxError` with a readable message and the offending offsets; names that
begin with ``_`` (``robot.__class__``) are rejected here, so no tree ever holds one.
"""

from __future__ import annotations

import math
from functools import cache
from importlib import resources
from typing import cast

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken, VisitError

from fsc.conditions.errors import ConditionSyntaxError
from fsc.conditions.limits import MAX_DEPTH, MAX_LENGTH
from fsc.conditions.nodes import Binary, Call, Expr, Literal, Name, Unary
from fsc.reserved import reserved_in

INT64_MAX = 2**63 - 1

# Python spellings -> the C spelling stored in the tree.
_CANONICAL = {"or": "||", "and": "&&", "not": "!"}

# How Lark's terminal names read in a message.
_TERMINAL_TEXT = {
    "RPAR": "')'", "LPAR": "'('", "COMMA": "','", "$END": "the end of the condition",
}
_OPERATOR_TERMINALS = {"OR", "AND", "KW_OR", "KW_AND", "EQOP", "RELOP", "ADDOP", "MULOP"}
_OPERAND_TERMINALS = {"NAME", "INT", "DECIMAL", "TRUE", "FALSE", "PY_TRUE", "PY_FALSE"}


class _Builder(Transformer):
    """Builds nodes while LALR reduces (Lark calls one method per grammar alternative)."""

    def int_literal(self, children):
        (tok,) = children
        text = str(tok)
        if len(text) > 1 and text[0] == "0":
            raise ConditionSyntaxError(
                f"'{text}': leading zeros are not allowed (C would read an octal number)",
                tok.start_pos, tok.end_pos)
        value = int(text)
        if value > INT64_MAX:
            raise ConditionSyntaxError(
                f"integer {text} is out of range (integers are 64-bit, at most {INT64_MAX})",
                tok.start_pos, tok.end_pos, code="literal-range")
        return Literal(value, tok.start_pos, tok.end_pos)

    def float_literal(self, children):
        (tok,) = children
        value = float(tok)
        if math.isinf(value):
            raise ConditionSyntaxError(f"number {tok} is too large", tok.start_pos,
                                       tok.end_pos, code="literal-range")
        return Literal(value, tok.start_pos, tok.end_pos)

    def true_literal(self, children):
        (tok,) = children
        return Literal(True, tok.start_pos, tok.end_pos)

    def false_literal(self, children):
        (tok,) = children
        return Literal(False, tok.start_pos, tok.end_pos)

    def name(self, children):
        for tok in children:
            _require_public(tok)
        return Name(tuple(str(t) for t in children), children[0].start_pos, children[-1].end_pos)

    def call(self, children):
        func, _lpar, arguments, rpar = children
        _require_public(func)
        args = tuple(arguments) if arguments is not None else ()
        return Call(str(func), args, func.start_pos, rpar.end_pos, name_end=func.end_pos)

    def arguments(self, children):
        return [c for c in children if not isinstance(c, Token)]

    def group(self, children):
        lpar, inner, rpar = children
        # The node keeps its meaning; its span grows to the parentheses.
        return type(inner)(**{**_fields(inner), "start": lpar.start_pos, "end": rpar.end_pos,
                              "parens": True})

    def unary(self, children):
        op, operand = children
        return Unary(_CANONICAL.get(str(op), str(op)), operand, op.start_pos, operand.end,
                     spelling=str(op))

    def binary(self, children):
        left, op, right = children
        return Binary(_CANONICAL.get(str(op), str(op)), left, right, left.start, right.end,
                      spelling=str(op), op_start=op.start_pos)


def _fields(node) -> dict:
    return {name: getattr(node, name) for name in node.__slots__}


def _require_public(tok: Token) -> None:
    if tok.startswith("_"):
        raise ConditionSyntaxError(
            f"'{tok}': names may not begin with '_'", tok.start_pos or 0, tok.end_pos,
            code="underscore-name")
    language = reserved_in(str(tok))
    if language is not None:
        raise ConditionSyntaxError(
            f"'{tok}' is a reserved word in {language}, so no back end could read it: "
            "rename the field, constant or function", tok.start_pos or 0, tok.end_pos,
            code="reserved-name")


@cache
def _parser() -> Lark:
    grammar = resources.files("fsc.conditions").joinpath("grammar.lark").read_text("utf-8")
    return Lark(grammar, parser="lalr", lexer="contextual", transformer=_Builder(),
                maybe_placeholders=True)


def parse_condition(text: str) -> Expr | None:
    """The tree of ``text``; None when it is empty (always true). Raises ConditionSyntaxError."""
    if not text.strip():
        return None
    if len(text) > MAX_LENGTH:
        raise too_long(text)
    try:
        # Lark types parse() as returning a Tree; with a transformer it returns what the
        # transformer builds (_Builder: an Expr).
        expr = cast(Expr, _parser().parse(text))
    except VisitError as exc:  # an error raised while building a node
        if isinstance(exc.orig_exc, ConditionSyntaxError):
            raise exc.orig_exc from None
        raise
    except UnexpectedInput as exc:
        raise _syntax_error(text, exc) from None
    _require_shallow(expr)
    return expr


def too_long(text: str) -> ConditionSyntaxError:
    return ConditionSyntaxError(
        f"the condition is {len(text):,} characters long; at most {MAX_LENGTH:,} are allowed",
        0, len(text), code="condition-too-long")


def _require_shallow(expr: Expr) -> None:
    """Refuse a tree deeper than MAX_DEPTH (walked without recursion: it may be very deep)."""
    stack: list[tuple[Expr, int]] = [(expr, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ConditionSyntaxError(
                f"the condition nests operators more than {MAX_DEPTH} deep; split it "
                "with constants or simplify it", node.start, node.end, code="too-deep")
        if isinstance(node, Binary):
            stack += [(node.left, depth + 1), (node.right, depth + 1)]
        elif isinstance(node, Unary):
            stack.append((node.operand, depth + 1))
        elif isinstance(node, Call):
            stack += [(arg, depth + 1) for arg in node.args]


def _syntax_error(text: str, exc: UnexpectedInput) -> ConditionSyntaxError:
    if isinstance(exc, UnexpectedCharacters):
        # Lark declares pos_in_stream as None on UnexpectedInput; this subclass sets the offset.
        pos = cast(int, exc.pos_in_stream)
        return ConditionSyntaxError(_unexpected_character(text, pos), pos, pos + 1)
    if isinstance(exc, UnexpectedToken):
        tok = exc.token
        try:  # what is really acceptable here (exc.expected may hold LALR look-ahead noise)
            accepted = exc.interactive_parser.accepts()
        except Exception:  # noqa: BLE001 - best effort only; fall back to Lark's own list
            accepted = exc.expected
        expected = _expected_text(set(accepted))
        if tok.type == "$END":
            end = len(text.rstrip())
            return ConditionSyntaxError(
                f"unexpected end of condition: expected {expected}", max(end - 1, 0), end)
        return ConditionSyntaxError(f"unexpected '{tok}': expected {expected}",
                                    tok.start_pos, tok.end_pos)
    pos = getattr(exc, "pos_in_stream", 0) or 0
    return ConditionSyntaxError("syntax error", pos, pos + 1)


def _unexpected_character(text: str, pos: int) -> str:
    char = text[pos]
    two = text[pos:pos + 2]
    if char in "\"'":
        return "there are no string literals in conditions"
    if char == "=" and two != "==":
        return "'=' is assignment: write '==' to compare"
    if char == "&":
        return "'&' is not an operator here: write '&&' (or 'and')"
    if char == "|":
        return "'|' is not an operator here: write '||' (or 'or')"
    if char == ";":
        return "unexpected ';': a condition is an expression, not a statement"
    if char == "?":
        return "the ?: operator is not part of the condition language"
    if char in "~^[]{}":
        return f"'{char}' is not part of the condition language"
    return f"unexpected character {char!r}"


def _expected_text(expected: set[str]) -> str:
    if expected & _OPERAND_TERMINALS:
        return "an expression"
    parts = []
    if expected & _OPERATOR_TERMINALS:
        parts.append("an operator")
    parts += [_TERMINAL_TEXT[t] for t in ("RPAR", "COMMA", "LPAR", "$END") if t in expected]
    if not parts:
        return "something else"
    return ", ".join(parts[:-1]) + " or " + parts[-1] if len(parts) > 1 else parts[0]
