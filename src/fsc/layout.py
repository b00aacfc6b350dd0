"""Automatic layered layout of a design, nested states included (grandalf's Sugiyama layout).

Used by ``fsc import`` for designs without positions and by the designer's "auto layout"
command. The layout is computed bottom-up: the children of every composite state are laid out
first, which fixes the composite's size; then each level (the top level, or the children of one
composite) is laid out as one layered graph whose edges are the transitions between the
subtrees of its members. Transitions are laid out top to bottom in the direction they point.

:func:`auto_layout` does not touch the machine: it returns a :class:`Box` for every state
(centre in absolute scene units, as ``State.x``/``State.y``, and size). The designer applies it
through ``Machine.move_state``/``Machine.resize_state`` (outermost first: moving a composite
moves its children) so the change is one undoable step; :func:`apply_layout` writes it in
place, for readers and importers.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType
from typing import NamedTuple

from grandalf.graphs import Edge, Graph, Vertex
from grandalf.layouts import SugiyamaLayout

from fsc.model import Machine, State

STATE_WIDTH = 140.0
STATE_HEIGHT = 70.0
"""Default size of a simple state's box (scene units)."""
PADDING = 30.0
"""Space between a composite's border and its children."""
HEADER = 30.0
"""Room for a composite state's title above its children."""
H_GAP = 60.0
V_GAP = 70.0
"""Gaps between neighbouring boxes of one layer and between layers."""
MARGIN = 40.0
"""Distance of the drawing from the scene origin."""


class Box(NamedTuple):
    x: float
    y: float
    """Centre, absolute scene units."""
    w: float
    h: float


class _View:
    """What grandalf needs of a vertex: its size, and it stores the centre in ``xy``."""

    def __init__(self, w: float, h: float) -> None:
        self.w = w
        self.h = h
        self.xy = (0.0, 0.0)


def state_size(state: State) -> tuple[float, float]:
    """The box size the design gives a state (or the default for simple states)."""
    if state.w is not None and state.h is not None:
        return state.w, state.h
    return STATE_WIDTH, STATE_HEIGHT


def auto_layout(machine: Machine) -> dict[str, Box]:
    """A layered layout of every state: id -> :class:`Box`. The machine is not changed."""
    boxes: dict[str, Box] = {}
    w, h = _layout_level(machine.states, boxes)
    # The level is centred on the origin; move it so the drawing starts at (MARGIN, MARGIN).
    dx, dy = MARGIN + w / 2, MARGIN + h / 2
    return {i: Box(b.x + dx, b.y + dy, b.w, b.h) for i, b in boxes.items()}


def has_positions(machine: Machine) -> bool:
    """False when every state sits at the origin (a design that was never laid out)."""
    return any(s.x or s.y for s in machine.all_states())


def design_boxes(machine: Machine) -> dict[str, Box]:
    """The box of every state as the design places it (auto layout when it has none)."""
    if not has_positions(machine):
        return auto_layout(machine)
    boxes = {}
    for state in machine.all_states():
        if state.is_composite and (state.w is None or state.h is None):
            w, h = _children_extent(state)
        else:
            w, h = state_size(state)
        boxes[state.id] = Box(state.x, state.y, w, h)
    return boxes


def _children_extent(state: State) -> tuple[float, float]:
    """A composite without a size: big enough for its children around its centre."""
    w, h = state_size(state)
    for child in state.children:
        cw, ch = state_size(child) if not child.is_composite else _children_extent(child)
        w = max(w, 2 * abs(child.x - state.x) + cw + 40)
        h = max(h, 2 * abs(child.y - state.y) + ch + 60)
    return w, h


def apply_layout(machine: Machine, layout: dict[str, Box]) -> None:
    """Write a layout into the machine in place (composites also get ``w``/``h``)."""
    for state in machine.all_states():
        box = layout.get(state.id)
        if box is None:
            continue
        state.x, state.y = box.x, box.y
        if state.is_composite:
            state.w, state.h = box.w, box.h


