"""Translations to Python and C++: exact output for typical conditions, target precedence,
the shared semantics (real division, C's %, short-circuit), and safety."""

from __future__ import annotations

import math

import pytest

from fsc.conditions import (
    ConditionContext,
    ConditionError,
    ConditionRuntimeError,
    compile_condition,
    evaluate,
    parse_condition,
    python_prelude,
    runtime_globals,
    to_cpp,
    to_python,
)
from fsc.conditions.nodes import Name
from fsc.platform import FunctionDecl, load_profile
from helpers.conditions import robot_object

SOCCER = ConditionContext.for_design(None, load_profile("soccer"))
TYPED = ConditionContext.typed(
    {"a": "bool", "b": "bool", "c": "bool", "i": "int", "j": "int", "x": "float"},
    {"k": 3, "neg": -2, "half": 0.5, "on": True},
    [FunctionDecl("wrap", ("float",), "float", cpp="fsc::wrap")])


@pytest.mark.parametrize(("text", "python", "cpp"), [
    ("robot.ballknown", "robot.ballknown", "robot.ballknown"),
    ("!robot.ballknown", "not robot.ballknown", "!robot.ballknown"),
    ("robot.ball.distance < threshold", "robot.ball.distance < 0.3",
     "robot.ball.distance < 0.3"),
    ("robot.ballknown and abs(robot.ball.angle) < 0.2",
     "robot.ballknown and abs(robot.ball.angle) < 0.2",
     "robot.ballknown && std::abs(robot.ball.angle) < 0.2"),
    ("robot.fallen || robot.ball.distance > 1 && !robot.ballknown",
     "robot.fallen or robot.ball.distance > 1 and not robot.ballknown",
     "robot.fallen || (robot.ball.distance > 1 && !robot.ballknown)"),
])
def test_typical_conditions(text, python, cpp):
    expr = parse_condition(text)
    assert to_python(expr, SOCCER) == python
    assert to_cpp(expr, SOCCER) == cpp


@pytest.mark.parametrize(("text", "python", "cpp"), [
    # Python's `not` binds looser than `==`: C's (!a) == b needs its parentheses there.
    ("!robot.a == robot.b", "(not robot.a) == robot.b", "(!robot.a) == robot.b"),
    # Python chains comparisons; C does not.
    ("robot.a == robot.b == robot.c", "(robot.a == robot.b) == robot.c",
     "(robot.a == robot.b) == robot.c"),
    ("robot.i < robot.j == robot.a", "(robot.i < robot.j) == robot.a",
     "(robot.i < robot.j) == robot.a"),
    ("!(robot.a && robot.b)", "not (robot.a and robot.b)", "!(robot.a && robot.b)"),
    ("robot.i - (robot.j - 1) > 0", "robot.i - (robot.j - 1) > 0",
     "robot.i - (robot.j - 1LL) > 0"),
    ("(robot.i + 1) * 2 > 0", "(robot.i + 1) * 2 > 0", "(robot.i + 1LL) * 2LL > 0"),
    ("- -robot.i < 0", "-(-robot.i) < 0", "-(-robot.i) < 0"),
    ("-neg < robot.x", "-(-2) < robot.x", "-(-2LL) < robot.x"),
    ("robot.i / 2 > half", "robot.i / 2 > 0.5", "static_cast<double>(robot.i) / 2 > 0.5"),
    ("robot.x / (robot.i + 1) > 0", "robot.x / (robot.i + 1) > 0",
     "robot.x / (robot.i + 1LL) > 0"),
    ("robot.i % k == 1", "_fsc_imod(robot.i, 3) == 1", "robot.i % 3LL == 1"),
    ("robot.x % 2 == 1", "_fsc_fmod(robot.x, 2) == 1", "std::fmod(robot.x, 2) == 1"),
    ("min(robot.i, robot.x) < max(robot.i, k)", "min(robot.i, robot.x) < max(robot.i, 3)",
     "std::min<double>(robot.i, robot.x) < std::max<std::int64_t>(robot.i, 3)"),
    ("wrap(robot.x) > 0", "_fsc_fn_wrap(robot.x) > 0", "fsc::wrap(robot.x) > 0"),
    ("on && True", "True and True", "true && true"),
    ("robot.x < 1e-07", "robot.x < 1e-07", "robot.x < 1e-07"),
    ("robot.x < 1e16", "robot.x < 1e+16", "robot.x < 1e+16"),
    ("robot.x < 5.", "robot.x < 5.0", "robot.x < 5.0"),
])
def test_target_precedence_and_semantics(text, python, cpp):
    expr = parse_condition(text)
    assert to_python(expr, TYPED) == python
    assert to_cpp(expr, TYPED) == cpp


