"""Arrows routed around states after auto layout: what routing costs and how many arrows it
takes off the states, on random nested designs (``tests.helpers.machines.random_machine``).

    .venv/bin/python bench/arrow_routing.py [--states 1000] [--seed 1]

The design is laid out (``fsc.layout.auto_layout``), drawn in a scene, then every arrow's
drawn curve is sampled: "crossing" counts the arrows that run through a state other than
their ends and the containers around them, before and after ``DiagramScene.route_arrows``.
Figures: wall seconds of one routing pass (processor seconds beside it), no assertion.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))


def crossing(scene) -> int:
    """How many visible arrows run through a state that is not an end or around one."""
    count = 0
    for tid, item in scene.transition_items.items():
        source, transition = scene.transition_info(tid)[:2]
        if not item.isVisible() or transition.target is None \
                or not scene.has_state(transition.target):
            continue
        ends = {scene.shown_id(source.id), scene.shown_id(transition.target)}
        if len(ends) == 1:
            continue
        exempt = set()
        for end in ends:
            exempt |= {s.id for s in scene.state_model(end).walk()}
            parent = scene.parent_id(end)
            while parent is not None:
                exempt.add(parent)
                parent = scene.parent_id(parent)
        path = item.path()
        points = [path.pointAtPercent(k / 60) for k in range(1, 60)]
        near = scene._state_grid.meeting(path.boundingRect())
        if any(i not in exempt and scene.state_rect(i).adjusted(2, 2, -2, -2).contains(p)
               for i in near for p in points):
            count += 1
    return count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    from PySide6.QtWidgets import QApplication

    from fsc.designer.document import Document
    from fsc.designer.scene import DiagramScene
    from fsc.layout import apply_layout, auto_layout
    from helpers.machines import random_machine

    app = QApplication.instance() or QApplication([])
    machine = random_machine(random.Random(args.seed), n_states=args.states)
    apply_layout(machine, auto_layout(machine))
    scene = DiagramScene(Document(machine))
    arrows = sum(1 for item in scene.transition_items.values() if item.isVisible())
    before = crossing(scene)
    wall, cpu = time.perf_counter(), time.process_time()
    routed = scene.route_arrows()
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    after = crossing(scene)
    print(f"{args.states} states, {arrows} arrows drawn (seed {args.seed})")
    print(f"route_arrows: {wall:.2f} s wall ({cpu:.2f} s cpu), {routed} arrows routed")
    print(f"arrows through a state: {before} before, {after} after")
    app.processEvents()


if __name__ == "__main__":
    main()
