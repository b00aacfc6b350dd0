"""Differential test: the Python engine and Qt SCXML running the exported document give
identical SPEC section 7 traces, for the test designs and for 120 random ones.

Qt SCXML (PySide6-Addons) is an SCXML processor nobody here wrote; it runs the document under
the host contract of docs/scxml.md (assign ``robot``, raise ``fsc.step``, collect the
``fsc.action.*`` / ``fsc.transition.*`` events).
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from fsc.conditions.analysis import analyse_condition
from fsc.conditions.nodes import ARITHMETIC, RELATIONAL, Binary, Call, Name, Unary, walk
from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc
from fsc.io.scxml import export_scxml
from fsc.platform import load_profile
from helpers.machines import random_machine

pytest.importorskip("PySide6.QtScxml")
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (after the skip: needs PySide6-Addons)

DATA = Path(__file__).parents[1] / "data"


def field_types(machine, profile) -> dict[str, str]:
    """Robot fields the conditions read, with a type: the profile's, or else guessed from
    use (an operand of arithmetic or ordering is a number, anything else a bool)."""
    types: dict[str, str] = {}
    for _, t in machine.all_transitions():
        analysis = analyse_condition(t.cond, lang=t.lang)
        if analysis.expr is None:
            continue
        numeric: set[str] = set()
        for node in walk(analysis.expr):
            if isinstance(node, Binary) and node.op in RELATIONAL | ARITHMETIC:
                operands = (node.left, node.right)
            elif isinstance(node, Unary) and node.op in "-+":
                operands = (node.operand,)
            elif isinstance(node, Call):
                operands = node.args
            else:
                continue
            numeric |= {o.field for o in operands if isinstance(o, Name) and o.is_robot}
        for node in walk(analysis.expr):
            if isinstance(node, Name) and node.is_robot:
                guess = "float" if node.field in numeric else "bool"
                if profile is not None and node.field in profile.fields:
                    guess = profile.fields[node.field].type
                types.setdefault(node.field, guess)
    return types


def random_inputs(rng: random.Random, types: dict[str, str], steps: int) -> list[dict]:
    def value(t: str):
        if t == "bool":
            return rng.random() < 0.5
        if t == "int":
            return rng.randint(-6, 6)
        return round(rng.uniform(-3, 3), 2) if rng.random() < 0.8 else float(rng.randint(-3, 3))
    return [{name: value(t) for name, t in sorted(types.items())} for _ in range(steps)]


def compare(machine, profile, inputs: list[dict]) -> None:
    engine = Engine(machine, profile=profile)
    expected = [r.to_json_dict() for r in engine.run(inputs=inputs)]
    qt = QtScxmlRun(export_scxml(machine, profile), machine)
    try:
        got = [qt.step(line) for line in inputs]
    finally:
        qt.close()
    for e, g, line in zip(expected, got, inputs, strict=True):
        assert g == e, f"step {e['step']} with inputs {line}: engine {e}, Qt SCXML {g}"


@pytest.mark.parametrize("name", ["flat.fsc", "nested.fsc", "figure3.fsc"])
def test_test_designs_run_the_same_on_qt_scxml(name: str) -> None:
    loaded = read_fsc(DATA / name)
    machine = loaded.machine
    profile = load_profile(machine.platform, design_path=DATA / name) if machine.platform \
        else None
    types = field_types(machine, profile)
    assert types, "the design reads the robot"
    compare(machine, profile, random_inputs(random.Random(name), types, 40))


# ---- random designs with arithmetic conditions -----------------------------------------------

INT_FIELDS = ("robot.i0", "robot.i1")
FLOAT_FIELDS = ("robot.f0",)
BOOL_FIELDS = ("robot.b0", "robot.b1")


def _number(rng: random.Random, depth: int = 0) -> str:
    r = rng.random()
    if depth > 1 or r < 0.35:
        return rng.choice(INT_FIELDS + FLOAT_FIELDS + ("2", "3", "0.5", "1.5"))
    a = _number(rng, depth + 1)
    if r < 0.55:
        return f"({a} {rng.choice('+-*')} {_number(rng, depth + 1)})"
    if r < 0.7:
        # % and / by non-zero literals only: a zero divisor is an error in Python, not in JS.
        return f"({a} {rng.choice('%/')} {rng.choice(('2', '3', '-4', '1.5'))})"
    if r < 0.85:
        return rng.choice((f"abs({a})", f"min({a}, {_number(rng, depth + 1)})",
                           f"max({a}, {_number(rng, depth + 1)})"))
    return f"-{a}"


def arithmetic_condition(rng: random.Random) -> str:
    parts = []
    for _ in range(rng.randint(1, 2)):
        if rng.random() < 0.25:
            parts.append(("not " if rng.random() < 0.3 else "") + rng.choice(BOOL_FIELDS))
        else:
            op = rng.choice(("<", "<=", ">", ">=", "==", "!="))
            parts.append(f"{_number(rng)} {op} {_number(rng)}")
    return f" {rng.choice(('&&', '||', 'and', 'or'))} ".join(parts)


RANDOM_TYPES = {"i0": "int", "i1": "int", "f0": "float", "b0": "bool", "b1": "bool"}


@pytest.mark.parametrize("chunk", range(4))
def test_random_designs_run_the_same_on_qt_scxml(chunk: int) -> None:
    # 4 chunks of 30 seeds: 120 random designs, half with arithmetic conditions.
    for seed in range(chunk * 30, chunk * 30 + 30):
        rng = random.Random(seed)
        arithmetic = seed % 2 == 1
        machine = random_machine(rng, n_states=rng.randint(2, 9),
                                 condition=arithmetic_condition if arithmetic else None)
        if arithmetic:
            types = RANDOM_TYPES
        else:
            types = {f"b{i}": "bool" for i in range(4)}
        try:
            compare(machine, None, random_inputs(rng, types, 25))
        except AssertionError as exc:
            raise AssertionError(f"random design seed {seed}: {exc}") from None


def test_the_comparison_notices_a_wrong_action_order() -> None:
    # The test has teeth: the same design with its chain's actions sent innermost first
    # (one swap in the exported document) no longer matches the engine.
    from fsc.model import Action, Machine, State

    machine = Machine("m", [State("P", actions=[Action("Outer")], children=[
        State("C", actions=[Action("Inner")])])])
    good = export_scxml(machine)
    swapped = good.replace(b'event="fsc.action.Outer" fsc:state="P"', b"@@").replace(
        b'event="fsc.action.Inner" fsc:state="C"', b'event="fsc.action.Outer" fsc:state="P"'
    ).replace(b"@@", b'event="fsc.action.Inner" fsc:state="C"')
    assert swapped != good
    engine = [r.to_json_dict() for r in Engine(machine).run(inputs=[{}, {}])]
    for document, same in ((good, True), (swapped, False)):
        qt = QtScxmlRun(document, machine)
        try:
            got = [qt.step({}) for _ in range(2)]
        finally:
            qt.close()
        assert (got == engine) is same, got
