"""The Run panel in the real window: manual inputs, breakpoints, the timeline, editing while
paused, recorded inputs, simulator plug-ins (a fake one and the soccer simulator), saving and
opening traces, and Auto Layout as one undo step. Keys and clicks as a user gives them."""

from __future__ import annotations

import json

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QCheckBox

from fsc.engine import Engine
from fsc.layout import auto_layout
from fsc.run.simulator import (
    Episode,
    Simulator,
    register_simulator,
    simulator_names,
    unregister_simulator,
)
from fsc.trace import InputRobot


def press(window, keys: str) -> None:
    QTest.keySequence(window, QKeySequence(keys))


def active(window) -> list[str]:
    return [i for i, item in window.scene.state_items.items() if item.run_mark == "active"]


def badges(window) -> dict[str, object]:
    overlay = window.scene.run_overlay()
    return {item.data(0): item.data(1) for item in overlay.items["values"]}


def click(widget) -> None:
    QApplication.processEvents()  # a user clicks what the event loop has shown
    assert widget.isVisible(), widget.objectName()
    if isinstance(widget, QCheckBox):  # on its box, not in the empty room beside it
        at = QPoint(widget.height() // 2, widget.height() // 2)
        QTest.mouseClick(widget, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, at)
    else:
        QTest.mouseClick(widget, Qt.MouseButton.LeftButton)


def type_number(spin, text: str) -> None:
    spin.lineEdit().selectAll()
    QTest.keyClicks(spin, text)
    QTest.keyClick(spin, Qt.Key.Key_Return)


def engine_trace(window, inputs):
    """What the engine itself says for these inputs (explain mode), as trace lines."""
    document = window.document
    engine = Engine(document.machine, profile=document.profile, explain=True)
    return [r.to_json_dict() for r in engine.run(inputs=inputs)]


def test_manual_inputs_flip_ballknown_and_the_highlight_moves(striker):
    panel = striker.panels["run"]
    press(striker, "F10")
    assert striker.docks["run"].isVisible()
    assert active(striker) == ["SearchBallState"]
    assert badges(striker) == {"BallKnownT": False}
    press(striker, "F10")
    box = panel.field_widgets["ballknown"]
    click(box)
    assert box.isChecked()
    press(striker, "F10")  # this step sees the ball and takes BallKnownT
    assert active(striker) == ["GoToBallState"]
    assert striker.scene.transition_items["BallKnownT"].run_mark == "taken"
    assert striker.scene.run_overlay().marked("taken") == ["BallKnownT"]
    assert badges(striker) == {"BallKnownT": True}
    press(striker, "F10")
    assert active(striker) == ["GoToBallState"]
    assert badges(striker) == {"CloseEnoughT": False}  # 10 m away: not close enough
    assert striker.scene.run_overlay().marked("taken") == []
    rows = panel.timeline.model
    assert rows.rowCount() == 4
    assert [rows.index(i, 1).data() for i in range(4)] == ["SearchBallState"] * 3 + [
        "GoToBallState"]
    assert rows.index(2, 3).data() == "BallKnownT"
    assert panel.status.text() == "Step 3: in GoToBallState, no transition"


def test_breakpoints_pause_a_running_run(qtbot, striker):
    panel = striker.panels["run"]
    striker.document.select(["GoToBallState"])
    press(striker, "F9")
    assert panel.breakpoints == {"GoToBallState"}
    assert striker.scene.run_overlay().marked("breakpoints") == ["GoToBallState"]
    striker.docks["run"].raise_()
    type_number(panel.rate, "100")
    assert panel.rate.value() == 100
    press(striker, "F5")
    assert panel.running and panel.timer.interval() == 10
    qtbot.waitUntil(lambda: len(panel.timeline.records) >= 5, timeout=10_000)
    assert panel.running and active(striker) == ["SearchBallState"]
    click(panel.field_widgets["ballknown"])  # changed while it runs
    qtbot.waitUntil(lambda: not panel.running, timeout=10_000)
    assert panel.status.text().startswith("Breakpoint: GoToBallState entered at step")
    assert active(striker) == ["GoToBallState"]
    assert panel.timeline.records[-1].transition == "BallKnownT"

    # a transition breakpoint: pause when it is taken
    striker.document.select(["CloseEnoughT"])
    click(panel.breakpoint_button)
    assert panel.breakpoints == {"GoToBallState", "CloseEnoughT"}
    type_number(panel.field_widgets["ball.distance"], "0.1")
    click(panel.run_button)
    qtbot.waitUntil(lambda: not panel.running, timeout=10_000)
    assert panel.status.text().startswith("Breakpoint: CloseEnoughT taken at step")
    assert active(striker) == ["KickState"]
    # Pause by hand
    click(panel.run_button)
    assert panel.running
    click(panel.pause_button)
    assert not panel.running and panel.status.text().startswith("Paused")


def test_timeline_scrubs_back_and_the_trace_saves_and_reopens(striker, make_run_window,
                                                              striker_file, tmp_path):
    panel = striker.panels["run"]
    for flip in (False, False, True, True):
        if flip != panel.field_widgets["ballknown"].isChecked():
            click(panel.field_widgets["ballknown"])
        press(striker, "F10")
    slider = panel.timeline.slider
    assert slider.value() == 3 and slider.maximum() == 3
    QTest.keyClick(slider, Qt.Key.Key_Home)
    assert active(striker) == ["SearchBallState"]  # the chain active during step 0
    assert badges(striker) == {"BallKnownT": False}
    assert panel.timeline.label.text() == "step 0 of 4"
    assert panel.status.text().endswith("(scrubbed back)")
    QTest.keyClick(slider, Qt.Key.Key_Right)
    QTest.keyClick(slider, Qt.Key.Key_Right)
    assert active(striker) == ["SearchBallState"]
    assert badges(striker) == {"BallKnownT": True}  # why it switched
    assert striker.scene.transition_items["BallKnownT"].run_mark == "taken"
    assert panel.timeline.table.currentIndex().row() == 2

    out = tmp_path / "run.jsonl"
    panel.ask_trace_path = lambda save: out
    click(panel.save_button)
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    expected = engine_trace(striker, [{"ballknown": v} for v in (False, False, True, True)])
    assert lines == expected
    assert lines[2]["checked"] == [["BallKnownT", True]]

    other = make_run_window(striker_file)
    viewer = other.panels["run"]
    viewer.ask_trace_path = lambda save: out
    other.docks["run"].raise_()
    click(viewer.open_button)
    assert [r.to_json_dict() for r in viewer.timeline.records] == expected
    assert viewer.timeline.label.text() == "step 0 of 4 (run.jsonl)"
    assert active(other) == ["SearchBallState"]
    QTest.keyClick(viewer.timeline.slider, Qt.Key.Key_End)
    assert active(other) == ["GoToBallState"]
    assert badges(other) == {"CloseEnoughT": False}
    press(other, "F10")  # a new run replaces the trace shown
    assert [r.step for r in viewer.timeline.records] == [0]
    assert viewer.timeline.label.text() == "step 0 of 1"


def test_editing_while_paused_takes_effect_on_resume(striker):
    panel = striker.panels["run"]
    document = striker.document
    press(striker, "F10")
    click(panel.field_widgets["ballknown"])
    press(striker, "F10")
    assert active(striker) == ["GoToBallState"]

    document.rename("GoToBallState", "Approach")
    assert active(striker) == ["Approach"]  # redrawn on the renamed item
    assert "goes on with it" in panel.status.text()
    press(striker, "F10")
    last = panel.timeline.records[-1]
    assert (last.step, last.state) == (2, "Approach")  # same run, next step

    document.set_condition("CloseEnoughT", "robot.ball.distance < 20")  # 10 m is close now
    press(striker, "F10")
    assert panel.timeline.records[-1].transition == "CloseEnoughT"
    assert active(striker) == ["KickState"]

    # the active state deleted: the panel says why it cannot go on, and does not step
    document.remove_elements(["KickState"])
    press(striker, "F10")
    assert len(panel.timeline.records) == 4
    assert "KickState no longer exists" in panel.status.text()
    assert "c62828" in panel.status.styleSheet()
    press(striker, "Ctrl+Z")
    press(striker, "F10")
    assert panel.timeline.records[-1].state == "KickState"

    # a condition the engine cannot run (raw C++)
    document.set_condition("BallUnknownT", "!robot.ballknown", "cpp")
    press(striker, "F10")
    assert len(panel.timeline.records) == 5
    assert panel.status.text().startswith("Cannot go on: cannot resume:")
    assert "BallUnknownT" in panel.status.text()
    press(striker, "Ctrl+Z")
    press(striker, "F10")
    assert len(panel.timeline.records) == 6

    # Reset starts again from the initial state, with the design as it is now
    press(striker, "Shift+F5")
    assert panel.timeline.records == []
    assert active(striker) == ["SearchBallState"]


def test_recorded_inputs_run_to_their_end(qtbot, striker, tmp_path):
    inputs = tmp_path / "inputs.jsonl"
    values = [{"ballknown": False}, {"ballknown": True}, {"ball": {"distance": 0.2}}]
    inputs.write_text("".join(json.dumps(v) + "\n" for v in values))
    panel = striker.panels["run"]
    panel.ask_inputs_path = lambda: inputs
    striker.docks["run"].raise_()
    panel.source_combo.setFocus()
    QTest.keyClick(panel.source_combo, Qt.Key.Key_Down)  # "Recorded inputs (JSONL)…"
    QTest.keyClick(panel.source_combo, Qt.Key.Key_Return)  # browsing is no choice yet
    assert panel.source_kind == "recorded"
    assert not panel.fields_scroll.isVisible()
    type_number(panel.rate, "200")
    click(panel.run_button)
    qtbot.waitUntil(lambda: not panel.running, timeout=10_000)
    assert "nothing left" in panel.status.text()
    assert "line 3 of 3" in panel.status.text()
    flat = [{"ballknown": False}, {"ballknown": True}, {"ball.distance": 0.2}]
    assert [r.to_json_dict() for r in panel.timeline.records] == engine_trace(striker, flat)


def test_a_bad_inputs_file_is_refused_with_its_line(striker, tmp_path):
    inputs = tmp_path / "bad.jsonl"
    inputs.write_text('{"ballknown": true}\n{"ballknown": "yes"}\n')
    panel = striker.panels["run"]
    assert not panel.use_recorded(inputs)
    assert "bad.jsonl:2" in panel.status.text()
    assert panel.source_kind == "manual"


class FakeEpisode(Episode):
    """Sees the ball from step 2 on and records the actions it is asked for."""

    def __init__(self, profile, calls: list[str], build_engine) -> None:
        self.robot, self.calls, self.n, self.seed = InputRobot.for_profile(profile), calls, 0, 0
        actions = {a: (lambda robot, a=a: self.calls.append(a)) for a in profile.actions}
        self.engine = build_engine(self.robot, actions)

    @property
    def done(self) -> bool:
        return self.n >= 6

    def step(self):
        self.robot.set("ballknown", self.n >= 2)
        record = self.engine.step_record()
        self.n += 1
        return record

    def result(self):
        return self.n

    def describe(self) -> str:
        return f"fake step {self.n}"


class FakeSimulator(Simulator):
    name = "fake"
    title = "Fake simulator"

    def __init__(self) -> None:
        self.calls: list[str] = []

    def make_episode(self, machine, profile, *, seed, steps, build_engine, options):
        return FakeEpisode(profile, self.calls, build_engine)


@pytest.fixture
def fake_plugin():
    fake = FakeSimulator()
    register_simulator(fake)
    yield fake
    unregister_simulator("fake")


def test_simulator_plugins_fake_and_soccer(qtbot, fake_plugin, make_run_window, striker_file):
    window = make_run_window(striker_file)
    panel = window.panels["run"]
    combo = panel.source_combo
    labels = [combo.itemText(i) for i in range(combo.count())]
    # every registered simulator, by name (the built-in ones and the plug-in)
    assert labels[2:] == [f"Simulator: {name}" for name in sorted(simulator_names())]
    assert {"Simulator: fake", "Simulator: soccer"} <= set(labels)

    def choose(label: str) -> None:  # browse to it with the keys, then Enter
        QTest.keyClick(combo, Qt.Key.Key_Home)
        for _ in range(labels.index(label)):
            QTest.keyClick(combo, Qt.Key.Key_Down)
        QTest.keyClick(combo, Qt.Key.Key_Return)

    window.docks["run"].raise_()
    combo.setFocus()
    choose("Simulator: fake")
    assert panel.source_kind == "sim:fake"
    type_number(panel.rate, "200")
    click(panel.run_button)
    qtbot.waitUntil(lambda: not panel.running, timeout=10_000)
    fake = fake_plugin
    assert fake.calls == ["SearchObject"] * 3 + ["GoToPose"] * 3  # actions bound and run
    assert [r.state for r in panel.timeline.records] == ["SearchBallState"] * 3 + [
        "GoToBallState"] * 3
    assert "nothing left (fake step 6)" in panel.status.text()

    choose("Simulator: soccer")  # with its live view
    assert panel.source_kind == "sim:soccer"
    for _ in range(3):
        press(window, "F10")
    assert panel.sim_view is not None and panel.sim_view.isVisible()
    assert panel.sim_view.frame is not None
    assert panel.source_info.text().startswith("seed 0: t = 0.1 s")
    assert [r.state for r in panel.timeline.records] == ["SearchBallState"] * 3


def test_auto_layout_is_one_undo_step_outermost_first(make_run_window, tmp_path):
    design = tmp_path / "nested.fsc"
    design.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Play"'
        ' name="Nested">\n'
        '  <state id="Play" x="0" y="0" w="300" h="200">\n'
        '    <state id="Search" x="10" y="10">\n'
        '      <transition id="Seen" event="" cond="robot.ballknown" target="Kick"/>\n'
        '    </state>\n'
        '    <state id="Kick" x="20" y="20"/>\n'
        '    <transition id="Fell" event="" cond="robot.fallen" target="Up"/>\n'
        '  </state>\n'
        '  <state id="Up" x="5" y="5">\n'
        '    <transition id="Stood" event="" cond="!robot.fallen" target="Play"/>\n'
        '  </state>\n'
        '</scxml>\n', encoding="utf-8")
    window = make_run_window(design)
    machine = window.document.machine
    before = {s.id: (s.x, s.y, s.w, s.h) for s in machine.all_states()}
    count = window.document.undo_stack.count()
    press(window, "Ctrl+Shift+L")
    boxes = auto_layout(machine)
    assert {s.id: (s.x, s.y) for s in machine.all_states()} == {
        i: (b.x, b.y) for i, b in boxes.items()}
    play = machine.state("Play")
    assert (play.w, play.h) == (boxes["Play"].w, boxes["Play"].h)
    assert window.document.undo_stack.count() == count + 1
    rect = window.scene.state_rect("Play")
    for child in ("Search", "Kick"):
        assert rect.contains(window.scene.state_rect(child))
    press(window, "Ctrl+Z")
    assert {s.id: (s.x, s.y, s.w, s.h) for s in machine.all_states()} == before
    press(window, "Ctrl+Shift+Z")
    assert machine.state("Kick").x == boxes["Kick"].x
    assert "already" not in window.statusBar().currentMessage()


