"""Routes around boxes: a clear line needs no waypoint; a line through boxes gets waypoints
whose polyline crosses none of them, dense rows of boxes included; boxes exempt (an arrow's
ends and containers) may be crossed; the drawn curve follows the polyline, corners rounded."""

from __future__ import annotations

import random

from fsc.routing import ROUNDING, Router, crosses, route, smooth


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
    assert avoided == 200


def test_a_line_through_a_dense_grid_finds_a_clear_way() -> None:
    # rows of boxes with narrow gaps, no corner of the first box in the way clears the rest
    boxes = [(x, y, x + 120.0, y + 60.0) for x in range(0, 1200, 150)
             for y in range(0, 900, 90)]
    start, end = (575.0, -200.0), (610.0, 1100.0)
    points = route(start, end, boxes)
    assert points and not polyline_crosses([start, *points, end], boxes)


def test_boxes_named_exempt_and_what_sits_in_them_may_be_crossed() -> None:
    boxes = {"Outer": (0.0, 0.0, 400.0, 400.0), "Inner": (150.0, 150.0, 250.0, 250.0),
             "Other": (500.0, 150.0, 600.0, 250.0)}
    router = Router(boxes, {"Inner": "Outer", "Outer": None, "Other": None})
    # from the inner box out through its container: nothing in the way
    assert router.route((200, 200), (450, 200), exempt={"Inner", "Outer"}) == []
    # the container is in the way (its child is no obstacle of its own), then the other box
    points = router.route((-100, 200), (700, 200), exempt=set())
    assert points and not polyline_crosses([(-100, 200), *points, (700, 200)],
                                           [boxes["Outer"], boxes["Other"]])


def test_the_curve_runs_along_the_polyline_and_rounds_its_corners() -> None:
    points = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0)]
    pieces = smooth(points)
    assert pieces[-1][2] == points[-1]
    # straight along the first piece, then a quarter round the corner, then straight down
    line, corner, down = pieces
    assert line == ((0.0, 0.0), (100.0 - ROUNDING, 0.0), (100.0 - ROUNDING, 0.0))
    assert corner[2] == (100.0, ROUNDING) and down[2] == (100.0, 100.0)
    # the corner is cut, by a little more than a third of the radius at a right angle
    mid_x = (line[2][0] + 3 * corner[0][0] + 3 * corner[1][0] + corner[2][0]) / 8
    mid_y = (line[2][1] + 3 * corner[0][1] + 3 * corner[1][1] + corner[2][1]) / 8
    cut = ((100 - mid_x) ** 2 + mid_y ** 2) ** 0.5
    assert ROUNDING / 3 < cut < ROUNDING / 2
