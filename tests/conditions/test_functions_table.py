"""A built-in function is one row of fsc.conditions.functions.BUILTIN_FUNCTIONS: the checker,
the evaluator, translated Python, C++, ECMAScript and the guard analysis all read that row."""

from __future__ import annotations

import pytest

from fsc.conditions import (
    ConditionContext,
    analyse_condition,
    compile_condition,
    evaluate,
    parse_condition,
    to_cpp,
    to_ecmascript,
)
from fsc.conditions.functions import BUILTIN_FUNCTIONS, FunctionDecl


@pytest.fixture
def hypot(monkeypatch):
    row = FunctionDecl("hypot", ("float", "float"), "float", "length of (x, y)",
                       cpp="std::hypot", python="_fsc_hypot", ecmascript="Math.hypot",
                       builtin=True, implementation=lambda x, y: (x * x + y * y) ** 0.5)
    monkeypatch.setitem(BUILTIN_FUNCTIONS, "hypot", row)
    return row


def test_a_new_row_is_known_everywhere(hypot):
    context = ConditionContext.for_design(None, None)
    text = "hypot(robot.x, robot.y) < 5.0"
    assert analyse_condition(text, context=context).errors == []
    expr = parse_condition(text)
    robot = {"x": 3.0, "y": 4.5}
    assert evaluate(expr, robot, context) is False
    compiled = compile_condition(expr, context)

    class Robot:
        x, y = 3.0, 3.9

    assert compiled(Robot()) is True
    assert "std::hypot(" in to_cpp(expr, context)
    assert to_ecmascript(expr, context) == "(Math.hypot(robot.x, robot.y) < 5.0)"


def test_every_row_spells_itself_in_every_language():
    for decl in BUILTIN_FUNCTIONS.values():
        assert decl.builtin and decl.implementation is not None, decl.name
        assert decl.python and decl.cpp and decl.ecmascript, decl.name
        assert decl.solver is not None, decl.name
