"""The Run panel's Robot box applies a choice once made (arrow keys only browse)."""

from __future__ import annotations

from PySide6.QtTest import QTest


def test_arrow_keys_on_the_run_panels_robot_box_only_browse(window):
    from PySide6.QtCore import Qt

    panel = window.panels["run"]
    asked = []
    panel.ask_inputs_path = lambda: asked.append("dialog") or None
    box = panel.source_combo
    window.docks["run"].show()
    window.docks["run"].raise_()
    box.setFocus()
    QTest.keyClick(box, Qt.Key.Key_Down)  # onto "Recorded inputs (JSONL)…"
    assert box.currentData() != "manual" and asked == []
    QTest.keyClick(box, Qt.Key.Key_Escape)
    assert box.currentIndex() == 0 and asked == []
    QTest.keyClick(box, Qt.Key.Key_Down)
    QTest.keyClick(box, Qt.Key.Key_Return)  # a choice: now the file is asked for, once
    assert asked == ["dialog"]
    assert box.currentIndex() == 0  # no file chosen: back to the manual controls



def test_a_click_on_a_bool_fields_name_toggles_it(striker, tmp_path):
    from PySide6.QtCore import QPoint, Qt

    panel = striker.panels["run"]
    striker.docks["run"].show()
    striker.docks["run"].raise_()
    box = panel.field_widgets["ballknown"]
    assert box.text() == "ballknown" and not box.isChecked()
    # on the middle of the text, right of the square
    on_text = 24 + box.fontMetrics().horizontalAdvance("ballknown") // 2
    QTest.mouseClick(box, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                     QPoint(on_text, box.height() // 2))
    assert box.isChecked()
    panel.grab().save(str(tmp_path / "run_fields.png"))


def test_the_achieved_step_rate_shows_beside_the_requested_one(striker, qtbot):
    panel = striker.panels["run"]
    striker.docks["run"].show()
    striker.docks["run"].raise_()
    panel.rate.setValue(50)
    panel.run()
    qtbot.waitUntil(lambda: panel.achieved.text().startswith("achieved"), timeout=5000)
    panel.pause()
    rate = int(panel.achieved.text().split()[1].rstrip("/s"))
    assert 5 <= rate <= 60
    assert panel.achieved.isVisible()


def test_the_first_simulator_step_says_it_is_starting(make_run_window, striker_file):
    from test_run_panel import FakeSimulator

    from fsc.run.simulator import register_simulator, unregister_simulator

    fake = FakeSimulator()
    register_simulator(fake)
    try:
        window = make_run_window(striker_file)
        panel = window.panels["run"]
        shown: list[str] = []
        panel.status.setText = lambda text, set_text=panel.status.setText: (
            shown.append(text), set_text(text))[1]
        assert panel.use_simulator("fake")
        assert panel.step()
        starting = [t for t in shown if t.startswith("Starting")]
        assert starting and "first step" in starting[0]
        assert shown.index(starting[0]) < len(shown) - 1  # then the step's own status
        shown.clear()
        assert panel.step()
        assert not any(t.startswith("Starting") for t in shown)  # only the first time
    finally:
        unregister_simulator("fake")
