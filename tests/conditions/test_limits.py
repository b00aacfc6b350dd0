"""One depth limit and one length limit for conditions, shared by the checker, the engine and
every generator: whatever the checker accepts, every back end can compile."""

from __future__ import annotations

import py_compile

import pytest

from fsc.codegen import generate
from fsc.conditions import ConditionContext, analyse_condition, parse_condition, to_cpp, to_python
from fsc.conditions.limits import MAX_DEPTH, MAX_LENGTH
from fsc.engine import Engine
from fsc.model import Machine, State, Transition

D = MAX_DEPTH


def deepest(shape: str, depth: int) -> str:
    """A condition whose tree is ``depth`` deep, in shapes that nest parentheses most."""
    n = depth - 1
    return {
        "right_or": "robot.a || (" * n + "robot.b" + ")" * n,
        "alternating": "".join("robot.a || (" if i % 2 else "robot.b && ("
                               for i in range(n)) + "robot.c" + ")" * n,
        "not": "!" * (depth - 1) + "robot.a",
        "minus": "-(" * (depth - 2) + "robot.x" + ")" * (depth - 2) + " > 0",
        "calls": "abs(" * (depth - 2) + "robot.x" + ")" * (depth - 2) + " > 0",
        "difference": "robot.x - (" * (depth - 2) + "robot.y" + ")" * (depth - 2) + " > 0",
        "chain": " || ".join(["robot.a"] * depth),
    }[shape]


SHAPES = ["right_or", "alternating", "not", "minus", "calls", "difference", "chain"]


@pytest.mark.parametrize("shape", SHAPES)
def test_the_deepest_accepted_condition_compiles_everywhere(shape, tmp_path):
    text = deepest(shape, D)
    analysis = analyse_condition(text)
    assert analysis.ok, analysis.issues
    expr = parse_condition(text)
    assert expr is not None
    compile(to_python(expr, ConditionContext()), "<condition>", "eval")
    assert to_cpp(expr, ConditionContext())
    machine = Machine(name="M", initial="A", states=[
        State("A", transitions=[Transition("T", "A", text)])])
    engine = Engine(machine, robot={"a": True, "b": False, "c": True, "x": 1.0, "y": 0.5})
    engine.step()
    generated = generate(machine, "python", tmp_path / "py")
    for module in generated.written:
        if module.suffix == ".py":
            py_compile.compile(str(module), doraise=True)


@pytest.mark.parametrize("shape", SHAPES)
def test_one_level_deeper_is_refused_with_one_error(shape):
    analysis = analyse_condition(deepest(shape, D + 1))
    errors = [i for i in analysis.errors]
    assert [i.code for i in errors] == ["too-deep"]
    assert f"more than {D} deep" in errors[0].message


def test_a_hostile_depth_within_the_length_is_one_error_not_a_crash():
    text = "!(" * 3000 + "robot.a" + ")" * 3000
    assert len(text) <= MAX_LENGTH
    assert [i.code for i in analyse_condition(text).errors] == ["too-deep"]


@pytest.mark.parametrize("lang", [None, "cpp"])
def test_a_megabyte_condition_is_refused_at_once(lang):
    text = "robot.a || " * 100_000 + "robot.b"
    analysis = analyse_condition(text, lang=lang)
    assert [i.code for i in analysis.errors] == ["condition-too-long"]
    assert f"at most {MAX_LENGTH:,}" in analysis.errors[0].message
