"""SPEC section 8 on Qt SCXML: each hand-written golden trace of tests/data/behaviour (time in
state, entry steps, re-entry, an ancestor's clock, ``@time`` given and not, parameters and
their defaults, includes two deep and twice, decide-act) is what Qt's SCXML processor prints
running the exported document under the host contract of docs/scxml.md.

The one rule SCXML cannot keep is a parameter that reads what an earlier action of the same
step changed: the document sends its actions, with their arguments, before the host runs any
of them (docs/scxml.md, the caveat). That case is a strict xfail.
"""

from __future__ import annotations

import pytest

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

