"""Auto layout for real designs: compact on a dense grid design, laid out in parts (one
composite's children, a few siblings), and cancellable through its progress callback."""

from __future__ import annotations

import random

import pytest
from tests.helpers.machines import random_machine

from fsc.layout import STATE_HEIGHT, V_GAP, Box, LayoutCancelled, auto_layout, design_boxes
from fsc.model import Machine, State, Transition


def grid_design(states: int, per_state: int, seed: int = 6) -> Machine:
    """States on a hand-made grid, each with transitions to states up to two cells away."""
    rng = random.Random(seed)
    columns = max(1, int(states ** 0.5 * 1.3))
    ids = [f"S{i}" for i in range(states)]
    machine = Machine(name="Grid", initial=ids[0])
    for i, state_id in enumerate(ids):
        state = State(state_id, (i % columns) * 220.0, (i // columns) * 140.0)
        for k in range(per_state):
            j = i + rng.randint(-2, 2) + columns * rng.randint(-2, 2)
            state.transitions.append(Transition(f"T{i}_{k}", ids[min(max(j, 0), states - 1)]))
        machine.states.append(state)
    return machine


def area(boxes) -> float:
    left = min(b.x - b.w / 2 for b in boxes.values())
    right = max(b.x + b.w / 2 for b in boxes.values())
    top = min(b.y - b.h / 2 for b in boxes.values())
    bottom = max(b.y + b.h / 2 for b in boxes.values())
    return (right - left) * (bottom - top)


def overlap(a, b) -> bool:
    return abs(a.x - b.x) * 2 < a.w + b.w and abs(a.y - b.y) * 2 < a.h + b.h


def test_a_dense_200_state_grid_is_laid_out_in_about_twice_its_hand_made_area():
    machine = grid_design(200, 2)
    boxes = auto_layout(machine)
    assert area(boxes) <= 2.2 * area(design_boxes(machine))
    ids = sorted(boxes)
    for i, a in enumerate(ids):
        for b in ids[i + 1:]:
            assert not overlap(boxes[a], boxes[b]), (a, b)


def test_some_siblings_are_laid_out_among_themselves_around_where_they_were():
    machine = grid_design(30, 1)
    chosen = machine.states[:6]
    cx = sum(s.x for s in chosen) / 6
    boxes = auto_layout(machine, states=chosen)
    assert set(boxes) == {s.id for s in chosen}
    assert abs(sum(b.x for b in boxes.values()) / 6 - cx) < 400
    for i, a in enumerate(chosen):
        for b in chosen[i + 1:]:
            assert not overlap(boxes[a.id], boxes[b.id])


def test_progress_is_told_each_level_and_may_cancel():
    machine = random_machine(random.Random(1), n_states=200)
    seen: list[tuple[int, int]] = []
    auto_layout(machine, progress=lambda done, total: seen.append((done, total)) or True)
    composites = sum(1 for s in machine.all_states() if s.is_composite)
    assert seen[-1] == (composites + 1, composites + 1)
    assert [d for d, _ in seen] == list(range(1, composites + 2))
    with pytest.raises(LayoutCancelled):
        auto_layout(machine, progress=lambda done, total: done < 3)


def test_a_collapsed_composite_is_laid_out_as_its_closed_box() -> None:
    box = State("Box", 0.0, 0.0, w=500.0, h=400.0, collapsed=True,
                children=[State("In1", -100.0, 20.0), State("In2", 120.0, 110.0)])
    first, last = State("First", 900.0, -600.0), State("Last", -900.0, 700.0)
    first.transitions.append(Transition("T1", "In1"))
    box.children[1].transitions.append(Transition("T2", "Last"))
    machine = Machine(name="Closed", states=[first, box, last])
    closed = auto_layout(machine, closed={"Box": Box(0.0, 0.0, 130.0, 53.0)})
    opened = auto_layout(machine)
    # the layers are as close as a closed box 53 high allows (open, it takes far more)
    assert closed["Last"].y - closed["First"].y == STATE_HEIGHT + 2 * V_GAP + 53.0
    assert opened["Last"].y - opened["First"].y > closed["Last"].y - closed["First"].y + 200
    # what it holds moved with it, as it is; the container keeps its open size
    moved = closed["Box"]
    assert (moved.w, moved.h) == (500.0, 400.0)
    assert (closed["In1"].x - moved.x, closed["In1"].y - moved.y) == (-100.0, 20.0)
    assert (closed["In2"].x - moved.x, closed["In2"].y - moved.y) == (120.0, 110.0)
