"""Automatic layered layout of a design, nested states included (igraph's Sugiyama layering
and crossing reduction, written in C; the boxes are placed here with their real sizes).

Used by ``fsc import`` for designs without positions and by the designer's "auto layout"
command. The layout is computed bottom-up: the children of every composite state are laid out
first, which fixes the composite's size; then each level (the top level, or the children of one
composite) is laid out as layered graphs whose edges are the transitions between the subtrees
of its members. Transitions are laid out top to bottom in the direction they point. The
connected parts of a level are packed in rows (the drawing stays near a square, not one long
line of unconnected states).

:func:`auto_layout` does not touch the machine: it returns a :class:`Box` for every state
(centre in absolute scene units, as ``State.x``/``State.y``, and size). The designer applies it
through ``Machine.move_state``/``Machine.resize_state`` (outermost first: moving a composite
moves its children) so the change is one undoable step; :func:`apply_layout` writes it in
place, for readers and importers.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Iterator, Mapping
from typing import NamedTuple

import igraph

from fsc.errors import FscError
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


Progress = Callable[[int, int], bool]
"""``progress(done, total)`` after each level laid out; False cancels the layout."""


class LayoutCancelled(FscError):
    """The progress callback asked to stop: nothing was changed."""


def state_size(state: State) -> tuple[float, float]:
    """The box size the design gives a state (or the default for simple states)."""
    if state.w is not None and state.h is not None:
        return state.w, state.h
    return STATE_WIDTH, STATE_HEIGHT


def auto_layout(machine: Machine, progress: Progress | None = None,
                states: list[State] | None = None,
                closed: Mapping[str, Box] | None = None) -> dict[str, Box]:
    """A layered layout of every state: id -> :class:`Box`. The machine is not changed.

    ``states``: lay out only these siblings (and what they hold), around where they are now;
    ``progress`` is told after each level and may cancel (:class:`LayoutCancelled`);
    ``closed``: collapsed composites, each with the box it is drawn as now. Such a
    composite is laid out as that box; it and what it holds move with it, as they are
    (their boxes keep the design's sizes)."""
    boxes: dict[str, Box] = {}
    closed = closed or {}
    levels = [0, 1 + sum(1 for s in (states or machine.states) for t in _open_walk(s, closed)
                         if t.is_composite)]

    def step() -> None:
        levels[0] += 1
        if progress is not None and not progress(levels[0], levels[1]):
            raise LayoutCancelled("auto layout cancelled")

    if states is not None:
        w, h = _layout_level(states, boxes, step, closed)
        cx = sum(s.x for s in states) / len(states) if states else 0.0
        cy = sum(s.y for s in states) / len(states) if states else 0.0
        return {i: Box(b.x + cx, b.y + cy, b.w, b.h) for i, b in boxes.items()}
    w, h = _layout_level(machine.states, boxes, step, closed)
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


def _open_walk(state: State, closed: Mapping[str, Box]) -> Iterator[State]:
    """The states ``state`` holds (itself first), not looking into collapsed composites."""
    yield state
    if state.id not in closed:
        for child in state.children:
            yield from _open_walk(child, closed)


def _as_they_are(state: State, closed: Box) -> dict[str, Box]:
    """What a collapsed composite holds, and itself, where they are now relative to the
    centre of the box it is drawn as."""
    boxes = {}
    for s in state.walk():
        w, h = (s.w, s.h) if s.w is not None and s.h is not None else (
            _children_extent(s) if s.is_composite else state_size(s))
        boxes[s.id] = Box(s.x - closed.x, s.y - closed.y, w, h)
    return boxes


def _layout_level(states: list[State], boxes: dict[str, Box],
                  step: Callable[[], None], closed: Mapping[str, Box]) -> tuple[float, float]:
    """Lay out ``states`` (siblings) around (0, 0), recursively; store absolute boxes in
    ``boxes`` relative to the origin, return the bounding size. Callers shift afterwards."""
    if not states:
        return 0.0, 0.0
    sizes: dict[str, tuple[float, float]] = {}
    inner: dict[str, dict[str, Box]] = {}
    for state in states:
        if state.id in closed:
            sizes[state.id] = (closed[state.id].w, closed[state.id].h)
            inner[state.id] = _as_they_are(state, closed[state.id])
        elif state.is_composite:
            child_boxes: dict[str, Box] = {}
            w, h = _layout_level(state.children, child_boxes, step, closed)
            inner[state.id] = child_boxes
            sizes[state.id] = (w + 2 * PADDING, h + 2 * PADDING + HEADER)
        else:
            sizes[state.id] = state_size(state)

    index = {state.id: i for i, state in enumerate(states)}
    member: dict[str, int] = {}
    for state in states:
        for s in state.walk():
            member[s.id] = index[state.id]
    edges: set[tuple[int, int]] = set()
    for state in states:
        for source in state.walk():
            for t in source.transitions:
                a, b = member.get(source.id), member.get(t.target or "")
                # Self loops and transitions leaving this level do not order this level.
                if a is not None and b is not None and a != b:
                    edges.add((a, b))
    graph = igraph.Graph(n=len(states), edges=sorted(edges), directed=True)
    ids = [state.id for state in states]

    parts: list[tuple[float, float, dict[str, tuple[float, float]]]] = []
    for component in graph.connected_components(mode="weak"):
        parts.append(_layered(graph.subgraph(component), [ids[i] for i in component], sizes))
    centres = _pack(parts)
    step()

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
        if state.id in closed:
            for held_id, box in inner[state.id].items():
                boxes[held_id] = Box(box.x + x, box.y + y, box.w, box.h)
        elif state.is_composite:
            # Children were laid out around their own origin: the centre of the area below
            # the composite's title.
            dy = HEADER / 2
            for child_id, box in inner[state.id].items():
                boxes[child_id] = Box(box.x + x, box.y + y + dy, box.w, box.h)
    return max_x - min_x, max_y - min_y


def _layered(graph: igraph.Graph, ids: list[str], sizes: dict[str, tuple[float, float]]
             ) -> tuple[float, float, dict[str, tuple[float, float]]]:
    """One connected part: (width, height, centres from its top-left corner). igraph gives
    each state a layer and an order in it (cycles broken, crossings reduced); here each layer
    becomes rows of boxes of their real size in igraph's order, without overlaps."""
    if len(ids) == 1:
        w, h = sizes[ids[0]]
        return w, h, {ids[0]: (w / 2, h / 2)}
    coords = graph.layout_sugiyama(hgap=1, vgap=1).coords[:len(ids)]
    layers: dict[int, list[tuple[float, str]]] = defaultdict(list)
    for state_id, (x, layer) in zip(ids, coords, strict=True):
        layers[int(round(layer))].append((x, state_id))
    # a densely connected part has few, very wide layers: each is cut into rows of at most
    # `cap` boxes, so the drawing stays near a square
    cap = max(4, math.ceil(math.sqrt(len(ids)) * 1.5))
    rows = [[i for _, i in ordered[k:k + cap]]
            for layer in sorted(layers) for ordered in [sorted(layers[layer])]
            for k in range(0, len(ordered), cap)]
    widths = [sum(sizes[i][0] for i in row) + H_GAP * (len(row) - 1) for row in rows]
    width = max(widths)
    centres: dict[str, tuple[float, float]] = {}
    top = 0.0
    for row, row_width in zip(rows, widths, strict=True):
        height = max(sizes[i][1] for i in row)
        left = (width - row_width) / 2  # each row centred under the widest
        for state_id in row:
            w = sizes[state_id][0]
            centres[state_id] = (left + w / 2, top + height / 2)
            left += w + H_GAP
        top += height + V_GAP
    return width, top - V_GAP, centres


def _pack(parts: list[tuple[float, float, dict[str, tuple[float, float]]]]
          ) -> dict[str, tuple[float, float]]:
    """Put the connected parts of a level in rows, the tallest first, wrapping at about the
    width of a square of their total area (and never narrower than the widest part)."""
    area = sum((w + H_GAP) * (h + V_GAP) for w, h, _ in parts)
    width = max(max(w for w, _, _ in parts), area ** 0.5 * 1.3)
    centres: dict[str, tuple[float, float]] = {}
    x = y = row_h = 0.0
    for w, h, placed in sorted(parts, key=lambda p: (-p[1], -p[0], min(p[2]))):
        if x > 0 and x + w > width:
            x, y, row_h = 0.0, y + row_h + V_GAP, 0.0
        for state_id, (cx, cy) in placed.items():
            centres[state_id] = (cx + x, cy + y)
        x += w + H_GAP
        row_h = max(row_h, h)
    return centres
