"""The Run panel on the two-a-side soccer simulator: the open design plays home1 (and, by
default, home2 too), the live view shows every player coloured by its controller's state."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

pytest.importorskip("dm_control")


def test_the_live_view_shows_every_player_of_a_team(make_run_window, striker_file, tmp_path):
    window = make_run_window(striker_file)
    panel = window.panels["run"]
    combo = panel.source_combo
    labels = [combo.itemText(i) for i in range(combo.count())]
    assert "Simulator: soccer2" in labels
    window.docks["run"].raise_()
    combo.setFocus()
    QTest.keyClick(combo, Qt.Key.Key_Home)
    for _ in range(labels.index("Simulator: soccer2")):
        QTest.keyClick(combo, Qt.Key.Key_Down)
    QTest.keyClick(combo, Qt.Key.Key_Return)
    assert panel.source_kind == "sim:soccer2"
    for _ in range(6):
        QTest.mouseClick(panel.step_button, Qt.MouseButton.LeftButton)
    frame = panel.sim_view.frame
    assert frame is not None and panel.sim_view.isVisible()
    assert [(t.key, t.label) for t in frame.players] == [
        ("home1", "Striker"), ("home2", "Striker"), ("away1", "still"), ("away2", "still")]
    home1, home2 = frame.players[:2]
    assert home1.path and home2.path  # sampled from the first step on
    records = panel.timeline.records
    assert len(records) == 6
    assert home1.state == records[-1].state  # the panel follows home1: the open design
    assert home2.state in home2.states
    assert panel.source_info.text() == "seed 0: t = 0.2 s, goals 0:0"  # 6 steps of 25 ms
    assert f"{frame.time:.2f}" == "0.15"  # the legend's time is the step's, not a sample's
    window.grab().save(str(tmp_path / "run_panel_team.png"))
