"""The Problems panel after an edit of a big design: the check, then the panel's refresh.

    .venv/bin/python bench/problems_refresh.py [--states 1000] [--seed 1] [--edits 6]
    .venv/bin/python bench/problems_refresh.py --against REV   # REV's code too, side by side
    .venv/bin/python bench/problems_refresh.py --runs 3 [--fastest]   # medians (or fastest)

The design is ``tests.helpers.machines.random_machine`` (seed 1, 1,000 states: 1,447
transitions, about 1,700 findings), proved to the end first. Then ``--edits`` times: five
top-level plain states dropped into a composite state (one undo step, as a drag onto it does),
and the drop undone. Figures (seconds, the median over the edits and their undos, each in a
fresh process per revision, the revisions taking turns; no assertion on speed; "(cpu)":
processor time):

- check after an edit: ``Document.diagnostics()`` (the checker and the guard analysis; the
  states moved are solved again, the rest found in the cache);
- panel refresh: the Problems panel's rows made from those diagnostics, and the panel painted;
- both: what the window does once the edit's pause has passed;
- in the window (``--window``, the default; ``--no-window`` skips it): the same design opened
  in the main window and proved, then the same drops (the states' parents changed, as the
  canvas's drop does) and undos; timed in the window's own calls: the check, the Problems
  panel's refresh (without the check it may start), and the whole span from the edit until
  the panel shows it (the canvas, the Object Browser and the marks on the canvas included:
  what the user waits for).

``--against REV`` runs the same script on a git worktree of REV (in a subprocess with that
tree's ``src`` first on the path) and prints both columns with the ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import sys
import time
from collections.abc import Callable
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


def drops_and_undos(doc, seed: int, edits: int, after: Callable[[str], None]) -> None:
    """``edits`` times: five top-level plain states dropped into a composite state (one undo
    step, as a drag onto it does), ``after("a drop")``, the undo, ``after("its undo")``."""
    plain = [s.id for s in doc.machine.states if not s.children]
    composites = [s.id for s in doc.machine.states if s.children]
    rng = random.Random(seed)
    for _ in range(edits):
        moved = rng.sample(plain, 5)
        into = rng.choice(composites)
        doc.move_states({}, parents=dict.fromkeys(moved, into))
        after("a drop")
        doc.undo_stack.undo()
        after("its undo")


def measure(states: int, seed: int, edits: int, window: bool = True) -> dict[str, float]:
    from PySide6.QtWidgets import QApplication
    from tests.helpers.machines import random_machine

    from fsc.analysis import analyse_design
    from fsc.designer.document import Document
    from fsc.designer.problems_panel import ProblemsPanel

    app = QApplication.instance() or QApplication(sys.argv[:1])
    machine = random_machine(random.Random(seed), n_states=states)
    analyse_design(machine)  # every chain proved: the window has settled after the open
    doc = Document(machine)
    panel = ProblemsPanel(doc)
    panel.resize(1000, 300)
    panel.show()
    panel.refresh()
    app.processEvents()
    rows = panel.model.rowCount()
    samples: dict[str, list[float]] = {}

    def timed(name: str) -> None:
        start, cpu = time.perf_counter(), time.process_time()
        doc.diagnostics()
        checked, checked_cpu = time.perf_counter(), time.process_time()
        panel.refresh()
        panel.repaint()
        end, end_cpu = time.perf_counter(), time.process_time()
        for key, value in ((f"check after {name}", checked - start),
                           (f"check after {name} (cpu)", checked_cpu - cpu),
                           (f"panel refresh after {name}", end - checked),
                           (f"panel refresh after {name} (cpu)", end_cpu - checked_cpu),
                           (f"both after {name}", end - start)):
            samples.setdefault(key, []).append(value)
        app.processEvents()

    drops_and_undos(doc, seed, edits, timed)
    figures = {key: statistics.median(values) for key, values in samples.items()}
    figures["rows"] = float(rows)
    panel.close()
    if window:
        figures.update(in_window(app, states, seed, edits))
    return figures


def in_window(app, states: int, seed: int, edits: int) -> dict[str, float]:
    import tempfile

    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QMessageBox
    from tests.helpers.machines import random_machine

    from fsc.designer.document import Document
    from fsc.designer.mainwindow import MainWindow
    from fsc.designer.problems_panel import ProblemsPanel
    from fsc.io.fsc_format import save_fsc

    spans: dict[str, list[float]] = {"check": [], "refresh": []}
    diagnostics, refresh = Document.diagnostics, ProblemsPanel.refresh

    def timed_diagnostics(doc):
        if doc._diagnostics is not None:
            return diagnostics(doc)
        start = time.process_time()
        try:
            return diagnostics(doc)
        finally:
            spans["check"].append(time.process_time() - start)

    def timed_refresh(panel):
        start, checked = time.process_time(), sum(spans["check"])
        try:
            refresh(panel)
        finally:  # without the check, when the refresh is the first to ask for it
            spans["refresh"].append(time.process_time() - start
                                    - (sum(spans["check"]) - checked))

    Document.diagnostics = timed_diagnostics  # type: ignore[method-assign]
    ProblemsPanel.refresh = timed_refresh  # type: ignore[method-assign]
    samples: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.fsc"
        save_fsc(random_machine(random.Random(seed), n_states=states), path)
        window = MainWindow(
            settings=QSettings(str(Path(tmp) / "s.ini"), QSettings.Format.IniFormat),
            recovery_dir=Path(tmp) / "recovery", autosave_ms=3_600_000)
        window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
        window.show_error = lambda *a: None
        window.resize(1400, 880)
        window.show()
        window.open_file(path)
        doc, panel = window.document, window.panels["problems"]
        deadline = time.perf_counter() + 120
        while time.perf_counter() < deadline and (
                any(d.code == "guard-analysis-pending" for d in doc.diagnostics())
                or not panel.model.rowCount()):
            app.processEvents()
            time.sleep(0.01)
        settle_until = time.perf_counter() + 1.0
        while time.perf_counter() < settle_until:
            app.processEvents()
            time.sleep(0.01)

        def until_shown(name: str) -> None:
            spans["check"].clear()
            spans["refresh"].clear()
            start, cpu = time.perf_counter(), time.process_time()
            deadline = start + 10
            while not spans["refresh"] and time.perf_counter() < deadline:
                app.processEvents()
                time.sleep(0.001)
            window.repaint()
            app.processEvents()
            for key, value in (
                    (f"window: check after {name} (cpu)", sum(spans["check"])),
                    (f"window: panel refresh after {name} (cpu)", sum(spans["refresh"])),
                    (f"window: {name} until the panel shows it", time.perf_counter() - start),
                    (f"window: {name} until the panel shows it (cpu)",
                     time.process_time() - cpu)):
                samples.setdefault(key, []).append(value)
            quiet = time.perf_counter() + 0.5
            while time.perf_counter() < quiet:
                app.processEvents()
                time.sleep(0.01)

        drops_and_undos(doc, seed, edits, until_shown)
        doc.undo_stack.setClean()
        window.close()
    Document.diagnostics, ProblemsPanel.refresh = diagnostics, refresh  # type: ignore
    return {key: statistics.median(values) for key, values in samples.items()}


def main() -> None:
    parser = bench_arguments(__doc__.splitlines()[0])
    parser.add_argument("--edits", type=int, default=6)
    parser.add_argument("--window", action=argparse.BooleanOptionalAction, default=True,
                        help="also time the drops in the main window")
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure(args.states, args.seed, args.edits, args.window)))
        return
    columns, loads = side_by_side(__file__, args, "--edits", str(args.edits),
                                  "--window" if args.window else "--no-window")
    print_columns(f"problems panel after edits: random_machine(seed {args.seed}, "
                  f"{args.states} states); seconds, median of {args.edits} edits and undos "
                  f"per run, {runs_said(args, loads)}", columns, digits=4, counts={"rows"})


if __name__ == "__main__":
    main()
