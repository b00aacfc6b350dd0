"""The guard analysis in the window: a big design is proved a slice at a time (the document's
diagnostics come at once, the solver's findings follow between events, the Problems panel
fills in); the canvas marks the findings."""

from __future__ import annotations

import os
import random
from pathlib import Path

from fsc.analysis import CHAIN_CACHE, PENDING, check
from fsc.designer.document import Document
from fsc.designer.problems_panel import ProblemsPanel
from helpers.guards import guard, guard_profile
from helpers.machines import random_machine

SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def test_the_problems_panel_fills_in_as_the_guards_are_proved(qtbot, monkeypatch):
    machine = random_machine(random.Random(7), n_states=12, nested=True, condition=guard)
    profile = guard_profile()
    # (witness values may differ from one solver run to another: codes and elements compared)
    expected = sorted((d.code, d.element, d.related) for d in check(machine, profile=profile))
    CHAIN_CACHE.clear()
    doc = Document(machine)
    doc.profile = profile
    monkeypatch.setattr(Document, "PROOF_SLICE_S", 0.0)  # one state a slice
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    first = panel.diagnostics()
    assert [d.code for d in first].count(PENDING) == 1
    pending = next(d for d in first if d.code == PENDING)
    assert pending.message.startswith("the guard analysis is still proving ")
    slices, told = [], []
    prove_more = doc._prove_more
    monkeypatch.setattr(doc, "_prove_more", lambda: slices.append(1) or prove_more())
    doc.diagnosticsChanged.connect(lambda: told.append(1))
    qtbot.waitUntil(lambda: PENDING not in [d.code for d in panel.diagnostics()],
                    timeout=120_000)  # generous: a loaded machine solves slowly
    assert len(slices) > 1  # many slices, each after the events of the one before
    assert len(told) == 1  # the panel is told once, when every state is proved
    assert sorted((d.code, d.element, d.related) for d in panel.diagnostics()) == expected


GUARDED = """\
<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Search" name="Guards">
  <state id="Search" x="150" y="150">
    <transition id="Close" event="" cond="robot.d &lt;= 1" target="Kick"/>
    <transition id="Far" event="" cond="robot.d &gt; 1 &amp;&amp; !robot.seen" target="Kick"/>
    <transition id="Seen" event="" cond="robot.seen &amp;&amp; robot.d &lt; 0" target="Lost"/>
  </state>
  <state id="Kick" x="450" y="150">
    <transition id="Near" event="" cond="robot.d &lt; 0.5" target="Search"/>
    <transition id="Flag" event="" cond="robot.seen" target="Search"/>
  </state>
  <state id="Lost" x="300" y="380"/>
</scxml>
"""


def test_the_window_marks_findings_on_the_canvas_and_lists_them(make_window, tmp_path,
                                                                 qtbot):
    """The canvas draws what the Problems panel lists: a shadowed transition dotted with the
    reason in its tooltip, both transitions of an overlap, the unreachable state."""
    path = tmp_path / "guards.fsc"
    path.write_text(GUARDED, encoding="utf-8")
    window = make_window(path, size=(1300, 820))
    scene = window.scene
    seen = scene.transition_items["Seen"]
    qtbot.waitUntil(lambda: bool(seen.marks), timeout=60_000)
    assert [d.code for d in seen.marks] == ["shadowed-transition"]
    assert "can never fire: whenever it is true, the earlier transition 'Close'" in \
        seen.toolTip()
    # an overlap marks both transitions of the pair
    assert [d.code for d in scene.transition_items["Flag"].marks] == ["overlapping-transitions"]
    assert [d.code for d in scene.transition_items["Near"].marks] == ["overlapping-transitions"]
    assert scene.transition_items["Close"].marks == ()
    assert "unreachable-state" in [d.code for d in scene.state_items["Lost"].marks]
    window.view.fit()
    SHOTS.mkdir(parents=True, exist_ok=True)
    window.grab().save(str(SHOTS / "guards-window.png"))
