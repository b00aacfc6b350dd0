"""The designer's Run panel: how many planner steps per second it sustains while showing them.

    .venv/bin/python bench/run_panel.py [--steps N] [--repeat R] [--no-sim]

Prints (no assertions on speed), each the best of R runs over N steps of the bundled striker in
the full main window, offscreen:
- engine alone: ``RunSession.step`` on manual inputs (explain mode, breakpoint checks), no Qt;
- panel, manual: ``RunPanel.step`` as Step/Run call it: the step, a trace-table row, the
  timeline slider, the diagram's run marks, the taken transition's flash and the value badges;
  the manual robot's ``ballknown`` flips every 25 steps so transitions are taken;
- panel, soccer simulator: the same on the dm-control soccer plug-in (physics included), with
  its live view repainted after every step;
- repaint: the window painted once after a step (what the event loop adds per shown frame).

The Run panel's top rate is 200 steps per second (one step per 5 ms timer tick).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MUJOCO_GL", "disable")

from PySide6.QtCore import QSettings  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-sim", action="store_true", help="leave out the soccer simulator")
    args = parser.parse_args(argv)

    from fsc.designer.app import application
    from fsc.designer.mainwindow import MainWindow
    from fsc.io.fsc_format import read_fsc
    from fsc.platform import load_profile
    from fsc.run import ManualSource, RunSession

    app = application()
    n = args.steps
    with tempfile.TemporaryDirectory() as tmp:
        design = Path(tmp) / "striker.fsc"
        shutil.copy(REPO / "examples" / "striker.fsc", design)

        machine = read_fsc(design).machine
        profile = load_profile("soccer")

        def engine_alone() -> None:
            source = ManualSource()
            session = RunSession(machine, profile, source)
            for i in range(n):
                source.set("ballknown", (i // 25) % 2 == 1)
                session.step()

        window = MainWindow(settings=QSettings(str(Path(tmp) / "s.ini"),
                                               QSettings.Format.IniFormat),
                            recovery_dir=Path(tmp) / "recovery", autosave_ms=3_600_000)
        window.resize(1400, 880)
        window.show()
        window.open_file(design)
        window.docks["run"].raise_()
        app.processEvents()
        panel = window.panels["run"]

        def panel_manual() -> None:
            panel.use_manual()
            box = panel.field_widgets["ballknown"]
            for i in range(n):
                box.setChecked((i // 25) % 2 == 1)
                panel.step()

        def panel_sim() -> None:
            panel.use_simulator("soccer")
            panel.reset()
            for _ in range(n):
                panel.step()

        def repaint() -> None:
            panel.step()
            window.repaint()

        rows = [("engine alone (RunSession.step)", best(engine_alone, args.repeat), n),
                ("panel, manual inputs", best(panel_manual, args.repeat), n)]
        if not args.no_sim:
            rows.append(("panel, soccer simulator", best(panel_sim, args.repeat), n))
        panel.use_manual()
        rows.append(("window repaint after a step", best(repaint, args.repeat * 10), 1))
        for label, seconds, steps in rows:
            per = seconds / steps
            print(f"{label:34s} {per * 1e3:8.3f} ms/step  {1 / per:10,.0f} steps/s")
        window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
