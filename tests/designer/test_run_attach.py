"""The Run panel attached to running controllers over the live link (SPEC section 9): the
steps of `fsc run --link` as their own trace, Detach, a controller's restart, two controllers
in two colours, a design hash that differs, input values as trace columns (attached and local
runs). Real widgets and sockets on 127.0.0.1 only; every wait is bounded."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QCheckBox, QLabel, QPushButton

from fsc.link import Publisher
from fsc.link.protocol import file_sha256, hello_for
from fsc.trace import StepRecord, read_trace

REPO = Path(__file__).resolve().parents[2]
WAIT = 30_000
"""Milliseconds: generous, a loaded 2-core machine runs several test suites at once."""


def click(widget) -> None:
    QApplication.processEvents()
    assert widget.isVisible(), widget.objectName()
    if isinstance(widget, QCheckBox):
        at = QPoint(widget.height() // 2, widget.height() // 2)
        QTest.mouseClick(widget, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, at)
    else:
        QTest.mouseClick(widget, Qt.MouseButton.LeftButton)


def attach_by_hand(panel, text: str) -> None:
    """Click Attach to robot… and type ``text`` into its dialog."""
    panel.ask_addresses = lambda: text
    click(panel.attach_button)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def row_text(panel, address: str) -> str:
    return panel._attached_rows[address].findChild(QLabel, "attachedState").text()


def warning_of(panel, address: str) -> QLabel:
    return panel._attached_rows[address].findChild(QLabel, "attachedWarning")


def records(count: int, *, first: int = 0) -> list[StepRecord]:
    """A striker run: searching, then the ball is known and it goes to the ball."""
    out = []
    for step in range(first, first + count):
        if step < 3:
            out.append(StepRecord(step, "SearchBallState", ("SearchBallState",),
                                  ("SearchObject",), "BallKnownT" if step == 2 else None,
                                  (("BallKnownT", step == 2),)))
        else:
            out.append(StepRecord(step, "GoToBallState", ("GoToBallState",), ("GoToPose",),
                                  None, (("CloseEnoughT", False),)))
    return out


@pytest.fixture
def detach_afterwards(striker):
    yield striker.panels["run"]
    striker.panels["run"].detach_all()


def test_attached_to_fsc_run_link_the_steps_are_its_own_trace(qtbot, striker, tmp_path,
                                                                  detach_afterwards):
    panel = detach_afterwards
    striker.docks["run"].raise_()
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps({"ballknown": i >= 3, "ball": {"distance": 2.0 - i * 0.3}})
                              + "\n" for i in range(8)))
    port = free_port()
    trace = tmp_path / "trace.jsonl"
    controller = subprocess.Popen(
        [sys.executable, "-m", "fsc.cli.main", "run", str(striker.document.path), "--inputs",
         str(inputs), "--trace", str(trace), "--link", str(port), "--link-wait", "1"],
        cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        attach_by_hand(panel, f"127.0.0.1:{port}")
        address = f"127.0.0.1:{port}"
        timeline = panel.attached_timelines[address]
        assert panel.traces.count() == 2
        qtbot.waitUntil(lambda: len(timeline.records) == 8, timeout=WAIT)
        assert controller.wait(WAIT / 1000) == 0, controller.stderr.read() if \
            controller.stderr else ""
    finally:
        controller.kill()
        controller.wait()
    own = read_trace(trace)
    assert [r.to_json_dict() for r in timeline.records] == [r.to_json_dict() for r in own]
    assert all(r.checked is not None for r in timeline.records)
    # the same file it was built from: no warning; its state and machine are shown
    assert not warning_of(panel, address).isVisible()
    assert "Striker" in row_text(panel, address)
    # on the diagram, its last step's chain framed in its colour, the transition traced
    states, _ = panel.attach_overlay.marked(address)
    assert states == own[-1].active
    # the controller ended: the connection is lost and the designer tries again
    qtbot.waitUntil(lambda: "reconnecting" in row_text(panel, address), timeout=WAIT)
    # its tab in front: the diagram's run marks show its last step
    panel.traces.setCurrentIndex(1)
    marked = [i for i, item in striker.scene.state_items.items() if item.run_mark == "active"]
    assert marked == list(own[-1].active)
    striker.grab().save(str(tmp_path / "attached.png"))


def test_detach_removes_its_row_tab_and_marks(qtbot, striker, detach_afterwards):
    panel = detach_afterwards
    striker.docks["run"].raise_()
    hello = hello_for(striker.document.machine, file=striker.document.path, period=0.01)
    with Publisher(0, hello) as publisher:
        address = f"127.0.0.1:{publisher.port}"
        attach_by_hand(panel, address)
        assert publisher.wait_for_viewers(1, timeout=WAIT / 1000)
        for record in records(4):
            publisher.publish(record, record.step * 0.01)
        qtbot.waitUntil(lambda: len(panel.attached_timelines[address].records) == 4,
                        timeout=WAIT)
        assert panel.attach_overlay.marked(address) == (("GoToBallState",), None)
        controller = panel.attached[address]
        row = panel._attached_rows[address]
        click(row.findChild(QPushButton, "attachedDetach"))
        assert address not in panel.attached
        assert panel.traces.count() == 1
        assert not panel.attached_box.isVisible()
        assert panel.attach_overlay.marked(address) == ((), None)
        qtbot.waitUntil(lambda: not controller.following, timeout=WAIT)
        qtbot.waitUntil(lambda: publisher.viewers == 0, timeout=WAIT)


def test_a_restarted_controller_is_followed_again_with_a_fresh_trace(qtbot, striker,
                                                                      detach_afterwards):
    panel = detach_afterwards
    hello = hello_for(striker.document.machine, file=striker.document.path, period=0.01)
    first = Publisher(0, hello)
    port = first.port
    address = f"127.0.0.1:{port}"
    panel.attach([address], retry=0.05)
    timeline = panel.attached_timelines[address]
    try:
        assert first.wait_for_viewers(1, timeout=WAIT / 1000)
        for record in records(5):
            first.publish(record, None)
        qtbot.waitUntil(lambda: len(timeline.records) == 5, timeout=WAIT)
    finally:
        first.close()
    qtbot.waitUntil(lambda: "reconnecting" in row_text(panel, address), timeout=WAIT)
    with Publisher(port, hello) as second:  # the robot started again on the same port
        assert second.wait_for_viewers(1, timeout=WAIT / 1000)
        for record in records(2):
            second.publish(record, None)
        qtbot.waitUntil(lambda: len(timeline.records) == 2
                        and "connected" in row_text(panel, address), timeout=WAIT)
    assert [r.step for r in timeline.records] == [0, 1]
    assert panel.attached[address].connections == 2


def test_two_controllers_in_two_colours(qtbot, striker, tmp_path, detach_afterwards):
    panel = detach_afterwards
    striker.docks["run"].raise_()
    hello = hello_for(striker.document.machine, file=striker.document.path, period=0.01)
    with Publisher(0, hello) as a, Publisher(0, hello) as b:
        attach_by_hand(panel, f"127.0.0.1:{a.port}, 127.0.0.1:{b.port}")
        one, two = f"127.0.0.1:{a.port}", f"127.0.0.1:{b.port}"
        assert list(panel.attached) == [one, two]
        assert panel.attached[one].colour != panel.attached[two].colour
        assert a.wait_for_viewers(1, timeout=WAIT / 1000)
        assert b.wait_for_viewers(1, timeout=WAIT / 1000)
        for record in records(2):  # a still searches
            a.publish(record, None)
        for record in records(4):  # b goes to the ball
            b.publish(record, None)
        qtbot.waitUntil(lambda: len(panel.attached_timelines[one].records) == 2
                        and len(panel.attached_timelines[two].records) == 4, timeout=WAIT)
        assert panel.attach_overlay.marked(one)[0] == ("SearchBallState",)
        assert panel.attach_overlay.marked(two)[0] == ("GoToBallState",)
        # each frame drawn in its controller's colour
        pens = {item.data(1): item.pen().color().name()
                for key in (one, two) for item in panel.attach_overlay.shown[key].items
                if item.data(0) == "state"}
        assert pens == {"SearchBallState": panel.attached[one].colour,
                        "GoToBallState": panel.attached[two].colour}
        assert [panel.traces.tabText(i) for i in range(3)] == ["This run", f":{a.port}",
                                                               f":{b.port}"]
        striker.grab().save(str(tmp_path / "two-controllers.png"))


def test_a_controller_built_from_another_design_file_is_warned_about(qtbot, striker,
                                                                     detach_afterwards):
    panel = detach_afterwards
    machine = striker.document.machine
    other = hello_for(machine, sha256="0" * 64, period=0.01)
    same = hello_for(machine, sha256=file_sha256(striker.document.path), period=0.01)
    with Publisher(0, other) as wrong, Publisher(0, same) as right:
        bad, good = f"127.0.0.1:{wrong.port}", f"127.0.0.1:{right.port}"
        panel.attach([bad, good])
        qtbot.waitUntil(lambda: "connected" in row_text(panel, bad)
                        and "connected" in row_text(panel, good), timeout=WAIT)
        warning = warning_of(panel, bad)
        assert warning.isVisible()
        assert "another design file" in warning.text()
        assert not warning_of(panel, good).isVisible()
        # the open design edited and saved: its file changed, so the controller that matched
        # runs the old version now
        striker.document.set_condition("CloseEnoughT", "robot.ball.distance < 0.2")
        assert striker.save()
        qtbot.waitUntil(lambda: warning_of(panel, good).isVisible(), timeout=WAIT)


class _Controller(threading.Thread):
    """A hand-written controller speaking the live link with an "inputs" object per record,
    as generated controllers publish them when asked."""

    def __init__(self, hello, lines) -> None:
        super().__init__(daemon=True)
        self.server = socket.create_server(("127.0.0.1", 0))
        self.port = self.server.getsockname()[1]
        self.lines = [{"hello": hello}, *lines]

    def run(self) -> None:
        sock, _ = self.server.accept()
        with sock:
            sock.sendall("".join(json.dumps(line) + "\n" for line in self.lines).encode())
            sock.recv(1)  # until the viewer goes
        self.server.close()


def test_an_attached_robots_inputs_are_columns_of_its_trace(qtbot, striker, detach_afterwards):
    panel = detach_afterwards
    hello = hello_for(striker.document.machine, file=striker.document.path, period=0.01)
    lines = []
    for record in records(4):
        line = record.to_json_dict()
        line["@time"] = record.step * 0.01
        line["inputs"] = {"ballknown": record.step >= 2, "ball.distance": 1.5 - record.step}
        lines.append(line)
    robot = _Controller(hello, lines)
    robot.start()
    address = f"127.0.0.1:{robot.port}"
    panel.attach([address])
    model = panel.attached_timelines[address].model
    qtbot.waitUntil(lambda: model.rowCount() == 4, timeout=WAIT)
    headers = [model.headerData(c, Qt.Orientation.Horizontal) for c in range(model.columnCount())]
    assert headers[-2:] == ["ballknown", "ball.distance"]
    column = headers.index("ballknown")
    assert [model.index(r, column).data() for r in range(4)] == ["false", "false", "true",
                                                                  "true"]
    assert model.index(3, headers.index("ball.distance")).data() == "-1.5"


def test_a_local_run_shows_the_robots_inputs_per_step(qtbot, striker):
    panel = striker.panels["run"]
    striker.docks["run"].raise_()
    click(panel.step_button)
    click(panel.field_widgets["ballknown"])
    click(panel.step_button)
    model = panel.timeline.model
    headers = [model.headerData(c, Qt.Orientation.Horizontal) for c in range(model.columnCount())]
    assert "ballknown" in headers and "ball.distance" in headers
    column = headers.index("ballknown")
    assert [model.index(r, column).data() for r in range(2)] == ["false", "true"]
    assert model.index(0, headers.index("ball.distance")).data() == "10.0"


def test_a_controller_that_is_not_there_or_never_speaks_does_not_hold_up_the_window(
        qtbot, striker, detach_afterwards):
    panel = detach_afterwards
    striker.docks["run"].raise_()
    nobody = f"127.0.0.1:{free_port()}"
    silent = socket.create_server(("127.0.0.1", 0))  # accepts (the kernel's backlog), says nothing
    mute = f"127.0.0.1:{silent.getsockname()[1]}"
    try:
        panel.attach([nobody, mute], retry=0.05, silence=0.5)
        assert row_text(panel, nobody).endswith("connecting…")
        # the window goes on: a local run steps while both wait
        click(panel.step_button)
        click(panel.step_button)
        assert len(panel.timeline.records) == 2
        qtbot.waitUntil(lambda: "silent for 0.5 s" in row_text(panel, mute), timeout=WAIT)
        assert "reconnecting" in row_text(panel, mute)
        assert row_text(panel, nobody).endswith("connecting…")
        assert panel.attached_timelines[mute].records == []
    finally:
        silent.close()


def test_attaching_twice_or_to_a_bad_address_keeps_one_row_each(qtbot, striker,
                                                               detach_afterwards):
    panel = detach_afterwards
    port = free_port()
    attach_by_hand(panel, f"127.0.0.1:{port} localhost:notaport 127.0.0.1:{port}")
    assert list(panel.attached) == [f"127.0.0.1:{port}"]
    assert "expected HOST:PORT" in panel.status.text()
    assert not striker.document.undo_stack.canUndo()  # attaching edits nothing


def test_an_input_that_changed_since_the_step_before_is_bold(qtbot, striker):
    panel = striker.panels["run"]
    striker.docks["run"].raise_()
    click(panel.step_button)
    click(panel.field_widgets["ballknown"])
    click(panel.step_button)
    click(panel.step_button)
    model = panel.timeline.model
    headers = [model.headerData(c, Qt.Orientation.Horizontal) for c in range(model.columnCount())]
    known, fallen = headers.index("ballknown"), headers.index("fallen")

    def bold(row: int, column: int) -> bool:
        font = model.index(row, column).data(Qt.ItemDataRole.FontRole)
        return font is not None and font.bold()

    assert [bold(r, known) for r in range(3)] == [False, True, False]
    assert not any(bold(r, fallen) for r in range(3))


def test_opening_another_design_keeps_the_robots_and_checks_them_again(qtbot, striker,
                                                                       tmp_path,
                                                                       detach_afterwards):
    panel = detach_afterwards
    hello = hello_for(striker.document.machine, file=striker.document.path, period=0.01)
    with Publisher(0, hello) as publisher:
        address = f"127.0.0.1:{publisher.port}"
        panel.attach([address])
        assert publisher.wait_for_viewers(1, timeout=WAIT / 1000)
        for record in records(4):
            publisher.publish(record, None)
        qtbot.waitUntil(lambda: len(panel.attached_timelines[address].records) == 4,
                        timeout=WAIT)
        assert not warning_of(panel, address).isVisible()
        other = tmp_path / "other.fsc"
        other.write_text(
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Idle"'
            ' name="Other">\n  <state id="Idle" x="0" y="0"/>\n</scxml>\n')
        assert striker.open_file(other)
        assert list(panel.attached) == [address]  # still followed
        assert warning_of(panel, address).isVisible()  # ... but it runs another design now
        assert panel.attach_overlay.marked(address) == ((), None)  # none of its states here
