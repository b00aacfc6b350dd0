"""Arrows routed around states after auto layout: what routing costs and how many arrows it
takes off the states, on random nested designs (``tests.helpers.machines.random_machine``).

    .venv/bin/python bench/arrow_routing.py [--states 1000] [--seed 1] [--against REV]

The design is laid out (``fsc.layout.auto_layout``), drawn in a scene, then every arrow's
drawn curve is sampled: "crossing" counts the arrows that run through a state other than
their ends and the containers around them, before and after ``DiagramScene.route_arrows``.
Figures: wall seconds of one routing pass (processor seconds beside it), no assertion.
``--against REV`` measures REV's code too (a git worktree, in a subprocess), side by side.
"""

from __future__ import annotations

import json
import os
import random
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
sys.path.insert(0, str(ROOT / "tests"))


def crossing(scene) -> int:
    """How many visible arrows run through a state that is not an end or around one."""
    from helpers.designer_ui import ends_and_around

    count = 0
    for tid, item in scene.transition_items.items():
        source, transition = scene.transition_info(tid)[:2]
        if not item.isVisible() or transition.target is None \
                or not scene.has_state(transition.target):
            continue
        ends = {scene.shown_id(source.id), scene.shown_id(transition.target)}
        if len(ends) == 1:
            continue
        exempt = ends_and_around(scene, ends)
        path = item.path()
        points = [path.pointAtPercent(k / 60) for k in range(1, 60)]
        near = scene._state_grid.meeting(path.boundingRect())
        if any(i not in exempt and scene.state_rect(i).adjusted(2, 2, -2, -2).contains(p)
               for i in near for p in points):
            count += 1
    return count


def measure(states: int, seed: int) -> dict[str, float]:
    from PySide6.QtWidgets import QApplication

    from fsc.designer.document import Document
    from fsc.designer.scene import DiagramScene
    from fsc.layout import apply_layout, auto_layout
    from helpers.machines import random_machine

    app = QApplication.instance() or QApplication([])
    machine = random_machine(random.Random(seed), n_states=states)
    apply_layout(machine, auto_layout(machine))
    scene = DiagramScene(Document(machine))
    figures = {"arrows drawn": float(sum(1 for item in scene.transition_items.values()
                                          if item.isVisible())),
               "arrows through a state, before": float(crossing(scene))}
    wall, cpu = time.perf_counter(), time.process_time()
    routed = scene.route_arrows()
    figures["route_arrows, wall s"] = time.perf_counter() - wall
    figures["route_arrows, cpu s"] = time.process_time() - cpu
    figures["arrows routed"] = float(routed)
    figures["arrows through a state, after"] = float(crossing(scene))
    app.processEvents()
    return figures


def main() -> None:
    args = bench_arguments(__doc__.splitlines()[0]).parse_args()
    if args.json:
        print(json.dumps(measure(args.states, args.seed)))
        return
    columns, loads = side_by_side(__file__, args)
    print_columns(f"arrow routing after auto layout: random_machine(seed {args.seed}, "
                  f"{args.states} states); {runs_said(args, loads)}", columns, digits=2,
                  counts={key for key in columns["now"] if not key.endswith(" s")})


if __name__ == "__main__":
    main()
