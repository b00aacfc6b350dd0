"""SPEC section 8 on Qt SCXML: each hand-written golden trace of tests/data/behaviour (time in
state, entry steps, re-entry, an ancestor's clock, ``@time`` given and not, parameters and
their defaults, includes two deep and twice, decide-act) is what Qt's SCXML processor prints
running the exported document under the host contract of docs/scxml.md.

The one rule SCXML cannot keep is a parameter that reads what an earlier action of the same
step changed: the document sends its actions, with their arguments, before the host runs any
of them (docs/scxml.md, the caveat). That case is a strict xfail.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from fsc.app.design import open_design
from fsc.engine import Engine
from fsc.io.scxml import export_scxml
from helpers.behaviour import CASES, Case

pytest.importorskip("PySide6.QtScxml")
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (after the skip: needs PySide6-Addons)

CAVEAT = {"params_after_action": "an argument reads what an earlier action of its step "
                                 "changed: SCXML sends the actions before the host runs them"}


def qt_trace(case: Case) -> list[dict]:
    """The exported document of the design as written (the export flattens its includes)."""
    profile = case.profile()
    robot = {name: f.initial for name, f in profile.fields.items()} if profile else {}
    run = QtScxmlRun(export_scxml(case.machine(), profile, design_path=case.path))
    try:
        out = []
        for line in case.inputs():
            robot.update(line)  # the host keeps the robot: an omitted field keeps its value
            out.append(run.step(robot))
            robot.pop("@time", None)
        return out
    finally:
        run.close()


@pytest.mark.parametrize("case", [
    pytest.param(c, marks=pytest.mark.xfail(strict=True, raises=AssertionError,
                                            reason=CAVEAT[c.name]))
    if c.name in CAVEAT else c for c in CASES], ids=lambda c: c.name)
def test_qt_scxml_prints_the_golden_trace(case: Case) -> None:
    expected = [{k: v for k, v in line.items() if k != "checked"} for line in case.golden()]
    got = qt_trace(case)
    for e, g in zip(expected, got, strict=True):
        assert g == e, f"{case.name} ({case.rule}): step {e['step']}: golden {e}, Qt SCXML {g}"


EXAMPLES = Path(__file__).parents[2] / "examples" / "behaviour"


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.fsc")), ids=lambda p: p.stem)
def test_the_bundled_behaviour_designs_run_the_same_on_qt_scxml(path: Path) -> None:
    """The soccer designs written in behaviour language 2 (parameters, timeouts, decide-act,
    a reused get-up) on seeded random robot inputs: the engine and Qt SCXML agree."""
    opened = open_design(path)
    assert opened.ok, opened.diagnostics
    rng = random.Random(path.stem)
    fields = opened.profile.fields
    inputs = []
    for k in range(60):
        inputs.append({name: (rng.random() < 0.5) if f.type == "bool"
                       else rng.randint(-3, 3) if f.type == "int"
                       else round(rng.uniform(-4, 4), 2)
                       for name, f in fields.items() if k == 0 or rng.random() < 0.3})
    engine = Engine(opened.machine, profile=opened.profile)
    expected = [r.to_json_dict() for r in engine.run(inputs=inputs)]
    assert len({line["transition"] for line in expected}) > 2  # the inputs move it about
    robot = {name: f.initial for name, f in fields.items()}
    run = QtScxmlRun(export_scxml(opened.as_read, opened.profile, design_path=path))
    try:
        got = []
        for line in inputs:
            robot.update(line)
            got.append(run.step(robot))
    finally:
        run.close()
    for e, g in zip(expected, got, strict=True):
        assert g == e, f"{path.name}: step {e['step']}: engine {e}, Qt SCXML {g}"
