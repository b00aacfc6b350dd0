"""SPEC section 8 through every back end: random designs that read ``state.time`` and
``state.steps`` at thresholds on and beside multiples of the period, give their actions typed
parameters, run in either step order and get ``"@time"`` from their inputs or not, give the same
trace (``args`` included; ``checked`` too, but on Qt SCXML) on the engine, the generated Python
program, the generated C++ program and Qt SCXML running the exported document.

Hypothesis draws the cases (helpers/behaviour_machines.py builds each from its seed, so a
failure replays from the seed it prints) for the engine, generated Python and Qt SCXML; the
C++ of a batch of seeded cases is compiled as one program (tests/codegen/cpp_bundle.py).
"""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsc.app.design import open_design
from fsc.codegen.backends import run_backend
from fsc.engine import Engine
from fsc.io.scxml import export_scxml
from helpers.behaviour_machines import BehaviourCase, behaviour_case

pytest.importorskip("PySide6.QtScxml")
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (after the skip: needs PySide6-Addons)

sys.path.insert(0, str(Path(__file__).parents[1] / "codegen"))
from cpp_bundle import build_bundle, run_bundle  # noqa: E402

N_CASES = 24
"""Seeded cases compiled into one C++ program, and looked at by the generator check."""


def engine_trace(case: BehaviourCase) -> list[dict]:
    engine = Engine(case.machine, profile=case.profile, explain=True)
    return [r.to_json_dict() for r in engine.run(inputs=case.inputs)]


def qt_trace(case: BehaviourCase) -> list[dict]:
    robot = {name: f.initial for name, f in case.profile.fields.items()}
    run = QtScxmlRun(export_scxml(case.machine, case.profile))
    try:
        out = []
        for line in case.inputs:
            robot.update(line)
            out.append(run.step(robot))
            robot.pop("@time", None)
        return out
    finally:
        run.close()


def without_checked(trace: list[dict]) -> list[dict]:
    return [{k: v for k, v in line.items() if k != "checked"} for line in trace]


def first_difference(name: str, case: BehaviourCase, expected: list[dict],
                     got: list[dict]) -> str:
    for e, g, line in zip(expected, got, case.inputs, strict=False):
        if e != g:
            return (f"seed {case.seed} ({case.machine.step_order}, period "
                    f"{case.profile.period}): {name}: step {e['step']} with {line}:\n"
                    f"  engine {e}\n  {name} {g}")
    return f"seed {case.seed}: {name}: {len(expected)} lines expected, {len(got)} got"


def assert_same(name: str, case: BehaviourCase, expected: list[dict], got: list[dict]
                ) -> None:
    assert got == expected, first_difference(name, case, expected, got)


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31))
def test_engine_generated_python_and_qt_scxml_agree(seed: int, tmp_path_factory) -> None:
    case = behaviour_case(seed)
    expected = engine_trace(case)
    python = run_backend("python", case.machine, case.profile, case.inputs, len(case.inputs),
                         None, explain=True, workdir=tmp_path_factory.mktemp("py"))
    assert_same("generated Python", case, expected, python)
    assert_same("Qt SCXML", case, without_checked(expected), qt_trace(case))


def test_generated_cpp_agrees_with_every_other_backend(tmp_path: Path) -> None:
    cases = [behaviour_case(seed) for seed in range(N_CASES)]
    binary, namespaces = build_bundle([(c.machine, c.profile, None) for c in cases], tmp_path)
    for case, ns in zip(cases, namespaces, strict=True):
        expected = engine_trace(case)
        cpp = run_bundle(binary, ns, case.inputs, len(case.inputs))
        assert_same("generated C++", case, expected, cpp)
        assert_same("Qt SCXML", case, without_checked(expected), qt_trace(case))


def test_the_cases_reach_the_boundaries_they_are_made_for() -> None:
    """The generator is worth running: its cases take transitions on time conditions, give
    arguments, run decide-act and timed inputs, and some ``state.time`` comparison lands on a
    boundary where ``now(k) - now(e)`` differs from ``(k - e) * period``."""
    cases = [behaviour_case(seed) for seed in range(N_CASES)]
    traces = [engine_trace(c) for c in cases]
    assert sum(1 for t in traces for line in t if line["transition"]) > 100
    assert sum(1 for t in traces for line in t if "args" in line) > 100
    assert {c.machine.step_order for c in cases} == {"act-decide", "decide-act"}
    assert any("@time" in c.inputs[0] for c in cases)
    assert any(c.profile.period in (0.01, 0.1) for c in cases)
    off = 0
    for c in cases:
        p = c.profile.period
        off += any((k * p - e * p) != (k - e) * p for k in range(30) for e in range(k))
    assert off  # some periods round: the subtraction is what SPEC 8.1 says, not a product


EXAMPLES = Path(__file__).parents[2] / "examples" / "behaviour"
DESIGNS = sorted(EXAMPLES.glob("*.fsc"))


@pytest.fixture(scope="module")
def examples_bundle(tmp_path_factory):
    """The bundled designs' generated C++ in one program: (binary, {design stem: namespace})."""
    opened = [open_design(path) for path in DESIGNS]
    binary, namespaces = build_bundle([(o.machine, o.profile, o.path) for o in opened],
                                      tmp_path_factory.mktemp("examples-cpp"))
    return binary, {path.stem: ns for path, ns in zip(DESIGNS, namespaces, strict=True)}


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.stem)
def test_the_bundled_behaviour_designs_run_the_same_everywhere(path: Path, tmp_path,
                                                               examples_bundle) -> None:
    """The soccer designs written in behaviour language 2 (arguments, timeouts, decide-act, a
    reused get-up), opened as the command line opens them (includes resolved), on seeded
    random robot inputs: generated Python, generated C++ and Qt SCXML print the engine's
    trace."""
    opened = open_design(path)
    assert opened.ok, opened.diagnostics
    rng = random.Random(path.stem)
    fields = opened.profile.fields
    inputs = [{name: (rng.random() < 0.5) if f.type == "bool"
               else rng.randint(-3, 3) if f.type == "int" else round(rng.uniform(-4, 4), 2)
               for name, f in fields.items() if k == 0 or rng.random() < 0.3}
              for k in range(60)]
    engine = Engine(opened.machine, profile=opened.profile, explain=True)
    expected = [r.to_json_dict() for r in engine.run(inputs=inputs)]
    assert len({line["transition"] for line in expected}) > 2  # the inputs move it about
    case = BehaviourCase(opened.machine, opened.profile, inputs, seed=-1)
    python = run_backend("python", opened.machine, opened.profile, inputs, len(inputs), path,
                         explain=True, workdir=tmp_path)
    assert_same("generated Python", case, expected, python)
    binary, namespaces = examples_bundle
    cpp = run_bundle(binary, namespaces[path.stem], inputs, len(inputs))
    assert_same("generated C++", case, expected, cpp)
    robot = {name: f.initial for name, f in fields.items()}
    run = QtScxmlRun(export_scxml(opened.as_read, opened.profile, design_path=path))
    try:
        got = []
        for line in inputs:
            robot.update(line)
            got.append(run.step(robot))
    finally:
        run.close()
    assert_same("Qt SCXML", case, without_checked(expected), got)
