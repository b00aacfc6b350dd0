"""Generate and Build from the designer: the window stays live while g++ runs, the Build panel
streams the output and the status, Cancel stops a build, and a compiler error in a raw C++
condition, clicked, selects its transition and opens the Code Editor at the error.

Two real C++ builds in all (a few seconds each); the cancel test uses a profile whose build
command is a long ``sleep``."""

from __future__ import annotations

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QKeySequence
from PySide6.QtTest import QTest

BUILD_TIMEOUT_MS = 120_000


def press(window, keys: str) -> None:
    QTest.keySequence(window, QKeySequence(keys))


def wait_done(qtbot, window, timeout=BUILD_TIMEOUT_MS):
    panel = window.panels["build"]
    qtbot.waitUntil(lambda: not panel.running and panel.result is not None, timeout=timeout)
    return panel.result


def test_generate_then_build_the_example_from_the_window(qtbot, striker, striker_file):
    panel = striker.panels["build"]
    press(striker, "Ctrl+G")
    result = wait_done(qtbot, striker)
    assert result.ok, panel.output.toPlainText()
    out = striker_file.parent / "generated"  # the soccer profile's output folder
    assert (out / "controller.hpp").is_file() and (out / "Makefile").is_file()
    assert "generated cpp code in" in panel.output.toPlainText()
    assert panel.status.text().startswith("Generated")

    # the event loop keeps running while the build runs: a 20 ms timer keeps firing
    ticks = []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(1))
    timer.start(20)
    press(striker, "Ctrl+B")
    assert panel.running and panel.cancel_button.isEnabled()
    result = wait_done(qtbot, striker)
    timer.stop()
    assert result.ok, panel.output.toPlainText()
    assert result.summary.startswith("build succeeded")
    assert panel.status.text().startswith("Build succeeded")
    assert not panel.cancel_button.isEnabled()
    assert len(ticks) >= 20  # the build took a second or more, and the window never froze
    text = panel.output.toPlainText()
    assert "$ make" in text and "g++" in text  # streamed lines, in order
    assert text.index("$ make") < text.index("g++")
    command_line = next(line for line in text.splitlines() if line.startswith("$ make"))
    assert "command of platform profile 'soccer'" in command_line  # says whose it runs
    assert (out / "striker").is_file()
    assert panel.diagnostic_items() == []
    assert striker.docks["build"].isVisible()


def test_typo_in_raw_cpp_condition_click_lands_on_the_transition(qtbot, striker,
                                                                  striker_file):
    document = striker.document
    typo = "robot.ball.distanse < 0.3"
    document.set_condition("CloseEnoughT", typo, "cpp")
    assert document.is_modified()
    document.select(["SearchBallState"])
    press(striker, "Ctrl+B")
    result = wait_done(qtbot, striker)
    assert result.status == "failed"
    assert not document.is_modified()  # saved before building: the #line targets match
    assert 'lang="cpp"' in striker_file.read_text()
    panel = striker.panels["build"]
    assert panel.status.text().startswith("Build failed")
    items = panel.diagnostic_items()
    assert items, panel.output.toPlainText()
    first = items[0]
    assert first.text(2) == "CloseEnoughT"
    assert "distanse" in first.text(3)
    assert first.text(1).startswith("striker.fsc:")

    rect = panel.errors.visualItemRect(first)
    QTest.mouseClick(panel.errors.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, rect.center())
    assert document.selected_ids() == ["CloseEnoughT"]
    assert striker.scene.transition_items["CloseEnoughT"].isSelected()
    assert len(striker.dialogs) == 1
    dialog = striker.dialogs[0]
    assert dialog.windowTitle() == "Condition of CloseEnoughT"
    assert dialog.condition() == typo and dialog.lang() == "cpp"
    cursor = dialog.editor.textCursor()
    # gcc's column points at the misspelt member: the cursor is there, the word selected
    assert cursor.selectedText() == "distanse"
    assert cursor.selectionStart() == typo.index("distanse")


def slow_design(tmp_path):
    """A design whose platform builds with a 30 s ``sleep``."""
    (tmp_path / "slow.platform.toml").write_text(
        'name = "slow"\n\n[robot]\nready = { type = "bool" }\n\n[actions]\nWait = "wait"\n\n'
        '[codegen]\ntarget = "python"\noutput = "slow-out"\n\n'
        '[build]\ncommand = "echo started; sleep 30"\n', encoding="utf-8")
    design = tmp_path / "slow.fsc"
    design.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="Slow"'
        ' platform="slow.platform.toml">\n'
        '  <state id="A" x="100" y="100">\n'
        '    <transition id="T" event="" cond="robot.ready" target="A"/>\n'
        '    <action id="Wait"/>\n  </state>\n</scxml>\n', encoding="utf-8")
    return design


def test_cancel_stops_a_running_build(qtbot, make_run_window, tmp_path):
    window = make_run_window(slow_design(tmp_path))
    panel = window.panels["build"]
    press(window, "Ctrl+B")
    qtbot.waitUntil(lambda: "started" in panel.output.toPlainText() or not panel.running,
                    timeout=30_000)
    assert "started" in panel.output.toPlainText(), (panel.status.text(), window.errors,
                                                     panel.output.toPlainText())
    assert panel.running
    assert panel.cancel_button.isVisible(), "the Build dock is shown when a build starts"
    QTest.mouseClick(panel.cancel_button, Qt.MouseButton.LeftButton)
    result = wait_done(qtbot, window, timeout=15_000)
    assert result.status == "cancelled"
    assert panel.status.text().startswith("Build cancelled")


def test_design_errors_stop_generation_with_a_clear_status(qtbot, striker):
    striker.document.set_condition("BallKnownT", "robot.ballknown &&")
    press(striker, "Ctrl+G")
    result = wait_done(qtbot, striker)
    assert result.status == "design-errors"
    panel = striker.panels["build"]
    assert "the design has errors" in panel.status.text()
    assert "BallKnownT" in panel.output.toPlainText() or "striker.fsc:" in \
        panel.output.toPlainText()


def test_a_build_outlives_its_closed_panel_and_ends_cleanly(qtbot, make_run_window, tmp_path):
    from fsc.designer import build_panel

    window = make_run_window(slow_design(tmp_path))
    panel = window.panels["build"]
    press(window, "Ctrl+B")
    qtbot.waitUntil(lambda: "started" in panel.output.toPlainText(), timeout=30_000)
    job = panel.job
    window.close()
    destroyed = []
    panel.destroyed.connect(lambda: destroyed.append(True))
    window.docks["build"].deleteLater()  # the panel goes; its job's thread still runs
    qtbot.waitUntil(lambda: bool(destroyed), timeout=5_000)
    assert job in build_panel._LIVE_JOBS and job.isRunning()
    build_panel.stop_all_jobs()
    qtbot.waitUntil(lambda: job not in build_panel._LIVE_JOBS, timeout=5_000)
    assert job.result.status == "cancelled"
