"""Arrows routed around boxes: waypoints that take a line from one point to another past
the boxes in its way (Qt-free; the designer draws a smooth curve through them).

The route is found by detours: when the straight segment crosses a box, it goes by the
corner of that box (grown by a margin) that makes the shortest way and is itself reachable
without crossing the box; each half is routed again, a few levels deep at most. That is
cheap (boxes come from a spatial index, only those near the segment are looked at) and good
enough for the layered drawings auto layout makes; it is no general shortest-path router.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

Point = tuple[float, float]
Box = tuple[float, float, float, float]
"""left, top, right, bottom."""

MARGIN = 16.0
"""How far a route keeps from the corner of a box it goes round."""
MAX_DEPTH = 6
MERGES = 3
"""How many touching boxes a detour takes together before it gives up."""


def crosses(a: Point, b: Point, box: Box) -> bool:
    """Whether the segment a-b passes through the inside of ``box`` (Liang-Barsky)."""
    left, top, right, bottom = box
    dx, dy = b[0] - a[0], b[1] - a[1]
    t0, t1 = 0.0, 1.0
    for p, q in ((-dx, a[0] - left), (dx, right - a[0]), (-dy, a[1] - top),
                 (dy, bottom - a[1])):
        if abs(p) < 1e-12:
            if q <= 0:
                return False  # parallel to this side and outside it (or on it)
            continue
        r = q / p
        if p < 0:
            t0 = max(t0, r)
        else:
            t1 = min(t1, r)
        if t0 >= t1:
            return False
    return t1 - t0 > 1e-9


def _inside(point: Point, box: Box) -> bool:
    return box[0] < point[0] < box[2] and box[1] < point[1] < box[3]


def _distance(a: Point, b: Point) -> float:
    return math.hypot(b[0] - a[0], b[1] - a[1])


def route(start: Point, end: Point, boxes: Iterable[Box] | Callable[[Point, Point], list[Box]],
          margin: float = MARGIN, depth: int = MAX_DEPTH) -> list[Point]:
    """Waypoints (start and end not included) of a way from ``start`` to ``end`` that
    crosses none of ``boxes`` where it can; [] when the straight line is clear.

    ``boxes``: the obstacles, or a function giving those near a segment (a spatial index)."""
    near = boxes if callable(boxes) else _fixed(list(boxes))
    return _route(start, end, near, margin, depth)


def _fixed(boxes: list[Box]) -> Callable[[Point, Point], list[Box]]:
    return lambda a, b: boxes


def _route(a: Point, b: Point, near: Callable[[Point, Point], list[Box]], margin: float,
           depth: int) -> list[Point]:
    if depth <= 0:
        return []
    obstacles = near(a, b)
    blocking = [box for box in obstacles if crosses(a, b, box)]
    if not blocking:
        return []
    # the box met first along the way; boxes that touch it (a corner of one inside another)
    # are gone round together, as one
    first = min(blocking, key=lambda box: _distance(a, ((box[0] + box[2]) / 2,
                                                        (box[1] + box[3]) / 2)))
    for _ in range(MERGES + 1):
        left, top, right, bottom = first
        corners = [(left - margin, top - margin), (right + margin, top - margin),
                   (right + margin, bottom + margin), (left - margin, bottom + margin)]
        candidates = [c for c in corners
                      if _distance(a, c) > 1e-6 and _distance(c, b) > 1e-6
                      and not crosses(a, c, first)]
        clear = [c for c in candidates if not any(_inside(c, box) for box in obstacles)]
        if clear or not candidates:
            break
        corner = min(candidates, key=lambda c: _distance(a, c) + _distance(c, b))
        around = [box for box in obstacles if _inside(corner, box)]
        first = (min(left, *(box[0] for box in around)), min(top, *(box[1] for box in around)),
                 max(right, *(box[2] for box in around)),
                 max(bottom, *(box[3] for box in around)))
    if not clear:
        return []
    corner = min(clear, key=lambda c: _distance(a, c) + _distance(c, b))
    return [*_route(a, corner, near, margin, depth - 1), corner,
            *_route(corner, b, near, margin, depth - 1)]


def smooth(points: list[Point]) -> list[tuple[Point, Point, Point]]:
    """Cubic Bezier pieces (control 1, control 2, end) through ``points`` (Catmull-Rom):
    a curve that passes every waypoint without kinks."""
    pieces = []
    for i in range(len(points) - 1):
        p0 = points[i - 1] if i > 0 else points[i]
        p1, p2 = points[i], points[i + 1]
        p3 = points[i + 2] if i + 2 < len(points) else p2
        c1 = (p1[0] + (p2[0] - p0[0]) / 6, p1[1] + (p2[1] - p0[1]) / 6)
        c2 = (p2[0] - (p3[0] - p1[0]) / 6, p2[1] - (p3[1] - p1[1]) / 6)
        pieces.append((c1, c2, p2))
    return pieces
