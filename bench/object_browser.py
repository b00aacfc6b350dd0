"""The Object Browser on a large nested design: how long it takes to show each kind of edit.

    .venv/bin/python bench/object_browser.py [--states 1000] [--seed 1] [--runs 3]
    .venv/bin/python bench/object_browser.py --against REV   # REV's code too, side by side

The design is ``tests.helpers.machines.random_machine`` (seed 1, 1,000 states: 285 composites,
1,447 transitions, about 3,400 rows). One document and one shown browser (no main window:
nothing else listens); each figure is the median over ``--runs`` fresh processes of the
median of 5 edits (wall clock; no assertion on speed), from the edit through the document
until the browser shows it: the edit, the browser's update (``refresh`` is called at once
for a revision whose browser waits for a timer after an edit of a big design), the events
that follow and a repaint of the browser.

- fill: a fresh browser filled with the whole design;
- add a state, delete a state (with its transitions), rename a state (the transitions into
  it show the new name), a condition edit, a new action;
- drop into a composite: five top-level states moved into a composite state in one step, as
  the canvas's drop does;
- undo of a drop: the five states back at top level.

``--against REV`` runs the same script on a git worktree of REV (in a subprocess with that
tree's ``src`` first on the path) and prints both columns with the ratio.
"""

from __future__ import annotations

import json
import os
import random
import statistics
import sys
import time

from revisions import (  # (bench/, the script's folder)
    ROOT,
    bench_arguments,
    print_columns,
    runs_said,
    side_by_side,
)

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

sys.path.insert(0, str(ROOT))  # tests.helpers

EDITS = 5
"""Edits of each kind per process (their median is the process's figure)."""


def measure(states: int, seed: int) -> dict[str, float]:
    from PySide6.QtWidgets import QApplication
    from tests.helpers.machines import random_machine

    from fsc.designer.document import Document
    from fsc.designer.object_browser import ObjectBrowser

    app = QApplication.instance() or QApplication(sys.argv[:1])
    doc = Document(random_machine(random.Random(seed), n_states=states))
    machine = doc.machine
    figures: dict[str, float] = {}

    start = time.perf_counter()
    browser = ObjectBrowser(doc)
    browser.resize(420, 900)
    browser.show()
    browser.refresh()  # (a big design's first fill waits for a timer)
    app.processEvents()
    browser.repaint()
    figures["fill"] = time.perf_counter() - start
    rows = 0

    def count(item) -> None:
        nonlocal rows
        for row in range(item.rowCount()):
            rows += 1
            count(item.child(row))

    count(browser.model.invisibleRootItem())
    figures["rows"] = rows

    def timed(name: str, edit) -> None:
        taken = []
        for i in range(EDITS):
            app.processEvents()
            start = time.perf_counter()
            edit(i)
            if browser._fill_timer.isActive():  # a revision that shows the edit later
                browser.refresh()
            app.processEvents()
            browser.repaint()
            taken.append(time.perf_counter() - start)
        figures[name] = statistics.median(taken)

    composite = next(s for s in machine.states if s.is_composite)
    leaves = [s for s in machine.all_states() if not s.children and s.transitions]
    transitions = [t for s in machine.all_states() for t in s.transitions]

    timed("add a state", lambda i: doc.add_state(50.0 * i, -500.0, state_id=f"Added{i}"))
    timed("rename a state", lambda i: doc.rename(leaves[i].id, f"Renamed{i}"))
    timed("condition edit", lambda i: doc.set_condition(transitions[i].id,
                                                       f"robot.ball.distance < {i}"))
    timed("add an action", lambda i: doc.add_action(leaves[i + 10].id, f"Wave{i}"))
    timed("delete a state", lambda i: doc.remove_elements([leaves[i + 20].id]))

    def drop(_i: int) -> None:
        dropped = [s.id for s in machine.states if not s.is_composite][:5]
        doc.move_states({sid: (composite.x, composite.y) for sid in dropped},
                        parents=dict.fromkeys(dropped, composite.id))

    timed("drop 5 into a composite", drop)
    timed("undo of a drop", lambda _i: doc.undo_stack.undo())
    return figures


def main() -> None:
    args = bench_arguments(__doc__.splitlines()[0], runs=3).parse_args()
    if args.json:
        print(json.dumps(measure(args.states, args.seed)))
        return
    columns, loads = side_by_side(__file__, args)
    print_columns(f"object browser: random_machine(seed {args.seed}, {args.states} states); "
                  f"seconds, {EDITS} edits per run, {runs_said(args, loads)}", columns,
                  digits=4, counts={"rows"})


if __name__ == "__main__":
    main()
