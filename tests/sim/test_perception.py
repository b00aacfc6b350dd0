"""The soccer adapter's field mapping on hand-made observations (no simulator needed)."""

from __future__ import annotations

import math

import pytest

from fsc.sim.soccer import (
    CONTACT_DISTANCE,
    FOV_HALF_ANGLE,
    VIEW_RANGE,
    Perception,
    Pose,
    fields_to_robot,
    pose_of,
    wrap_angle,
)
from helpers.soccer import observation

ORIGIN = Pose(0.0, 0.0, 0.0)


def test_ball_ahead_left_is_known_with_gap_distance_and_bearing():
    p = Perception().update(observation(ball=(3.0, 4.0)), ORIGIN, time=1.0)
    f = p.fields
    assert f["ballknown"] is False  # 53 degrees left: outside the 40-degree half view
    p = Perception().update(observation(ball=(4.0, 3.0)), ORIGIN, time=1.0)
    f = p.fields
    assert f["ballknown"] is True
    assert f["ball.distance"] == pytest.approx(5.0 - CONTACT_DISTANCE)
    assert f["ball.angle"] == pytest.approx(math.atan2(3.0, 4.0))
    assert f["ball.lastseen"] == 0.0


def test_ball_touching_has_distance_zero_and_right_is_negative_angle():
    f = Perception().update(observation(ball=(0.6, -0.3)), ORIGIN, 0.0).fields
    assert f["ballknown"] is True
    assert f["ball.distance"] == 0.0  # centres 0.67 m apart: wheel and ball touch
    assert f["ball.angle"] == pytest.approx(-math.atan2(0.3, 0.6))


@pytest.mark.parametrize(
    "ball, known",
    [
        ((VIEW_RANGE - 0.01, 0.0), True),
        ((VIEW_RANGE + 0.01, 0.0), False),  # too far
        ((5 * math.cos(FOV_HALF_ANGLE - 0.01), 5 * math.sin(FOV_HALF_ANGLE - 0.01)), True),
        ((5 * math.cos(FOV_HALF_ANGLE + 0.01), -5 * math.sin(FOV_HALF_ANGLE + 0.01)), False),
        ((-2.0, 0.0), False),  # behind
    ],
)
def test_ballknown_is_field_of_view_and_range(ball, known):
    assert Perception().update(observation(ball=ball), ORIGIN, 0.0).fields["ballknown"] is known


def test_goal_fields_from_opponent_goal_observation():
    f = Perception().update(observation(goal=(-6.0, 8.0)), ORIGIN, 0.0).fields
    assert f["goal.distance"] == pytest.approx(10.0)
    assert f["goal.angle"] == pytest.approx(math.atan2(8.0, -6.0))


def test_fallen_when_tilted_past_sixty_degrees():
    tilt = math.radians(70)
    fallen = observation(up=(math.sin(tilt), 0.0, math.cos(tilt)))
    assert Perception().update(fallen, ORIGIN, 0.0).fields["fallen"] is True
    assert Perception().update(observation(), ORIGIN, 0.0).fields["fallen"] is False


def test_pose_fields_are_the_pose_given():
    f = Perception().update(observation(), Pose(1.5, -2.0, 0.25), 0.0).fields
    assert (f["pose.x"], f["pose.y"], f["pose.theta"]) == (1.5, -2.0, 0.25)


def test_lost_ball_is_remembered_where_last_seen_and_lastseen_counts_seconds():
    perception = Perception()
    perception.update(observation(ball=(4.0, 0.0)), ORIGIN, time=2.0)
    # The robot turned 90 degrees left on the spot: the ball (still at world (4, 0)) is now on
    # its right, out of view; the sensor reports where it really is, the estimate follows.
    turned = Pose(0.0, 0.0, math.pi / 2)
    later = perception.update(observation(ball=(0.0, -4.0)), turned, time=3.5)
    assert later.fields["ballknown"] is False
    assert later.fields["ball.lastseen"] == pytest.approx(1.5)
    assert later.fields["ball.angle"] == pytest.approx(-math.pi / 2)
    assert later.fields["ball.distance"] == pytest.approx(4.0 - CONTACT_DISTANCE)


def test_remembered_ball_not_found_where_expected_is_forgotten():
    perception = Perception()
    perception.update(observation(ball=(4.0, 0.0)), ORIGIN, time=0.0)
    # Looking at the spot again, but the ball is now far behind (it was kicked away).
    gone = perception.update(observation(ball=(-25.0, 0.0)), ORIGIN, time=1.0)
    assert gone.fields["ballknown"] is False
    nothing = perception.update(observation(ball=(-25.0, 0.0)), ORIGIN, time=2.0)
    assert nothing.fields["ball.distance"] > 20.0  # no estimate any more: not "close enough"
    assert nothing.fields["ball.lastseen"] == pytest.approx(2.0)


def test_never_seen_ball_is_far_and_long_ago():
    f = Perception().update(observation(ball=(-3.0, 0.0)), ORIGIN, 0.0).fields
    assert f["ballknown"] is False
    assert f["ball.distance"] >= VIEW_RANGE - CONTACT_DISTANCE
    assert f["ball.lastseen"] > 1000


def test_fields_become_nested_attributes_updated_in_place():
    robot = fields_to_robot({"ballknown": True, "ball.distance": 1.0})
    fields_to_robot({"ball.distance": 2.0, "ball.angle": 0.5}, robot)
    assert robot.ballknown is True
    assert robot.ball.distance == 2.0 and robot.ball.angle == 0.5


def test_pose_frames_round_trip_and_away_team_is_turned():
    pose = Pose(3.0, -1.0, 0.7)
    assert pose.to_ego(*pose.to_world(2.0, 0.5)) == pytest.approx((2.0, 0.5))
    # Root body at world (5, 2) facing world +y; rotation matrix rows.
    xmat = [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    home = pose_of([5.0, 2.0, 1.0], xmat, flip=False)
    away = pose_of([5.0, 2.0, 1.0], xmat, flip=True)
    assert (home.x, home.y, home.theta) == pytest.approx((5.0, 2.0, math.pi / 2))
    assert (away.x, away.y, away.theta) == pytest.approx((-5.0, -2.0, -math.pi / 2))


def test_wrap_angle():
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(0.3) == pytest.approx(0.3)
