"""Checking one condition: every diagnostic kind with its offsets, suggestions, the legacy
form, raw target code, constants, and platform-less designs (syntax only)."""

from __future__ import annotations

import pytest

from fsc.conditions import ConditionContext, analyse_condition, check_condition
from fsc.diagnostics import Severity
from fsc.model import Constant, Machine
from fsc.platform import FunctionDecl, load_profile

SOCCER = load_profile("soccer")
CTX = ConditionContext.for_design(None, SOCCER)
TYPED = ConditionContext.typed(
    {"ballknown": "bool", "ball.distance": "float", "count": "int"},
    {"threshold": 0.3, "limit": 3, "enabled": True},
    [FunctionDecl("clamp", ("float", "float", "float"), "float"),
     FunctionDecl("parity", ("int",), "int")])


def issues(text, context=CTX, lang=None):
    return [(i.code, i.severity.value, text[i.start:i.end])
            for i in analyse_condition(text, lang=lang, context=context).issues]


def only(text, context=CTX):
    found = analyse_condition(text, context=context).issues
    assert len(found) == 1, found
    return found[0]


# Every diagnostic kind: (text, code, severity, the part of the text it underlines)
KINDS = [
    ("robot.ballknown &&", "condition-syntax", "error", "&"),
    ("robot.__class__", "underscore-name", "error", "__class__"),
    ("robot.ball.distance < 99999999999999999999", "literal-range", "error",
     "99999999999999999999"),
    ("robot.ball.distanse < threshold", "unknown-name", "error", "robot.ball.distanse"),
    ("robot.ball.distance < treshold", "unknown-name", "error", "treshold"),
    ("robot.ball < 1", "unknown-name", "error", "robot.ball"),
    ("robot", "unknown-name", "error", "robot"),
    ("ballknown", "unknown-name", "error", "ballknown"),
    ("ab(robot.ball.angle) < 1", "unknown-function", "error", "ab"),
    ("abs(1, 2) < 1", "arity", "error", "abs(1, 2)"),
    ("min(1) < 1", "arity", "error", "min(1)"),
    ("robot.ballknown + 1 > 0", "type-mismatch", "error", "robot.ballknown"),
    ("!robot.ball.distance", "type-mismatch", "error", "!robot.ball.distance"),
    ("-robot.ballknown", "type-mismatch", "error", "-robot.ballknown"),
    ("robot.ballknown && robot.ball.distance", "type-mismatch", "error",
     "robot.ball.distance"),
    ("robot.ballknown == 1", "type-mismatch", "error", "robot.ballknown == 1"),
    ("robot.ballknown < true", "type-mismatch", "error", "robot.ballknown < true"),
    ("robot.ballknown * 2 > 1", "type-mismatch", "error", "robot.ballknown"),
    ("abs(robot.fallen) < 1", "type-mismatch", "error", "robot.fallen"),
    ("abs < 1", "type-mismatch", "error", "abs"),
    ("threshold(1)", "unknown-function", "error", "threshold"),
    ("robot.ball.distance", "not-bool", "error", "robot.ball.distance"),
    ("robot.ball.distance - threshold", "not-bool", "error",
     "robot.ball.distance - threshold"),
]


@pytest.mark.parametrize(("text", "code", "severity", "underlined"), KINDS)
def test_every_diagnostic_kind(text, code, severity, underlined):
    assert issues(text) == [(code, severity, underlined)]


def test_warnings_and_notes():
    assert issues("not robot.ballknown == robot.fallen") == [
        ("not-precedence", "warning", "not robot.ballknown == robot.fallen")]
    assert issues("robot.ballknown == robot.fallen == true") == [
        ("chained-comparison", "warning", "robot.ballknown == robot.fallen == true")]
    assert issues("robot.ball.distance < robot.ball.distance") == [
        ("self-comparison", "warning", "robot.ball.distance < robot.ball.distance")]
    assert issues("(not robot.ballknown) == robot.fallen") == []
    assert issues("robot.ballknown == (robot.fallen == true)") == []


def test_typed_functions_and_int_float_rules():
    assert analyse_condition("clamp(robot.count, 0, 1.5) > 1", context=TYPED).ok
    assert issues("parity(robot.ball.distance) == 0", TYPED) == [
        ("type-mismatch", "error", "robot.ball.distance")]
    assert issues("clamp(1, 2) > 0", TYPED) == [("arity", "error", "clamp(1, 2)")]
    for text, t in [("robot.count + 1", "int"), ("robot.count / 2", "float"),
                    ("robot.count % limit", "int"), ("robot.count * threshold", "float"),
                    ("min(robot.count, 2)", "int"), ("max(robot.count, 2.0)", "float"),
                    ("abs(-robot.count)", "int"), ("enabled", "bool")]:
        assert analyse_condition(text, context=TYPED).type == t, text
    assert analyse_condition("robot.count == robot.ball.distance", context=TYPED).ok


def test_errors_do_not_cascade():
    # One unknown name gives one error, not one per enclosing operator.
    assert issues("!(robot.nothing + 1 < 2) && robot.ballknown") == [
        ("unknown-name", "error", "robot.nothing")]


