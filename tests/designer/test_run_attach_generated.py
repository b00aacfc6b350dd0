"""The designer attached to a generated C++ controller over loopback (SPEC section 9): the Run
panel's trace of it is the controller's own ``--trace`` file, step for step, with the robot's
input values as columns. Skipped where the other C++ tests skip (no g++ or make)."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from PySide6.QtCore import Qt

from fsc.trace import read_trace

WAIT = 240_000
"""Milliseconds: generating and compiling the controller takes a while on a loaded machine."""
INPUTS = [
    {"ballknown": False, "ball": {"distance": 3.0}},
    {"ballknown": True, "ball": {"distance": 1.0}},
    {"ball": {"distance": 0.2}},
    {"ball": {"distance": 0.1}},
    {"ballknown": False},
    {},
]
pytestmark = pytest.mark.skipif(shutil.which("g++") is None or shutil.which("make") is None,
                                reason="needs g++ and make")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_attached_to_generated_cpp_the_steps_are_the_controllers_own_trace(
        qtbot, striker, tmp_path: Path):
    panel = striker.panels["run"]
    striker.docks["run"].raise_()
    inputs = tmp_path / "inputs.jsonl"
    inputs.write_text("".join(json.dumps(line) + "\n" for line in INPUTS))
    trace = tmp_path / "trace.jsonl"
    port = free_port()
    controller = subprocess.Popen(
        [sys.executable, "-m", "fsc.cli.main", "run", str(striker.document.path), "--inputs",
         str(inputs), "--backend", "cpp", "--link", str(port), "--link-wait", "1",
         "--record-inputs", "--trace", str(trace)],
        cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    address = f"127.0.0.1:{port}"
    try:
        panel.ask_addresses = lambda: address
        panel.attach_button.click()
        timeline = panel.attached_timelines[address]
        qtbot.waitUntil(lambda: len(timeline.records) == len(INPUTS), timeout=WAIT)
        # built from the file the window has open: no warning
        assert panel.attached[address].mismatch is None
        _, err = controller.communicate(timeout=WAIT / 1000)
        assert controller.returncode == 0, err
    finally:
        controller.kill()
        controller.wait()
        panel.detach_all()
    own = [json.loads(line) for line in trace.read_text().splitlines()]
    assert len(own) == len(INPUTS)
    assert [r.to_json_dict() for r in timeline.records] == own
    assert timeline.records == read_trace(trace)
    # the robot's input values, step by step, as the controller's trace recorded them
    model = timeline.model
    headers = [model.headerData(c, Qt.Orientation.Horizontal) for c in range(model.columnCount())]
    column = headers.index("ball.distance")
    assert [model.index(r, column).data() for r in range(len(own))] == \
        [str(line["inputs"]["ball.distance"]) for line in own]
    assert [model.input_value(r, "ballknown") for r in range(len(own))] == \
        [line["inputs"]["ballknown"] for line in own]
    assert all(r.checked is not None for r in timeline.records)  # condition values too