def test_a_design_that_cannot_run_says_why_and_does_not_step(striker):
    striker.document.set_condition("BallKnownT", "robot.ballknown &&")
    panel = striker.panels["run"]
    press(striker, "F10")
    assert panel.timeline.records == []
    assert panel.status.text().startswith("Cannot run:")
    assert "BallKnownT" in panel.status.text()
    press(striker, "Ctrl+Z")
    press(striker, "F10")
    assert [r.state for r in panel.timeline.records] == ["SearchBallState"]


def test_steps_made_while_scrubbed_back_keep_the_earlier_step_in_view(striker):
    panel = striker.panels["run"]
    press(striker, "F10")
    click(panel.field_widgets["ballknown"])
    press(striker, "F10")
    press(striker, "F10")
    assert active(striker) == ["GoToBallState"]
    slider = panel.timeline.slider
    QTest.keyClick(slider, Qt.Key.Key_Home)
    assert active(striker) == ["SearchBallState"]
    press(striker, "F10")
    assert (slider.value(), slider.maximum()) == (0, 3)
    assert active(striker) == ["SearchBallState"]  # still the step the user looks at
    QTest.keyClick(slider, Qt.Key.Key_End)
    assert active(striker) == ["GoToBallState"]
    press(striker, "F10")
    assert slider.value() == slider.maximum() == 4  # at the end it follows the run again


