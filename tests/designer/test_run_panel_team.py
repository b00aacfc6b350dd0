"""The Run panel on the two-a-side soccer simulator: the open design plays home1 (and, by
default, home2 too), the live view shows every player coloured by its controller's state; the
designer follows every controller of a team run at once over the live link."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
from pathlib import Path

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


def test_the_designer_follows_every_controller_of_a_team_at_once(qtbot, make_run_window,
                                                                   tmp_path):
    examples = Path(__file__).resolve().parents[2] / "examples" / "behaviour"
    folder = tmp_path / "team"
    shutil.copytree(examples, folder)  # the striker includes getup.fsc beside it
    striker, keeper = folder / "striker.fsc", folder / "keeper.fsc"
    window = make_run_window(striker)
    panel = window.panels["run"]
    window.docks["run"].raise_()
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    traces = tmp_path / "traces"
    steps = 20
    run = subprocess.Popen(
        [sys.executable, "-m", "fsc.cli.main", "run", str(striker), "--sim", "soccer2",
         "--steps", str(steps), "--sim-option", f"teammate={keeper}", "--link", str(port),
         "--link-wait", "1", "--record-inputs", "--trace-dir", str(traces)],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    home1, home2 = f"127.0.0.1:{port}", f"127.0.0.1:{port + 1}"
    try:
        panel.ask_addresses = lambda: f"{home1}, {home2}"
        panel.attach_button.click()
        qtbot.waitUntil(lambda: all(len(panel.attached_timelines[a].records) == steps
                                    for a in (home1, home2)), timeout=240_000)
        _, err = run.communicate(timeout=240)
        assert run.returncode == 0, err
        window.grab().save(str(tmp_path / "run_panel_team_attached.png"))
        got = {a: [r.to_json_dict() for r in panel.attached_timelines[a].records]
               for a in (home1, home2)}
        mismatch = {a: panel.attached[a].mismatch for a in (home1, home2)}
    finally:
        run.kill()
        run.wait()
        panel.detach_all()
    for address, key in ((home1, "home1"), (home2, "home2")):
        own = [json.loads(line) for line in (traces / f"{key}.jsonl").read_text().splitlines()]
        assert got[address] == own, key  # the controller's own trace, inputs included
    assert mismatch[home1] is None  # the open design plays home1
    assert mismatch[home2] is not None  # the keeper is another design: warned
