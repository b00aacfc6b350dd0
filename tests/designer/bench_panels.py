"""What the panels cost on a large design (1,000 states, 3,000 transitions).

Run: QT_QPA_PLATFORM=offscreen .venv/bin/python tests/designer/bench_panels.py
Prints seconds for: building the object browser; one state move with a transition or a state
shown in the property browser (document + object browser + property browser, no scene); one
structural change (the object browser rebuilds); the checker's diagnostics and the Problems
panel filling its list. Not a test: timings vary with the machine's load.
"""

from __future__ import annotations

import os
import random
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtWidgets import QApplication  # noqa: E402


def big_machine(n_states: int = 1000, per_state: int = 3, seed: int = 0):
    from fsc.model import Machine, State, Transition

    rng = random.Random(seed)
    states = [State(f"S{i}", (i % 40) * 200.0, (i // 40) * 120.0) for i in range(n_states)]
    n = 0
    for state in states:
        for _ in range(per_state):
            target = f"S{rng.randrange(n_states)}"
            state.transitions.append(Transition(f"T{n}", target, "robot.x > 1"))
            n += 1
    return Machine("Big", states)


def timed(label: str, fn, repeat: int = 1) -> None:
    start = time.perf_counter()
    for i in range(repeat):
        fn(i)
    print(f"{label:<48} {(time.perf_counter() - start) / repeat:8.4f} s")


def main() -> int:
    from fsc.designer.document import Document
    from fsc.designer.object_browser import ObjectBrowser
    from fsc.designer.problems_panel import ProblemsPanel
    from fsc.designer.property_browser import PropertyBrowser

    app = QApplication.instance() or QApplication(sys.argv)
    doc = Document(big_machine())
    holder = {}
    timed("object browser: build", lambda _i: holder.setdefault("ob", ObjectBrowser(doc)))
    holder["pb"] = PropertyBrowser(doc)
    problems = ProblemsPanel(doc)
    doc.select(["T5"])
    timed("move one state, a transition shown (each)",
          lambda i: doc.move_states({"S1": (i, i)}, merge_key="drag"), repeat=50)
    doc.select(["S1"])
    timed("move one state, that state shown (each)",
          lambda i: doc.move_states({"S1": (i, 5 + i)}, merge_key="drag"), repeat=50)
    timed("add an action (object browser rebuilds)", lambda _i: doc.add_action("S3", "Foo"))
    timed("checker: Document.diagnostics()", lambda _i: doc.diagnostics())
    timed("problems panel: fill (diagnostics cached)", lambda _i: problems.refresh())
    app.processEvents()
    return 0


if __name__ == "__main__":
    sys.exit(main())