def test_float_literals_round_trip():
    for value in (0.1, 0.3, 1 / 3, 2.0**-40, 123456789.125, 1e300, 5e-324):
        text = to_cpp(parse_condition(f"robot.x < {value!r}"), TYPED).split(" < ")[1]
        assert float(text) == value


def test_c_modulo_and_real_division():
    cases = {"robot.i % 3": (-7, -1), "-7 % -3": (0, -1), "7 % -3": (0, 1),
             "robot.i / 2": (-7, -3.5), "robot.x % 2": (-7.5, -1.5)}
    for text, (value, want) in cases.items():
        expr = parse_condition(f"({text}) == {want!r}")
        robot = {"i": value, "x": float(value)}
        assert evaluate(expr, robot, TYPED) is True, text
        assert compile_condition(expr, TYPED)(robot_object(robot)) is True, text


def test_short_circuit_protects_later_operands():
    expr = parse_condition("robot.j != 0 && robot.i / robot.j > 1 || robot.j == 0")
    f = compile_condition(expr, TYPED)
    assert f(robot_object({"i": 4, "j": 0})) is True
    assert evaluate(expr, {"i": 4, "j": 0}, TYPED) is True


def test_division_by_zero_is_an_error_in_python_back_ends():
    for text in ("robot.i / robot.j > 0", "robot.i % robot.j > 0", "robot.x % 0 > 0"):
        expr = parse_condition(text)
        with pytest.raises(ZeroDivisionError):
            compile_condition(expr, TYPED)(robot_object({"i": 1, "j": 0, "x": 1.0}))
        with pytest.raises(ConditionRuntimeError) as info:
            evaluate(expr, {"i": 1, "j": 0, "x": 1.0}, TYPED)
        assert info.value.code == "division-by-zero"


def test_translators_refuse_unchecked_trees():
    with pytest.raises(ConditionError, match="unknown robot field"):
        to_python(parse_condition("robot.nothing"), SOCCER)
    with pytest.raises(ConditionError, match="must be bool"):
        to_cpp(parse_condition("robot.ball.distance"), SOCCER)
    hostile = Name(("robot", "__class__"))  # not from the parser
    with pytest.raises(ConditionError):
        to_python(hostile, ConditionContext())


def test_compiled_conditions_have_no_builtins():
    namespace = runtime_globals()
    assert namespace["__builtins__"] == {}
    assert "open" not in namespace and "__import__" not in namespace
    assert compile_condition(None, TYPED)(object()) is True


def test_platform_less_designs_run_dynamically():
    ctx = ConditionContext()
    expr = parse_condition("robot.n % 4 == 3 && robot.v % 2 > 1")
    assert to_python(expr, ctx) == "_fsc_mod(robot.n, 4) == 3 and _fsc_mod(robot.v, 2) > 1"
    f = compile_condition(expr, ctx)
    assert f(robot_object({"n": -1, "v": 3.5})) is False  # C: -1 % 4 == -1
    assert f(robot_object({"n": 7, "v": 3.5})) is True
    unknown = parse_condition("robot.n > threshold")
    with pytest.raises(ConditionRuntimeError, match="threshold"):
        compile_condition(unknown, ctx)(robot_object({"n": 1}))
    with pytest.raises(ConditionError, match="threshold"):
        to_cpp(unknown, ctx)


def test_platform_functions_need_an_implementation():
    expr = parse_condition("wrap(robot.x) > 1")
    with pytest.raises(ConditionRuntimeError, match="no Python implementation"):
        compile_condition(expr, TYPED)(robot_object({"x": 1.0}))
    f = compile_condition(expr, TYPED, functions={"wrap": lambda v: v * 10})
    assert f(robot_object({"x": 1.0})) is True
    assert evaluate(expr, {"x": 1.0}, TYPED, functions={"wrap": lambda v: v * 10}) is True


def test_evaluate_reads_objects_and_both_kinds_of_mapping():
    expr = parse_condition("robot.ball.distance < threshold")
    for robot in ({"ball.distance": 0.1}, {"ball": {"distance": 0.1}},
                  robot_object({"ball.distance": 0.1})):
        assert evaluate(expr, robot, SOCCER) is True
    with pytest.raises(ConditionRuntimeError, match="no field 'robot.ball.distance'"):
        evaluate(expr, {}, SOCCER)


def test_python_prelude_defines_the_helpers():
    namespace: dict = {"math": math}
    exec(python_prelude(), namespace)  # our own source text
    assert namespace["_fsc_imod"](-7, 3) == -1
    assert namespace["_fsc_fmod"](-7.5, 2) == -1.5
    assert namespace["_fsc_mod"](7, -3) == 1
