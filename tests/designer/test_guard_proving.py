"""A big design is proved a slice at a time: the document's diagnostics come at once, the
guard analysis's findings follow between events, and the Problems panel fills in."""

from __future__ import annotations

import random

from fsc.analysis import CHAIN_CACHE, PENDING, check
from fsc.designer.document import Document
from fsc.designer.problems_panel import ProblemsPanel
from helpers.guards import guard, guard_profile
from helpers.machines import random_machine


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
    slices = []
    doc.diagnosticsChanged.connect(lambda: slices.append(1))
    qtbot.waitUntil(lambda: PENDING not in [d.code for d in panel.diagnostics()],
                    timeout=20_000)
    assert len(slices) > 1  # many slices, each after the events of the one before
    assert sorted((d.code, d.element, d.related) for d in panel.diagnostics()) == expected
