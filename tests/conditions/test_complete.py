"""Completion candidates at the cursor for the condition editor."""

from __future__ import annotations

from fsc.conditions import ConditionContext, completions
from fsc.model import Constant, Machine
from fsc.platform import load_profile

SOCCER = load_profile("soccer")
CTX = ConditionContext.for_design(Machine(constants=[Constant("near", "2.5")]), SOCCER)


def labels(text, cursor=None, ctx=CTX):
    return [c.label for c in completions(text, cursor, ctx)]


def test_robot_fields_after_robot_dot():
    assert labels("robot.ba") == ["ball.angle", "ball.distance", "ball.lastseen", "ball.x",
                                  "ball.y", "ballknown"]
    assert labels("robot.ball.d") == ["ball.distance"]
    found = completions("robot.ball.d", None, CTX)
    assert found[0].kind == "field" and found[0].start == len("robot.")
    assert found[0].detail.startswith("float: distance to the ball")
    assert set(labels("robot.")) == set(SOCCER.fields)


def test_at_a_cursor_in_the_middle():
    text = "robot.fa && robot.ball.distance < 1"
    assert labels(text, cursor=8) == ["fallen"]
    assert labels("x < th && y", cursor=6) == ["threshold"]


def test_constants_functions_robot_and_keywords():
    found = completions("1 < ", None, CTX)
    kinds = {c.kind for c in found}
    assert kinds == {"constant", "function", "robot"}
    assert {"threshold", "near", "abs", "min", "max", "robot"} <= {c.label for c in found}
    near = next(c for c in found if c.label == "near")
    assert near.detail == "float = 2.5 (design)"
    assert labels("a && m") == ["max", "min"]
    assert labels("tr") == ["true"]
    assert labels("ro") == ["robot"]
    assert next(c for c in found if c.label == "abs").detail.startswith("abs(number) -> number")


def test_nothing_fits():
    assert labels("robot.zzz") == []
    assert labels("12") == []
    assert labels("other.x") == []


def test_without_a_platform():
    ctx = ConditionContext.for_design(Machine(), None)
    assert labels("robot.b", ctx=ctx) == []
    assert labels("m", ctx=ctx) == ["max", "min"]
