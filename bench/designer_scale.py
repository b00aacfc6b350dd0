"""The designer on large nested designs, as a user meets them in the main window.

    .venv/bin/python bench/designer_scale.py [--states 1000] [--seed 1] [--huge 10000]
    .venv/bin/python bench/designer_scale.py --against REV   # REV's code too, side by side
    .venv/bin/python bench/designer_scale.py --runs 3        # medians of 3 runs each
    .venv/bin/python bench/designer_scale.py --runs 5 --fastest  # the fastest of 5 each

The design is ``tests.helpers.machines.random_machine`` (seed 1, 1,000 states: 285 composites,
1,447 transitions), saved to a file. Figures (wall clock, the median of ``--runs`` runs, each
in a fresh process; no assertion on speed; "(cpu)": the process's processor time for the same
span, what a machine busy with other work does not inflate):

- open: from the file to the main window painted with the design (Open in the window);
- open, panels filled: until the Problems panel and the Object Browser show the design too
  (a big design's panels fill in just after the first paint);
- analysis settles: how long the guard analysis goes on in slices after that (the gestures
  below are timed once it is done);
- select all: Ctrl+A until the window shows the selection (the press of the drag below comes
  after the user has seen it);
- drag: a press on a state (timed apart, with the events that follow it: a big selection's
  picture is taken then), then mouse steps across the canvas, each step's time with the
  repaint (the median and the worst of 8 steps), and the release (the drop's edit, until
  the window shows it);
- undo of that drag (one undo step, with the repaint);
- auto layout (the window's Auto Layout action, with the repaint) and its undo;
- a drag of a few states: five top-level states in the middle of the view, 8 steps (the median
  and the worst; the release usually lands on another state and is refused);
- huge: a design of ``--huge`` states opened in the window, to its first paint, then with
  what is due by then (the canvas's problem marks, the panels' fill) (0: skipped).

``--against REV`` runs the same script on a git worktree of REV (in a subprocess with that
tree's ``src`` first on the path) and prints both columns with the ratio.
"""

from __future__ import annotations

import json
import os
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

from revisions import (  # (bench/, the script's folder)
    ROOT,
    bench_arguments,
    print_columns,
    runs_said,
    side_by_side,
)

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

sys.path.insert(0, str(ROOT))  # tests.helpers


def settle(app, window, limit_s: float = 120.0) -> None:
    """Handle events until the document has no analysis left to do (or ``limit_s``), and
    until the canvas and the panels have shown its findings (their refreshes follow a pause
    of a quarter of a second)."""
    deadline = time.perf_counter() + limit_s
    while time.perf_counter() < deadline:
        app.processEvents()
        if not any(d.code == "guard-analysis-pending" for d in window.document.diagnostics()):
            break
        time.sleep(0.01)
    shown_by = time.perf_counter() + 0.6
    while time.perf_counter() < shown_by:
        app.processEvents()
        time.sleep(0.01)
    window.repaint()
    app.processEvents()


