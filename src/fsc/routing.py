"""Arrows routed around boxes: waypoints that take a line from one point to another past
the boxes in its way (Qt-free; the designer draws the polyline with rounded corners).

A route is a short way through a visibility graph: its nodes are the corners of the boxes
in a corridor along the line, each box grown by a margin, and two nodes are joined when
the segment between them keeps a clearance from every box. A* (weighted towards the goal)
walks that graph lazily, trying from each node only its nearest neighbours, all at once
with numpy; the way found is then pulled straight. Boxes inside a box the route must avoid
are not looked at. A budget of processor time bounds the searches of a whole pass; past it
(or when no way is found) a line gets a cheap detour: past the corner of the first box in
its way, each half again, which may leave boxes in the way.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Collection, Iterable, Mapping

import numpy as np

Point = tuple[float, float]
Box = tuple[float, float, float, float]
"""left, top, right, bottom."""

MARGIN = 16.0
"""How far a route's corners keep from the corner of a box it goes round."""
CLEARANCE = 10.0
"""How far a route's straight pieces keep from every box (less than the margin, so a piece
between two corners of one box is clear of it; more than a smooth curve bulges out)."""
GREED = 2.5
"""How much more than its length the rest of the way weighs in A*: above 1 finds a way
after far fewer steps; pulling it straight afterwards takes back most of the extra length."""
DETOURS = 6
"""How deep the cheap detour (when there is no time left to search) goes."""
DETOUR_REACH = 400.0
"""How far from the line the detour looks at boxes."""
MERGES = 3
"""How many touching boxes a detour takes together before it gives up."""
NEIGHBOURS = 24
"""How many of the nearest corners A* tries to reach from each corner it takes (the goal
always too); the way found is pulled straight afterwards."""
CORRIDORS = (200.0, 600.0, 1800.0)
"""How far on each side of the line boxes are looked at: the next width is tried when no
way is found in one."""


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