def _layout_level(states: list[State], boxes: dict[str, Box]) -> tuple[float, float]:
    """Lay out ``states`` (siblings) around (0, 0), recursively; store absolute boxes in
    ``boxes`` relative to the origin, return the bounding size. Callers shift afterwards."""
    if not states:
        return 0.0, 0.0
    sizes: dict[str, tuple[float, float]] = {}
    inner: dict[str, dict[str, Box]] = {}
    for state in states:
        if state.is_composite:
            child_boxes: dict[str, Box] = {}
            w, h = _layout_level(state.children, child_boxes)
            inner[state.id] = child_boxes
            sizes[state.id] = (w + 2 * PADDING, h + 2 * PADDING + HEADER)
        else:
            sizes[state.id] = state_size(state)

    member = {}
    for state in states:
        for s in state.walk():
            member[s.id] = state.id
    vertices = {state.id: Vertex(state.id) for state in states}
    for state in states:
        vertices[state.id].view = _View(*sizes[state.id])
    edges: list[Edge] = []
    seen: set[tuple[str, str]] = set()
    for state in states:
        for source in state.walk():
            for t in source.transitions:
                a, b = member.get(source.id), member.get(t.target or "")
                # Self loops and transitions leaving this level do not order this level.
                if a is None or b is None or a == b or (a, b) in seen:
                    continue
                seen.add((a, b))
                edges.append(Edge(vertices[a], vertices[b]))
    graph = Graph(list(vertices.values()), edges)

    centres: dict[str, tuple[float, float]] = {}
    left = 0.0
    for component in graph.C:
        layout = SugiyamaLayout(component)
        layout.xspace = H_GAP
        layout.yspace = V_GAP
        with _recursion_room(len(component.sV)):
            layout.init_all()
            layout.draw()
        placed = {v.data: v.view.xy for v in component.sV}
        min_x = min(x - sizes[i][0] / 2 for i, (x, _) in placed.items())
        max_x = max(x + sizes[i][0] / 2 for i, (x, _) in placed.items())
        min_y = min(y - sizes[i][1] / 2 for i, (_, y) in placed.items())
        for i, (x, y) in placed.items():
            centres[i] = (x - min_x + left, y - min_y)
        left += max_x - min_x + H_GAP

    # Centre the level's bounding box on the origin, then place the children inside.
    min_x = min(centres[i][0] - sizes[i][0] / 2 for i in centres)
    max_x = max(centres[i][0] + sizes[i][0] / 2 for i in centres)
    min_y = min(centres[i][1] - sizes[i][1] / 2 for i in centres)
    max_y = max(centres[i][1] + sizes[i][1] / 2 for i in centres)
    cx, cy = (min_x + max_x) / 2, (min_y + max_y) / 2
    for state in states:
        x, y = centres[state.id][0] - cx, centres[state.id][1] - cy
        w, h = sizes[state.id]
        boxes[state.id] = Box(x, y, w, h)
        if state.is_composite:
            # Children were laid out around their own origin: the centre of the area below
            # the composite's title.
            dy = HEADER / 2
            for child_id, box in inner[state.id].items():
                boxes[child_id] = Box(box.x + x, box.y + y + dy, box.w, box.h)
    return max_x - min_x, max_y - min_y


@contextmanager
def _recursion_room(depth: int) -> Iterator[None]:
    """Room on the stack for grandalf's recursive walks, which go as deep as a component is
    long. grandalf raises the limit to the graph's size only, forgetting the frames already on
    the stack (the designer's, pytest's), so a cycle of ~1,100 states hit RecursionError."""
    limit = sys.getrecursionlimit()
    frames = 0
    frame: FrameType | None = sys._getframe()
    while frame is not None:
        frames, frame = frames + 1, frame.f_back
    needed = frames + 2 * depth + 200
    if needed > limit:
        sys.setrecursionlimit(needed)
    try:
        yield
    finally:
        sys.setrecursionlimit(limit)
