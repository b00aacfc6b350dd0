"""Design ▸ Compare With…: the open design drawn with added (green), changed (amber) and
removed (dashed red) elements, and the list of changes; a click on a change selects it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from PySide6.QtCore import Qt

from fsc.designer import compare_view
from fsc.designer.compare_view import COLOURS
from fsc.diff import diff_machines
from fsc.io.fsc_format import read_fsc
from fsc.model import State

REPO = Path(__file__).resolve().parents[2]
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


@pytest.fixture
def window(make_window, tmp_path):
    old = tmp_path / "striker_v1.fsc"
    old.write_text((REPO / "examples" / "striker.fsc").read_text())
    new = tmp_path / "striker.fsc"
    text = old.read_text().replace('"GoToBallState"', '"ApproachState"')
    text = text.replace("robot.ball.distance &lt; threshold", "robot.ball.distance &lt; 0.25")
    text = text.replace('<state id="KickState" x="804" y="455">',
                        '<state id="KickState" x="804" y="455">\n'
                        '    <transition id="LostKickT" event="" cond="robot.fallen" '
                        'target="SearchBallState"/>')
    text = text.replace("</scxml>", '  <state id="CelebrateState" x="900" y="700">\n'
                        '    <action id="Stop"/>\n  </state>\n</scxml>')
    new.write_text(text)
    return make_window(new), old


def pen_of(item):
    return item.pen().color().name()


def test_the_new_design_is_drawn_with_its_changes_coloured(window):
    w, old = window
    dialog = compare_view.compare_with(w, old)
    assert dialog is not None and dialog.isVisible()
    added, changed = COLOURS["added"][1].name(), COLOURS["changed"][1].name()
    assert pen_of(dialog.items["CelebrateState"]) == added
    assert pen_of(dialog.items["LostKickT"]) == added
    assert pen_of(dialog.items["ApproachState"]) == changed  # renamed
    assert pen_of(dialog.items["CloseEnoughT"]) == changed  # its condition
    assert pen_of(dialog.items["SearchBallState"]) == COLOURS[None][1].name()
    lines = [dialog.changes.item(i).text() for i in range(dialog.changes.count())]
    assert "state GoToBallState renamed to ApproachState" in lines
    assert any(line.startswith("transition CloseEnoughT: condition robot.ball.distance < "
                               "threshold -> robot.ball.distance < 0.25") for line in lines)
    assert dialog.findChild(type(dialog.changes), "compareChanges") is dialog.changes
    SHOTS.mkdir(parents=True, exist_ok=True)
    dialog.grab().save(str(SHOTS / "compare-dialog.png"))


def test_a_removed_state_is_a_dashed_red_outline_and_a_click_selects_it(qtbot):
    old = read_fsc(REPO / "examples" / "striker.fsc").machine
    old.add_state(State("GhostState", x=100, y=100))
    new = read_fsc(REPO / "examples" / "striker.fsc").machine
    dialog = compare_view.CompareDialog(old, new, diff_machines(old, new), old_name="old.fsc")
    qtbot.addWidget(dialog)
    item = dialog.items["GhostState"]
    assert pen_of(item) == COLOURS["removed"][1].name()
    assert item.pen().style() == Qt.PenStyle.DashLine
    row = next(i for i in range(dialog.changes.count())
               if dialog.changes.item(i).text() == "state GhostState removed")
    dialog.changes.setCurrentRow(row)
    assert item.isSelected()


def test_the_same_design_says_so(qtbot):
    machine = read_fsc(REPO / "examples" / "striker.fsc").machine
    dialog = compare_view.CompareDialog(machine, machine, diff_machines(machine, machine),
                                        old_name="same.fsc")
    qtbot.addWidget(dialog)
    assert dialog.changes.item(0).text() == "The two designs are the same."