def _crossing(u: np.ndarray, points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """For segments from ``u`` to each of ``points`` (N x 2): which of ``boxes`` (K x 4)
    each passes through the inside of, as an N x K matrix (the slab test, all at once)."""
    d = points - u
    # a step along an axis of (almost) nothing is a tiny one: the slab parameters become
    # huge, of the sign that keeps a segment between a box's sides inside that slab
    d[np.abs(d) < 1e-12] = 1e-12
    inverse = 1.0 / d
    lows = (boxes[:, :2] - u).T  # 2 x K: left - ux, top - uy
    highs = (boxes[:, 2:] - u).T
    ix, iy = inverse[:, 0:1], inverse[:, 1:2]
    tx1, tx2, ty1, ty2 = ix * lows[0], ix * highs[0], iy * lows[1], iy * highs[1]
    enter = np.maximum(np.maximum(np.minimum(tx1, tx2), np.minimum(ty1, ty2)), 0.0)
    leave = np.minimum(np.minimum(np.maximum(tx1, tx2), np.maximum(ty1, ty2)), 1.0)
    return (leave - enter) > 1e-9


def _blocked(u: np.ndarray, points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """For segments from ``u`` to each of ``points``: whether it meets any of ``boxes``."""
    if not len(boxes) or not len(points):
        return np.zeros(len(points), dtype=bool)
    return np.asarray(_crossing(u, points, boxes).any(axis=1))


def _inside(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """N x K: which of ``boxes`` holds each of ``points`` strictly inside."""
    return ((points[:, None, 0] > boxes[None, :, 0]) & (points[:, None, 0] < boxes[None, :, 2])
            & (points[:, None, 1] > boxes[None, :, 1])
            & (points[:, None, 1] < boxes[None, :, 3]))


def _grown(by: float) -> np.ndarray:
    return np.array([-by, -by, by, by])


def _corners(boxes: np.ndarray, margin: float) -> np.ndarray:
    """The four corners of each box grown by ``margin`` (4K x 2)."""
    left, top = boxes[:, 0] - margin, boxes[:, 1] - margin
    right, bottom = boxes[:, 2] + margin, boxes[:, 3] + margin
    return np.concatenate([np.stack([left, top], axis=1), np.stack([right, top], axis=1),
                           np.stack([right, bottom], axis=1),
                           np.stack([left, bottom], axis=1)])


class Router:
    """Routes among fixed boxes (named by id): build it once, then ask for many routes.

    ``parents``: the box each box sits in (None at the top). A box inside a box the route
    must avoid is no obstacle of its own: only the outermost boxes in the way are looked
    at, far fewer than all.

    ``budget``: processor seconds from now in which routes may be searched for; after that a line
    gets the cheap detour only (which may leave boxes in its way)."""

    def __init__(self, boxes: Mapping[str, Box], parents: Mapping[str, str | None] | None = None,
                 margin: float = MARGIN, clearance: float = CLEARANCE,
                 budget: float | None = None) -> None:
        self._deadline = None if budget is None else time.process_time() + budget
        self._ids = list(boxes)
        self._slot = {box_id: k for k, box_id in enumerate(self._ids)}
        self._boxes = (np.array([boxes[i] for i in self._ids], dtype=float)
                       if self._ids else np.zeros((0, 4)))
        self._margin = margin
        self._clearance = clearance
        # each box's containers, one row per generation (-1: none); a box that sticks out
        # of its container stays an obstacle of its own
        chains: list[list[int]] = []
        for box_id in self._ids:
            chain = []
            parent = parents.get(box_id) if parents else None
            while parent is not None:
                slot = self._slot.get(parent)
                if slot is not None and self._holds(slot, self._slot[box_id]):
                    chain.append(slot)
                parent = parents.get(parent) if parents else None
            chains.append(chain)
        depth = max((len(c) for c in chains), default=0)
        self._containers = np.array([c + [-1] * (depth - len(c)) for c in chains],
                                    dtype=int).reshape(len(chains), depth).T

    def _holds(self, outer: int, inner: int) -> bool:
        o, i = self._boxes[outer], self._boxes[inner]
        return bool(o[0] <= i[0] and o[1] <= i[1] and i[2] <= o[2] and i[3] <= o[3])

    def route(self, start: Point, end: Point, exempt: Collection[str] = ()) -> list[Point]:
        """Waypoints (start and end not included) of a short way from ``start`` to ``end``
        that crosses none of the boxes but those named in ``exempt``; [] when the straight
        line is clear, or when no way round is found."""
        a, b = np.array(start, dtype=float), np.array(end, dtype=float)
        skip = np.zeros(len(self._ids), dtype=bool)
        for box_id in exempt:
            slot = self._slot.get(box_id)
            if slot is not None:
                skip[slot] = True
        exempted = skip.copy()
        for generation in self._containers:
            inside = generation >= 0
            skip[inside] |= ~exempted[generation[inside]]
        boxes = self._boxes[~skip]
        # a box the route must start or end in (an overlap in the design) is no obstacle
        boxes = boxes[~_inside(np.stack([a, b]), boxes + _grown(self._clearance)).any(axis=0)]
        in_way = _crossing(a, b[None, :], boxes)[0] if len(boxes) else np.zeros(0, bool)
        if not in_way.any():
            return []
        if self._deadline is None or time.process_time() < self._deadline:
            # the corridor first looked at is wide enough to pass the boxes in the way
            length = float(np.hypot(*(b - a))) or 1.0
            across = np.array([a[1] - b[1], b[0] - a[0]]) / length
            centres, half = (boxes[in_way, :2] + boxes[in_way, 2:]) / 2, (
                boxes[in_way, 2:] - boxes[in_way, :2]) / 2
            need = float(np.max(np.abs((centres - a) @ across) + half @ np.abs(across)))
            for grow in sorted({max(grow, need + 2 * self._margin) for grow in CORRIDORS}):
                found = self._search(a, b, boxes, grow)
                if found is not None:
                    return found
        # the time for searches is used up (or none found a way): the cheap detour, past the
        # corner of the first box in the way, then the next...
        return self._detour(a, b, self._near(a, b, boxes, DETOUR_REACH)[0], DETOURS)

    def _detour(self, a: np.ndarray, b: np.ndarray, boxes: np.ndarray, depth: int
                ) -> list[Point]:
        """A way past the corner of the first box in the way that makes the shortest way
        (boxes touching it are gone round together), each half detoured again, ``depth``
        levels deep at most; what is left in the way stays."""
        if depth <= 0 or not len(boxes):
            return []
        in_way = _crossing(a, b[None, :], boxes)[0]
        if not in_way.any():
            return []
        blocking = boxes[in_way]
        centres = (blocking[:, :2] + blocking[:, 2:]) / 2
        first = blocking[int(np.argmin(np.hypot(*(centres - a).T)))]
        m = self._margin
        clear = np.zeros((0, 2))
        for _ in range(MERGES + 1):
            corners = _corners(first[None, :], m)
            useful = (np.hypot(*(corners - a).T) > 1e-6) & (np.hypot(*(corners - b).T) > 1e-6) \
                & ~_crossing(a, corners, first[None, :])[:, 0]
            candidates = corners[useful]
            if not len(candidates):
                return []
            holding = _inside(candidates, boxes)
            clear = candidates[~holding.any(axis=1)]
            if len(clear):
                break
            best = int(np.argmin(np.hypot(*(candidates - a).T) + np.hypot(*(candidates - b).T)))
            around = boxes[holding[best]]
            first = np.concatenate([np.minimum(first[:2], around[:, :2].min(axis=0)),
                                    np.maximum(first[2:], around[:, 2:].max(axis=0))])
        if not len(clear):
            return []
        corner = clear[int(np.argmin(np.hypot(*(clear - a).T) + np.hypot(*(clear - b).T)))]
        return [*self._detour(a, corner, boxes, depth - 1),
                (float(corner[0]), float(corner[1])),
                *self._detour(corner, b, boxes, depth - 1)]

    @staticmethod
    def _near(a: np.ndarray, b: np.ndarray, boxes: np.ndarray, grow: float
              ) -> tuple[np.ndarray, Callable[[np.ndarray], np.ndarray]]:
        """The boxes that meet the corridor around a-b (a rectangle along the line, ``grow``
        wider on every side), and a test of which points lie inside it. The corridor is
        convex: a piece between two points in it stays in it, among the boxes looked at."""
        length = float(np.hypot(*(b - a)))
        along = (b - a) / length if length > 1e-9 else np.array([1.0, 0.0])
        across = np.array([-along[1], along[0]])
        centres = (boxes[:, :2] + boxes[:, 2:]) / 2 - a
        half = (boxes[:, 2:] - boxes[:, :2]) / 2
        # the separating-axis test on the corridor's two axes (boxes just beyond its corners
        # may come along: more boxes to avoid, never fewer)
        reach_along = half @ np.abs(along)
        reach_across = half @ np.abs(across)
        t, n = centres @ along, centres @ across
        mask = (t + reach_along > -grow) & (t - reach_along < length + grow) \
            & (np.abs(n) - reach_across < grow)

        def inside(points: np.ndarray) -> np.ndarray:
            rel = points - a
            pt, pn = rel @ along, rel @ across
            return (pt > -grow) & (pt < length + grow) & (np.abs(pn) < grow)

        return boxes[mask], inside

    def _search(self, a: np.ndarray, b: np.ndarray, boxes: np.ndarray, grow: float
                ) -> list[Point] | None:
        """A* from ``a`` to ``b`` over the corners of the boxes in the corridor ``grow`` on
        each side of the line; None when they leave no way."""
        c, m = self._clearance, self._margin
        boxes, in_corridor = self._near(a, b, boxes, grow)
        kept = boxes + _grown(c)
        corners = _corners(boxes, m)
        if len(corners):
            corners = corners[~_inside(corners, kept).any(axis=1) & in_corridor(corners)]
        nodes = np.concatenate([b[None, :], corners, a[None, :]])  # the goal is node 0
        start = len(nodes) - 1
        to_goal = np.hypot(nodes[:, 0] - b[0], nodes[:, 1] - b[1]) * GREED
        cost = np.full(len(nodes), np.inf)
        cost[start] = 0.0
        came = np.full(len(nodes), -1)
        done = np.zeros(len(nodes), dtype=bool)
        queue = [(float(to_goal[start]), start)]
        while queue:
            _, node = heapq.heappop(queue)
            if done[node]:
                continue
            if node == 0:
                return self._pulled(self._path(nodes, came), kept)
            done[node] = True
            here = nodes[node]
            open_ = np.flatnonzero(~done)
            reach = cost[node] + np.hypot(nodes[open_, 0] - here[0],
                                          nodes[open_, 1] - here[1])
            better = reach < cost[open_]
            open_, reach = open_[better], reach[better]
            if not len(open_):
                continue
            if len(open_) > NEIGHBOURS:
                # only the nearest corners (and the goal) are tried from here: the segments
                # to them are short, so few boxes are in their way
                nearest = np.argpartition(reach, NEIGHBOURS)[:NEIGHBOURS]
                if open_[0] == 0 and not (nearest == 0).any():
                    nearest = np.append(nearest, 0)
                open_, reach = open_[nearest], reach[nearest]
            ends = nodes[open_]
            low = np.minimum(ends.min(axis=0), here)
            high = np.maximum(ends.max(axis=0), here)
            local = kept[(kept[:, 0] < high[0]) & (kept[:, 2] > low[0])
                         & (kept[:, 1] < high[1]) & (kept[:, 3] > low[1])]
            clear = ~_blocked(here, ends, local)
            for other, total in zip(open_[clear].tolist(), reach[clear].tolist(),
                                    strict=True):
                cost[other] = total
                came[other] = node
                heapq.heappush(queue, (total + float(to_goal[other]), other))
        return None

    @staticmethod
    def _pulled(points: np.ndarray, kept: np.ndarray) -> list[Point]:
        """The waypoints of the polyline ``points`` (its ends included) left after cutting
        every corner that can be cut without meeting a box (each piece goes as far as it
        can straight)."""
        result: list[Point] = []
        i, last = 0, len(points) - 1
        while i < last:
            clear = np.flatnonzero(~_blocked(points[i], points[i + 1:], kept))
            i = i + 1 + int(clear.max()) if len(clear) else i + 1
            if i < last:
                result.append((float(points[i, 0]), float(points[i, 1])))
        return result

    @staticmethod
    def _path(nodes: np.ndarray, came: np.ndarray) -> np.ndarray:
        """The nodes from the start (the last) to the goal (node 0) A* found."""
        path = [0]
        while came[path[-1]] >= 0:
            path.append(int(came[path[-1]]))
        return nodes[path[::-1]]


def route(start: Point, end: Point, boxes: Iterable[Box], margin: float = MARGIN
          ) -> list[Point]:
    """Waypoints (start and end not included) of a short way from ``start`` to ``end``
    that crosses none of ``boxes``; [] when the straight line is clear (one route; a
    :class:`Router` serves many over the same boxes)."""
    router = Router({str(k): box for k, box in enumerate(boxes)}, margin=margin,
                    clearance=min(CLEARANCE, margin * 0.6))
    return router.route(start, end)


ROUNDING = 24.0
"""The radius of a route's rounded corners (smaller where its pieces are short)."""


def smooth(points: list[Point], radius: float = ROUNDING) -> list[tuple[Point, Point, Point]]:
    """Cubic Bezier pieces (control 1, control 2, end) of the polyline through ``points``
    with rounded corners: straight along each piece (where the router checked it keeps
    clear of the boxes), a short curve round each waypoint, cutting its corner by less
    than half of ``radius`` (towards the box it goes round, which is farther)."""
    pieces: list[tuple[Point, Point, Point]] = []
    here = points[0]

    def line_to(p: Point) -> None:
        nonlocal here
        if math.dist(here, p) > 1e-9:
            pieces.append((here, p, p))
        here = p

    for i in range(1, len(points) - 1):
        before, corner, after = points[i - 1], points[i], points[i + 1]
        into, out = math.dist(before, corner), math.dist(corner, after)
        r = min(radius, into / 2, out / 2)
        if r < 1e-6:
            line_to(corner)
            continue
        enter = (corner[0] + (before[0] - corner[0]) * r / into,
                 corner[1] + (before[1] - corner[1]) * r / into)
        leave = (corner[0] + (after[0] - corner[0]) * r / out,
                 corner[1] + (after[1] - corner[1]) * r / out)
        line_to(enter)
        # the quadratic curve enter-corner-leave, written as a cubic
        pieces.append(((enter[0] + (corner[0] - enter[0]) * 2 / 3,
                        enter[1] + (corner[1] - enter[1]) * 2 / 3),
                       (leave[0] + (corner[0] - leave[0]) * 2 / 3,
                        leave[1] + (corner[1] - leave[1]) * 2 / 3), leave))
        here = leave
    line_to(points[-1])
    return pieces