def measure(states: int, seed: int, huge: int) -> dict[str, float]:
    from PySide6.QtCore import QEvent, QPointF, QSettings, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication, QMessageBox
    from tests.helpers.machines import random_machine

    from fsc.designer.mainwindow import MainWindow
    from fsc.io.fsc_format import save_fsc

    app = QApplication.instance() or QApplication(sys.argv[:1])
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.fsc"
        save_fsc(random_machine(random.Random(seed), n_states=states), path)

        def new_window() -> MainWindow:
            window = MainWindow(
                settings=QSettings(str(Path(tmp) / "s.ini"), QSettings.Format.IniFormat),
                recovery_dir=Path(tmp) / "recovery", autosave_ms=3_600_000)
            window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
            window.show_error = lambda *a: None
            window.resize(1400, 880)
            window.show()
            app.processEvents()
            return window

        window = new_window()
        start, cpu = time.perf_counter(), time.process_time()
        window.open_file(path)
        window.repaint()  # the window drawn (a big design's panels fill in after it)
        figures["open"] = time.perf_counter() - start
        figures["open (cpu)"] = time.process_time() - cpu
        app.processEvents()
        problems, browser = window.panels["problems"], window.panels["object_browser"]
        deadline = time.perf_counter() + 60
        while time.perf_counter() < deadline and not (
                problems.model.rowCount() and browser.model.rowCount()):
            app.processEvents()
            time.sleep(0.002)
        figures["open, panels filled"] = time.perf_counter() - start

        # the guard analysis may go on in slices after the window is shown (a background
        # proof between events): the gestures are timed once it has settled
        start = time.perf_counter()
        settle(app, window)
        figures["analysis settles after open"] = time.perf_counter() - start

        view, scene = window.view, window.scene
        viewport = view.viewport()
        doc = window.document

        def shown() -> None:
            """Handle events until the window has painted what they changed."""
            app.processEvents()
            window.repaint()
            app.processEvents()

        start, cpu = time.perf_counter(), time.process_time()
        window.actions["select_all"].trigger()
        shown()
        figures["select all"] = time.perf_counter() - start
        figures["select all (cpu)"] = time.process_time() - cpu

        def send(kind, scene_pos: QPointF, buttons) -> None:
            pos = QPointF(view.mapFromScene(scene_pos))
            event = QMouseEvent(kind, pos, view.mapToGlobal(pos), Qt.MouseButton.LeftButton,
                                buttons, Qt.KeyboardModifier.NoModifier)
            QApplication.sendEvent(viewport, event)

        left = Qt.MouseButton.LeftButton

        def drag(grab: QPointF, name: str) -> None:
            """Press at ``grab``, 8 mouse steps, release: the steps' times as ``name``."""
            start = time.perf_counter()
            send(QEvent.Type.MouseButtonPress, grab, left)
            app.processEvents()
            figures[f"{name} press"] = time.perf_counter() - start
            steps, cpus = [], []
            for i in range(1, 9):
                start, cpu = time.perf_counter(), time.process_time()
                send(QEvent.Type.MouseMove, grab + QPointF(12 * i, 7 * i), left)
                app.processEvents()  # the scene's update, then the view's repaint
                steps.append(time.perf_counter() - start)
                cpus.append(time.process_time() - cpu)
            start = time.perf_counter()
            send(QEvent.Type.MouseButtonRelease, grab + QPointF(96, 56),
                 Qt.MouseButton.NoButton)
            shown()  # (the user sees the drop before the next gesture)
            figures[f"{name} release"] = time.perf_counter() - start
            figures[f"{name} step (median)"] = statistics.median(steps)
            figures[f"{name} step (worst)"] = max(steps)
            figures[f"{name} step (median, cpu)"] = statistics.median(cpus)
            figures[f"{name} step (worst, cpu)"] = max(cpus)

        # a press in the middle of some top-level plain state that shows in the view
        visible = view.mapToScene(viewport.rect()).boundingRect()
        candidates = [s.id for s in doc.machine.states if not s.children
                      and visible.contains(scene.state_rect(s.id).center())]
        drag(scene.state_rect(candidates[0]).center(), "drag")
        figures["selected"] = float(len(doc.selected_ids()))

        start, cpu = time.perf_counter(), time.process_time()
        doc.undo_stack.undo()
        viewport.repaint()
        app.processEvents()
        figures["undo move"] = time.perf_counter() - start
        figures["undo move (cpu)"] = time.process_time() - cpu

        doc.select([])  # the whole design
        index = doc.undo_stack.index()
        start, cpu = time.perf_counter(), time.process_time()
        window.actions["auto_layout"].trigger()
        # the layout may run in the background: wait for it to land on the undo stack
        deadline = time.perf_counter() + 120
        while doc.undo_stack.index() == index and time.perf_counter() < deadline:
            app.processEvents()
            time.sleep(0.005)
        viewport.repaint()
        app.processEvents()
        figures["auto layout"] = time.perf_counter() - start
        figures["auto layout (cpu)"] = time.process_time() - cpu

        start, cpu = time.perf_counter(), time.process_time()
        doc.undo_stack.undo()
        viewport.repaint()
        app.processEvents()
        figures["undo auto layout"] = time.perf_counter() - start
        figures["undo auto layout (cpu)"] = time.process_time() - cpu

        # a few states (the most common drag): the design fitted to the view again (auto
        # layout fitted its far larger result), the five top-level plain states nearest the
        # middle of the view whose middle shows (no other state or arrow drawn over it),
        # selected (and shown so), then dragged by the first one's middle
        view.fit()
        settle(app, window)
        visible = view.mapToScene(viewport.rect()).boundingRect()

        def uncovered(state_id: str) -> bool:
            top = scene.itemAt(scene.state_rect(state_id).center(), view.transform())
            return getattr(top, "element_id", None) == state_id

        few = [i for i in sorted((s.id for s in doc.machine.states if not s.children),
                                 key=lambda i: (scene.state_rect(i).center()
                                                - visible.center()).manhattanLength())
               if uncovered(i)][:5]
        doc.select(few)
        shown()
        drag(scene.state_rect(few[0]).center(), "drag of 5")
        window.document.undo_stack.setClean()
        window.close()

        if huge:
            big = Path(tmp) / "huge.fsc"
            save_fsc(random_machine(random.Random(seed), n_states=huge), big)
            window = new_window()
            start, cpu = time.perf_counter(), time.process_time()
            window.open_file(big)
            window.repaint()
            figures[f"open {huge}, painted"] = time.perf_counter() - start
            figures[f"open {huge}, painted (cpu)"] = time.process_time() - cpu
            app.processEvents()  # what is due by then: the marks, the panels' fill
            figures[f"open {huge}"] = time.perf_counter() - start
            figures[f"open {huge} (cpu)"] = time.process_time() - cpu
            window.view.fit()
            start = time.perf_counter()
            window.view.viewport().repaint()
            figures[f"paint {huge}, whole design in view"] = time.perf_counter() - start
            window.close()
    return figures


def main() -> None:
    parser = bench_arguments(__doc__.splitlines()[0])
    parser.add_argument("--huge", type=int, default=10000)
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure(args.states, args.seed, args.huge)))
        return
    columns, loads = side_by_side(__file__, args, "--huge", str(args.huge))
    print_columns(f"designer at scale: random_machine(seed {args.seed}, {args.states} states);"
                  f" huge: {args.huge} states; seconds, {runs_said(args, loads)}", columns,
                  counts={"selected"})


if __name__ == "__main__":
    main()
