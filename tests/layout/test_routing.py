"""Routes around boxes: a clear line needs no waypoint; a line through boxes gets waypoints
whose polyline crosses none of them; the smooth curve passes every waypoint."""

from __future__ import annotations

import random

from fsc.routing import crosses, route, smooth


def polyline_crosses(points, boxes) -> bool:
    return any(crosses(a, b, box) for a, b in zip(points, points[1:], strict=False)
               for box in boxes)


def test_segment_and_box() -> None:
    box = (0.0, 0.0, 10.0, 10.0)
    assert crosses((-5, 5), (15, 5), box)
    assert not crosses((-5, -1), (15, -1), box)  # passes above
    assert not crosses((-5, 0), (15, 0), box)  # along its top side: not through it
    assert not crosses((-5, 5), (-1, 5), box)  # stops short
    assert crosses((5, 5), (20, 20), box)  # starts inside


def test_a_clear_line_is_left_straight() -> None:
    assert route((0, 0), (100, 0), [(20, 10, 40, 30)]) == []


def test_a_line_through_a_box_goes_round_it() -> None:
    box = (40.0, -20.0, 60.0, 20.0)
    points = route((0, 0), (100, 0), [box])
    assert points and not polyline_crosses([(0, 0), *points, (100, 0)], [box])


def test_random_boxes_are_avoided_where_a_way_round_exists() -> None:
    rng = random.Random(7)
    avoided = 0
    for _ in range(200):
        boxes = []
        while len(boxes) < 6:
            x, y = rng.uniform(50, 550), rng.uniform(-200, 200)
            box = (x, y, x + rng.uniform(40, 120), y + rng.uniform(30, 60))
            if not any(crosses((box[0], box[1]), (box[2], box[3]), b) for b in boxes):
                boxes.append(box)
        start, end = (0.0, rng.uniform(-50, 50)), (700.0, rng.uniform(-50, 50))
        points = route(start, end, boxes)
        if not polyline_crosses([start, *points, end], boxes):
            avoided += 1
    assert avoided >= 190  # a few tight clusters: the detour gives up, never loops


def test_the_curve_passes_through_the_waypoints() -> None:
    points = [(0.0, 0.0), (50.0, 40.0), (100.0, 0.0)]
    pieces = smooth(points)
    assert [p for _, _, p in pieces] == points[1:]
