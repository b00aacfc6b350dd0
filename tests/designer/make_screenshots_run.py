"""Render docs/screenshots/run-in-progress.png, run-attached.png and build-failed.png offscreen.

Run: QT_QPA_PLATFORM=offscreen .venv/bin/python tests/designer/make_screenshots_run.py
Works on a copy of examples/striker.fsc in a temporary folder (a build writes beside the
design). The run: the striker on the soccer simulator, a few hundred steps in and still running,
with a breakpoint on KickState. The failed build: a typo in a raw C++ condition, built with
Ctrl+B, the error clicked (its transition selected).
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MUJOCO_GL", "disable")

from PySide6.QtCore import QSettings, Qt  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "docs" / "screenshots"
SIZE = (1500, 940)


def settle(app, seconds: float = 0.3) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        app.processEvents()
        time.sleep(0.01)


def window_on(folder: Path, app):
    from fsc.designer.mainwindow import MainWindow

    design = folder / "striker.fsc"
    shutil.copy(REPO / "examples" / "striker.fsc", design)
    window = MainWindow(settings=QSettings(str(folder / "s.ini"), QSettings.Format.IniFormat),
                        recovery_dir=folder / "recovery", autosave_ms=3_600_000)
    window.resize(*SIZE)
    window.show()
    assert window.open_file(design)
    settle(app)
    return window


def run_in_progress(folder: Path, app) -> Path:
    window = window_on(folder, app)
    panel = window.panels["run"]
    window.docks["run"].raise_()
    window.resizeDocks([window.docks["run"]], [560], Qt.Orientation.Horizontal)
    window.document.select(["KickState"])
    panel.toggle_breakpoint_on_selection()
    window.document.select([])
    assert panel.use_simulator("soccer", seed=1)
    for _ in range(230):
        panel.step()
    panel.rate.setValue(40)
    panel.run()
    settle(app, 0.5)
    for key in ("problems", "build"):  # nothing to see there during a clean run
        window.docks[key].hide()
    settle(app)
    window.view.fit()
    settle(app)
    path = OUT / "run-in-progress.png"
    window.grab().save(str(path))
    panel.pause()
    window.close()
    return path


def run_attached(folder: Path, app) -> Path:
    """Two running controllers attached (Attach to robot…): one built from the open file, in
    front with its inputs as columns, one from another version of it (warned about)."""
    from fsc.link import Publisher
    from fsc.link.protocol import hello_for
    from fsc.run import ManualSource, RunSession

    window = window_on(folder, app)
    panel = window.panels["run"]
    window.docks["run"].raise_()
    window.resizeDocks([window.docks["run"]], [620], Qt.Orientation.Horizontal)
    machine, profile = window.document.machine, window.document.profile
    design = window.document.path
    robots = [Publisher(0, hello_for(machine, file=design, period=0.025)),
              Publisher(0, hello_for(machine, sha256="5e" * 32, period=0.025))]
    try:
        panel.attach([f"127.0.0.1:{robot.port}" for robot in robots])
        for robot, steps in zip(robots, (40, 65), strict=True):
            assert robot.wait_for_viewers(1, timeout=10)
            source = ManualSource()
            session = RunSession(machine, profile, source, file=str(design))
            for step in range(steps):  # the second one loses the ball at the end
                source.set("ballknown", 12 <= step < 58)
                source.set("ball.distance", round(max(0.05, 2.0 - 0.06 * step), 2))
                record = session.step().record
                robot.publish(record._replace(inputs=session.input_values()), step * 0.025)
        settle(app, 1.0)
        panel.traces.setCurrentIndex(1)
        for key in ("problems", "build"):
            window.docks[key].hide()
        settle(app)
        window.view.fit()
        settle(app)
        path = OUT / "run-attached.png"
        window.grab().save(str(path))
    finally:
        panel.detach_all()
        for robot in robots:
            robot.close()
    window.close()
    return path


def build_failed(folder: Path, app) -> Path:
    window = window_on(folder, app)
    window.exec_dialog = lambda dialog: False  # the Code Editor would be modal
    window.document.set_condition("CloseEnoughT", "robot.ball.distanse < 0.3", "cpp")
    window.actions["build"].trigger()
    panel = window.panels["build"]
    deadline = time.monotonic() + 120
    while (panel.running or panel.result is None) and time.monotonic() < deadline:
        settle(app, 0.1)
    assert panel.result is not None and panel.result.status == "failed", panel.result
    first = panel.diagnostic_items()[0]
    panel.errors.setCurrentItem(first)
    panel._activated(first)  # what a click does: select the transition, open the editor
    window.resizeDocks([window.docks["build"]], [330], Qt.Orientation.Vertical)
    window.view.fit()
    settle(app)
    path = OUT / "build-failed.png"
    window.grab().save(str(path))
    window.close()
    return path


def main() -> int:
    from fsc.designer.app import application

    app = application()
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "run").mkdir()
        (Path(tmp) / "build").mkdir()
        (Path(tmp) / "attached").mkdir()
        print(run_in_progress(Path(tmp) / "run", app))
        print(run_attached(Path(tmp) / "attached", app))
        print(build_failed(Path(tmp) / "build", app))
    return 0


if __name__ == "__main__":
    sys.exit(main())
