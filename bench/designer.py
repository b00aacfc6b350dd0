"""The designer on a large design: 1,000 states and 3,000 transitions by default.

    .venv/bin/python bench/designer.py [--states N] [--per-state K] [--repeat R]

Prints (no assertions on speed):
- open: reading the .fsc file into a Document;
- scene: building every item of the diagram (DiagramScene over the document);
- first paint: rendering the whole diagram once into an image the size of a window;
- to a drawn scene: the three together, the time from the file to pixels;
- move one state: one ``Document.move_states`` (what a drag step pushes) with the scene's
  incremental update of that state and its transitions; then the same followed by Qt's repaint
  of the changed region, at 100 % zoom (editing) and with the whole design in view (fit);
- full reconcile: a structural edit (add a state), reconciled against the model;
- the main window with every panel (object browser, property browser, problems): building it
  on the design, and moving the selected state there (every panel listening).

The design is a grid of states, each with K transitions to states picked by a seeded random
generator (self-loops and parallel transitions included), so every run is the same: by default
at most two grid cells away, as in a drawn design; ``--far``: anywhere, so that thousands of
long arrows cross every part of the canvas (the worst case for repainting). Each
figure is the best of R runs. Runs offscreen (no display needed).
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QRectF  # noqa: E402
from PySide6.QtGui import QImage, QPainter  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402
from timing import best  # noqa: E402

from fsc.designer.document import Document  # noqa: E402
from fsc.designer.scene import DiagramScene  # noqa: E402
from fsc.designer.view import DiagramView  # noqa: E402
from fsc.io.fsc_format import save_fsc  # noqa: E402
from fsc.model import Action, Machine, State, Transition  # noqa: E402


def grid_design(states: int, per_state: int, seed: int = 6, local: bool = True) -> Machine:
    """States on a grid, each with ``per_state`` transitions: to states at most two cells away
    (``local``, like a drawn design) or anywhere (long arrows across the whole canvas)."""
    rng = random.Random(seed)
    columns = max(1, int(states ** 0.5 * 1.3))
    ids = [f"S{i}" for i in range(states)]
    machine = Machine(name="Big", initial=ids[0])
    n = 0
    for i, state_id in enumerate(ids):
        x, y = (i % columns) * 220, (i // columns) * 140
        state = State(state_id, x, y, actions=[Action("Act")])
        for _ in range(per_state):
            n += 1
            if local:
                j = i + rng.randint(-2, 2) + columns * rng.randint(-2, 2)
                j = min(max(j, 0), states - 1)
            else:
                j = rng.randrange(states)
            state.transitions.append(Transition(f"T{n}", ids[j],
                                                f"robot.v > {rng.randrange(100)}"))
        machine.states.append(state)
    return machine


def paint(scene: DiagramScene, rect: QRectF, size=(1400, 880)) -> QImage:
    image = QImage(size[0], size[1], QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    scene.render(painter, QRectF(image.rect()), rect)
    painter.end()
    return image


def ms(times: list[float]) -> str:
    return f"{statistics.median(times) * 1000:8.2f} ms (best {min(times) * 1000:.2f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=1000)
    parser.add_argument("--per-state", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--far", action="store_true",
                        help="targets anywhere (long arrows) instead of at most two cells away")
    args = parser.parse_args()
    app = QApplication.instance() or QApplication(sys.argv[:1])

    machine = grid_design(args.states, args.per_state, local=not args.far)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.fsc"
        save_fsc(machine, path)
        size_kb = path.stat().st_size / 1024
        t_open, doc = best(args.repeat, lambda: Document.open(path))

        def build():
            return DiagramScene(doc)

        t_scene, scene = best(args.repeat, build)
        whole = scene.items_rect()
        t_paint, _ = best(args.repeat, lambda: paint(scene, whole))

        view = DiagramView(scene)
        view.resize(1400, 880)
        view.show()
        app.processEvents()

        # one drag step on a state near the middle, with its transitions redrawn
        target = machine.states[len(machine.states) // 2].id
        degree = len(scene._adjacent[target])

        def moves(paint_after: bool, n: int = max(10, args.repeat * 10)) -> list[float]:
            times = []
            for _ in range(n):
                state = doc.machine.state(target)
                start = time.perf_counter()
                doc.move_states({target: (state.x + 10, state.y)}, merge_key="bench")
                if paint_after:
                    app.processEvents()  # Qt repaints the region that changed
                times.append(time.perf_counter() - start)
            return times

        app.processEvents()
        t_update = moves(False)
        view.reset_zoom()
        view.centerOn(scene.state_rect(target).center())
        app.processEvents()
        t_near = moves(True)
        view.fit()
        app.processEvents()
        t_far = moves(True)
        t_reconcile, _ = best(args.repeat, lambda: doc.add_state(-500, -500))
        view.hide()

        # the same in the whole main window: object browser, property browser and problems
        # panel listen to the document too
        from PySide6.QtCore import QSettings

        from fsc.designer.mainwindow import MainWindow

        t_window, window = best(1, lambda: MainWindow(
            Document.open(path),
            settings=QSettings(str(Path(tmp) / "s.ini"), QSettings.Format.IniFormat),
            recovery_dir=Path(tmp) / "recovery"))
        window.show()
        app.processEvents()
        doc = window.document
        window.view.reset_zoom()
        window.view.centerOn(window.scene.state_rect(target).center())
        doc.select([target])
        app.processEvents()
        t_window_move = moves(True)
        window.document.undo_stack.setClean()
        window.close()

    print(f"designer bench: {args.states} states, {len(scene.transition_items)} transitions "
          f"({size_kb:.0f} KiB, {'far' if args.far else 'local'} targets), "
          f"best of {args.repeat}")
    print(f"  open (read .fsc into a Document)   {t_open * 1000:8.1f} ms")
    print(f"  scene (create every item)          {t_scene * 1000:8.1f} ms")
    print(f"  first paint of the whole diagram   {t_paint * 1000:8.1f} ms")
    print(f"  to a drawn scene (sum)             {(t_open + t_scene + t_paint) * 1000:8.1f} ms")
    print(f"  move one state ({degree} transitions), median of {len(t_update)}:")
    print(f"    document + scene update           {ms(t_update)}")
    print(f"    ... and repaint, 100 % zoom       {ms(t_near)}")
    print(f"    ... and repaint, whole design fit {ms(t_far)}")
    print(f"  structural edit, full reconcile    {t_reconcile * 1000:8.1f} ms")
    print(f"  main window with every panel: open {t_window * 1000:8.1f} ms; "
          f"move the selected state and repaint {ms(t_window_move)}")


if __name__ == "__main__":
    main()
