"""Parsing: C precedence and associativity, both operator spellings, literals, spans, and a
clear syntax error (with offsets) for everything else."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from fsc.conditions import (
    Binary,
    Call,
    ConditionSyntaxError,
    Literal,
    Name,
    Unary,
    parse_condition,
)
from fsc.conditions.nodes import walk
from helpers.conditions import CONSTANTS, FIELDS, generated


def show(e) -> str:
    """Fully parenthesised C spelling of a tree: what the parser understood."""
    if isinstance(e, Binary):
        return f"({show(e.left)} {e.op} {show(e.right)})"
    if isinstance(e, Unary):
        return f"({e.op}{show(e.operand)})"
    if isinstance(e, Call):
        return f"{e.func}({', '.join(show(a) for a in e.args)})"
    if isinstance(e, Name):
        return e.dotted
    return repr(e.value)


PRECEDENCE = [
    # (text, how C groups it)
    ("a || b && c", "(a || (b && c))"),
    ("a && b || c", "((a && b) || c)"),
    ("a || b || c", "((a || b) || c)"),
    ("a && b == c", "(a && (b == c))"),
    ("a == b < c", "(a == (b < c))"),
    ("a < b == c < d", "((a < b) == (c < d))"),
    ("a == b == c", "((a == b) == c)"),
    ("a != b == c", "((a != b) == c)"),
    ("a < b + c", "(a < (b + c))"),
    ("a + b < c", "((a + b) < c)"),
    ("a + b * c", "(a + (b * c))"),
    ("a * b + c", "((a * b) + c)"),
    ("a - b - c", "((a - b) - c)"),
    ("a / b / c", "((a / b) / c)"),
    ("a % b * c", "((a % b) * c)"),
    ("a - b + c", "((a - b) + c)"),
    ("-a * b", "((-a) * b)"),
    ("- -a", "(-(-a))"),
    ("!a == b", "((!a) == b)"),
    ("not a == b", "((!a) == b)"),
    ("!a && b", "((!a) && b)"),
    ("not a and b or c", "(((!a) && b) || c)"),
    ("!!a", "(!(!a))"),
    ("(a || b) && c", "((a || b) && c)"),
    ("a * (b + c)", "(a * (b + c))"),
    ("-abs(a) < max(b, c + 1)", "((-abs(a)) < max(b, (c + 1)))"),
    ("robot.ball.distance < threshold", "(robot.ball.distance < threshold)"),
    ("a < b < c", "((a < b) < c)"),
    ("+a - b", "((+a) - b)"),
    ("a >= b != c <= d", "((a >= b) != (c <= d))"),
]


@pytest.mark.parametrize(("text", "grouped"), PRECEDENCE)
def test_precedence_table(text, grouped):
    assert show(parse_condition(text)) == grouped


def test_python_and_c_spellings_give_the_same_tree():
    assert parse_condition("not a and b or c") == parse_condition("!a && b || c")
    assert parse_condition("True or False") == parse_condition("true || false")


def test_keywords_are_whole_words():
    assert parse_condition("order or android") == Binary(
        "||", Name(("order",)), Name(("android",)))
    assert parse_condition("notable") == Name(("notable",))
    assert parse_condition("robot.notice") == Name(("robot", "notice"))


@pytest.mark.parametrize(("text", "value"), [
    ("0", 0), ("42", 42), ("9223372036854775807", 2**63 - 1), ("0.3", 0.3), (".5", 0.5),
    ("5.", 5.0), ("1e3", 1000.0), ("2.5E-2", 0.025), ("true", True), ("false", False),
    ("True", True), ("False", False),
])
def test_literals(text, value):
    node = parse_condition(text)
    assert isinstance(node, Literal)
    assert node.value == value and type(node.value) is type(value)


def test_empty_text_is_none():
    assert parse_condition("") is None
    assert parse_condition("  \n ") is None


def test_every_node_has_its_span():
    text = "not (robot.ball.distance < 0.3) && abs(robot.ball.angle) <= max(1, 2)"
    tree = parse_condition(text)
    spans = {show(n): text[n.start:n.end] for n in walk(tree)}
    assert spans["robot.ball.distance"] == "robot.ball.distance"
    assert spans["(robot.ball.distance < 0.3)"] == "(robot.ball.distance < 0.3)"
    assert spans["(!(robot.ball.distance < 0.3))"] == "not (robot.ball.distance < 0.3)"
    assert spans["abs(robot.ball.angle)"] == "abs(robot.ball.angle)"
    assert spans["max(1, 2)"] == "max(1, 2)"
    assert spans["1"] == "1"
    assert tree.start == 0 and tree.end == len(text)
    assert tree.spelling == "&&" and tree.left.spelling == "not"


SYNTAX_ERRORS = [
    # (text, offset of the error, words the message must contain)
    ("a = b", 2, "'=='"),
    ("a & b", 2, "'&&'"),
    ("a | b", 2, "'||'"),
    ("robot.name == \"x\"", 14, "string"),
    ("a && ", 3, "end of condition"),
    ("(a", 1, "')'"),
    ("a b", 2, "unexpected 'b'"),
    (")", 0, "unexpected ')'"),
    ("f(1,)", 4, "expression"),
    ("a ? b : c", 2, "?:"),
    ("x;", 1, "statement"),
    ("a[1]", 1, "'['"),
    ("0.3f", 3, "unexpected"),
    ("007 > 1", 0, "leading zeros"),
    ("99999999999999999999 > 1", 0, "64-bit"),
    ("1e999 > 1", 0, "too large"),
    ("robot.__class__", 6, "'_'"),
    ("robot._private", 6, "'_'"),
    ("__import__(1)", 0, "'_'"),
    ("robot.a.__dict__ == 1", 8, "'_'"),
    ("a ->b", 3, "unexpected '>'"),
]


@pytest.mark.parametrize(("text", "offset", "words"), SYNTAX_ERRORS)
def test_syntax_errors_have_a_message_and_an_offset(text, offset, words):
    with pytest.raises(ConditionSyntaxError) as info:
        parse_condition(text)
    assert info.value.start == offset
    assert info.value.end > info.value.start
    assert words in info.value.message


def test_underscore_names_have_their_own_code():
    with pytest.raises(ConditionSyntaxError) as info:
        parse_condition("robot.__class__")
    assert info.value.code == "underscore-name"
    assert (info.value.start, info.value.end) == (6, 15)


@settings(max_examples=300, deadline=None, database=None)
@given(generated(FIELDS, CONSTANTS))
def test_minimal_parentheses_mean_what_full_parentheses_say(example):
    # The generator prints each random tree twice: with as few parentheses as C precedence
    # allows (and mixed spellings), and fully parenthesised; the parser must agree.
    assert parse_condition(example.text) == parse_condition(example.full)