@pytest.mark.parametrize(("text", "suggestion"), [
    ("robot.ball.distanse < 1", "did you mean 'robot.ball.distance'?"),
    ("robot.bal.distance < 1", "did you mean 'robot.ball.distance'?"),
    ("robot.BallKnown", "did you mean 'robot.ballknown'?"),
    ("robot.balknown", "did you mean 'robot.ballknown'?"),
    ("robot.ball.distance < treshold", "did you mean 'threshold'?"),
    ("robot.ball.distance < Threshold", "did you mean 'threshold'?"),
    ("mx(1, 2) < 3", "did you mean 'max'?"),
    ("ballknown", "robot fields are written 'robot.ballknown'"),
    ("robot.ball < 1", "robot.ball.distance"),
])
def test_suggestions(text, suggestion):
    assert suggestion in only(text).message


def test_no_suggestion_when_nothing_is_close():
    message = only("robot.xyzzy").message
    assert "did you mean" not in message
    assert "platform 'soccer'" in message


def test_legacy_form_is_read_as_its_condition():
    text = "if (robot.ball.distance < threshold)\n    return true;"
    a = analyse_condition(text, context=CTX)
    assert a.kind == "expr" and a.ok and a.legacy and a.type == "bool"
    assert a.expr_text == "robot.ball.distance < threshold"
    assert [(i.code, i.severity) for i in a.issues] == [("legacy-condition", Severity.NOTE)]
    # Offsets of errors inside the legacy form are those of the full text.
    text = " if (robot.ball.distanse < threshold) return true;"
    (note, err) = analyse_condition(text, context=CTX).issues
    assert text[err.start:err.end] == "robot.ball.distanse"
    for legacy in (" if (robot.ballknown) return true;", "if(!robot.ballknown)return true;",
                   "if ( robot.ballknown )\n\treturn  true ;\n",
                   "if (robot.ballknown) return true"):
        assert analyse_condition(legacy, context=CTX).legacy, legacy


def test_other_cpp_is_not_legacy_and_suggests_lang():
    a = analyse_condition("if (robot.ballknown) return false;", context=CTX)
    assert not a.ok and not a.legacy
    assert 'lang="cpp"' in a.errors[0].message


def test_raw_target_code_is_not_checked():
    text = "robot->ball().distance() < 0.3 && std::isfinite(x)"
    a = analyse_condition(text, lang="cpp", context=CTX)
    assert a.kind == "raw" and a.ok and a.expr is None
    assert issues(text, lang="cpp") == [("raw-condition", "warning", text)]
    # Raw code that is portable after all gets a note suggesting to drop lang.
    assert [c for c, _, _ in issues("robot.ballknown", lang="cpp")] == [
        "raw-condition", "raw-condition-portable"]


def test_empty_condition_is_always_true():
    a = analyse_condition("   ", context=CTX)
    assert (a.kind, a.type, a.issues, a.expr) == ("empty", "bool", [], None)


def test_design_constants_override_platform_constants():
    machine = Machine(constants=[Constant("threshold", "true"), Constant("near", "2"),
                                 Constant("broken", "1 +")])
    ctx = ConditionContext.for_design(machine, SOCCER)
    assert ctx.constants["threshold"].value is True
    assert ctx.constants["threshold"].origin == "design"
    assert issues("robot.ballknown && threshold", ctx) == []
    assert issues("robot.ball.distance < threshold", ctx) == [
        ("type-mismatch", "error", "threshold")]
    assert issues("robot.ball.distance < near", ctx) == []
    assert "broken" not in ctx.constants  # not a literal: the checker reports it


def test_without_a_platform_syntax_only():
    none = ConditionContext.for_design(Machine(), None)
    assert none.dynamic
    for text in ("robot.anything.at.all > 3", "robot.x && robot.y", "robot.a % 2 == 1",
                 "threshold > robot.b", "abs(robot.q) < 1"):
        a = analyse_condition(text, context=none)
        assert a.ok and a.issues == [], (text, a.issues)
    assert analyse_condition("robot.a", context=none).type == "dynamic"
    # Syntax, underscore names and functions are still checked.
    assert issues("robot.a <", none)[0][0] == "condition-syntax"
    assert issues("robot.__class__", none)[0][0] == "underscore-name"
    assert issues("nofunc(1)", none)[0][0] == "unknown-function"
    assert issues("abs(1, 2)", none)[0][0] == "arity"
    assert issues("1 + 1", none)[0][0] == "not-bool"
    assert analyse_condition("robot.x", context=None).ok


def test_check_condition_is_the_editor_call():
    found = check_condition("robot.ball.distanse < threshold", CTX)
    assert [(i.start, i.end, i.code) for i in found] == [(0, 19, "unknown-name")]
    assert check_condition("robot.ballknown", CTX) == []


def test_hostile_nesting_is_an_error_not_a_crash():
    for text in ("!" * 5000 + "robot.ballknown", "+".join(["1"] * 4000) + ">0"):
        a = analyse_condition(text, context=CTX)
        assert [i.code for i in a.issues] == ["too-deep"]
        assert a.expr is None
    # Deep parentheses alone add no depth to the tree.
    assert analyse_condition("(" * 3000 + "robot.ballknown" + ")" * 3000, context=CTX).ok