def test_without_a_platform_the_controls_are_the_fields_the_conditions_read(make_run_window,
                                                                            striker_file):
    text = striker_file.read_text().replace(' platform="soccer"', "")
    striker_file.write_text(text)
    window = make_run_window(striker_file)
    panel = window.panels["run"]
    assert window.document.profile is None
    widgets = panel.field_widgets
    assert list(widgets) == ["ballknown", "ball.distance"]
    assert isinstance(widgets["ballknown"], QCheckBox)
    assert type(widgets["ball.distance"]).__name__ == "QDoubleSpinBox"
    press(window, "F10")
    assert panel.timeline.records, panel.status.text()
    click(widgets["ballknown"])
    press(window, "F10")
    press(window, "F10")
    # `threshold` has no value without the platform: the step says so
    assert [r.transition for r in panel.timeline.records] == [None, "BallKnownT"]
    assert "threshold" in panel.status.text()
    window.document.set_condition("CloseEnoughT", "robot.ball.distance < robot.reach")
    assert list(panel.field_widgets) == ["ballknown", "ball.distance", "reach"]


def test_transitions_after_the_one_taken_show_not_checked(striker):
    tid = striker.document.add_transition("SearchBallState", "KickState", "robot.fallen")
    panel = striker.panels["run"]
    press(striker, "F10")
    assert badges(striker) == {"BallKnownT": False, tid: False}  # both evaluated, in order
    assert panel.timeline.records[-1].checked == (("BallKnownT", False), (tid, False))
    click(panel.field_widgets["ballknown"])
    press(striker, "F10")
    # the first true condition wins: the lower-priority one was not evaluated
    assert badges(striker) == {"BallKnownT": True, tid: "unchecked"}
    texts = {item.data(0): item.text() for item in striker.scene.run_overlay().items["values"]}
    assert texts == {"BallKnownT": "✓ true", tid: "not checked"}
