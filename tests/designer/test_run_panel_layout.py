"""The Run panel's layout for each robot source: the controls stay at the top, the source's
own view (the manual fields, the simulator's pitch; none for recorded inputs) and the traces
share the rest; nothing empty takes room; the manual controls are made when the panel shows,
not while a big design opens behind it."""

from __future__ import annotations

import json

from PySide6.QtWidgets import QApplication


def test_recorded_inputs_leave_the_room_to_the_traces(striker, tmp_path):
    panel = striker.panels["run"]
    striker.docks["run"].raise_()
    QApplication.processEvents()
    assert panel.source_view.isVisible()  # manual: the fields
    manual_traces = panel.traces.height()
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps({"ballknown": i > 1}) + "\n" for i in range(4)))
    assert panel.use_recorded(inputs)
    QApplication.processEvents()
    assert not panel.source_view.isVisible()
    assert panel.traces.height() > manual_traces + 100
    # nothing empty in between: no clock line for a design without time, no breakpoint list
    assert not panel.clock_label.isVisible()
    assert not panel.breakpoint_list.isVisible()
    striker.document.select(["KickState"])
    panel.toggle_breakpoint_on_selection()
    assert panel.breakpoint_list.isVisible()
    panel.grab().save(str(tmp_path / "recorded.png"))


def test_the_simulator_gets_the_larger_share(striker, tmp_path):
    panel = striker.panels["run"]
    striker.docks["run"].raise_()
    assert panel.use_simulator("soccer", seed=0)
    QApplication.processEvents()
    assert panel.sim_view is not None and panel.sim_view.isVisible()
    assert panel.sim_view.height() > panel.traces.height()
    assert not panel.fields_scroll.isVisible()


def test_the_manual_controls_are_made_when_the_panel_shows(qtbot, make_run_window, tmp_path):
    design = tmp_path / "free.fsc"  # no platform: the fields come from parsing the conditions
    design.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="Free">\n'
        '  <state id="A" x="0" y="0">\n'
        '    <transition id="Go" event="" cond="robot.go &amp;&amp; robot.speed &gt; 1"'
        ' target="B"/>\n'
        '  </state>\n'
        '  <state id="B" x="200" y="0"/>\n'
        '</scxml>\n')
    window = make_run_window(design)
    panel = window.panels["run"]
    QApplication.processEvents()
    assert panel._field_widgets == {}  # behind the property browser's tab: nothing parsed
    window.docks["run"].raise_()
    qtbot.waitUntil(lambda: set(panel._field_widgets) == {"go", "speed"}, timeout=10_000)
    # an edit that adds a field read by a condition, while the panel shows: a control for it
    window.document.set_condition("Go", "robot.go && robot.speed > robot.limit")
    qtbot.waitUntil(lambda: set(panel._field_widgets) == {"go", "speed", "limit"},
                    timeout=10_000)
