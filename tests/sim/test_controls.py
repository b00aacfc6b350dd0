"""The soccer actions' controllers: which way each one drives the BoxHead's actuators."""

from __future__ import annotations

import math

import pytest

from fsc.platform import load_profile
from fsc.sim.soccer import (
    BoxHeadControls,
    Command,
    Perception,
    Pose,
    baseline_policy,
)
from helpers.soccer import observation

ORIGIN = Pose(0.0, 0.0, 0.0)


def controls_for(ball, goal=(20.0, 0.0), speed=0.0, time=0.0, pose=ORIGIN,
                 perception: Perception | None = None) -> BoxHeadControls:
    percept = (perception or Perception()).update(
        observation(ball=ball, goal=goal, speed=speed), pose, time)
    controls = BoxHeadControls()
    controls.begin_step(percept, time)
    return controls


def test_every_soccer_profile_action_has_a_controller():
    assert set(BoxHeadControls().actions()) == set(load_profile("soccer").actions)


def test_command_maps_to_dm_control_signs_and_clips():
    # The walker rolls forward on a negative roll and turns clockwise on a positive steer.
    assert Command(forward=0.5, turn=0.25, kick=-1.0).as_action() == [-0.5, -0.25, -1.0]
    assert Command(forward=3.0, turn=-2.0, kick=5.0).as_action() == [-1.0, 1.0, 1.0]


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_turn_to_ball_turns_towards_the_ball_without_rolling(side):
    c = controls_for(ball=(2.0, side * 1.0))
    c.turn_to_ball()
    assert math.copysign(1.0, c.command.turn) == side
    assert c.command.forward == pytest.approx(0.0)


def test_go_to_pose_rolls_forward_to_a_ball_ahead_and_brakes_at_it():
    far = controls_for(ball=(8.0, 0.0))
    far.go_to_pose()
    assert far.command.forward > 0.5
    there = controls_for(ball=(0.75, 0.0), speed=2.0)
    there.go_to_pose()
    assert there.command.forward < 0.0  # moving at 2 m/s when touching it: brake


def test_go_to_pose_does_not_roll_away_from_a_ball_behind():
    c = controls_for(ball=(-5.0, 0.1))
    c.go_to_pose()
    assert c.command.forward <= 0.0 + 1e-9
    assert abs(c.command.turn) > 0.5


def test_kick_charges_straight_at_the_ball():
    c = controls_for(ball=(1.2, 0.0))
    c.kick()
    assert c.command.forward > 0.5
    assert abs(c.command.turn) < 0.05


def test_align_from_the_goal_side_goes_round_not_through_the_ball():
    # Ball 2 m ahead, goal behind the robot: the spot behind the ball is on the far side.
    c = controls_for(ball=(2.0, 0.0), goal=(-20.0, 0.0))
    c.align_to_goal()
    assert abs(c.command.turn) > 0.3  # heads off to a side


def test_align_behind_the_ball_faces_it_and_keeps_its_distance():
    gains = BoxHeadControls().gains
    c = controls_for(ball=(gains.behind, 0.0), goal=(30.0, 0.0))
    c.align_to_goal()
    assert abs(c.command.forward) < 0.05
    assert abs(c.command.turn) < 0.05


def test_search_keeps_its_turning_direction_then_goes_to_a_lookout():
    perception = Perception()
    c = BoxHeadControls()
    turns = []
    for step in range(200):  # 5 s, the ball never in view (behind, 40 m away)
        t = step * 0.025
        c.begin_step(perception.update(observation(ball=(-40.0, 1.0)), Pose(6, 0, math.pi), t), t)
        c.search_object()
        turns.append((t, c.command.turn, c.command.forward))
    first = [turn for t, turn, _ in turns if t < c.gains.search_turn_time - 0.1]
    assert all(turn > 0 for turn in first)  # one way round, no dithering
    late = [fwd for t, _, fwd in turns if t > c.gains.search_turn_time + 0.2]
    assert late and max(late) > 0.1  # then it rolls on to look elsewhere


def test_baseline_opponent_searches_until_it_sees_the_ball_then_goes_for_it():
    blind = controls_for(ball=(-10.0, 0.0), time=5.0)
    baseline_policy(blind)
    assert blind.command.forward == pytest.approx(0.0, abs=1e-6)
    assert abs(blind.command.turn) > 0.1
    sees = controls_for(ball=(10.0, 0.0), time=5.0)
    baseline_policy(sees)
    assert sees.command.forward > 0.5


def test_turn_head_sweeps_both_ways_on_the_spot():
    perception = Perception()
    c = BoxHeadControls()
    turns = []
    for step in range(160):  # 4 s: several half sweeps
        t = step * 0.025
        c.begin_step(perception.update(observation(ball=(-9.0, 0.0)), ORIGIN, t), t)
        c.turn_head()
        assert c.command.forward == pytest.approx(0.0)
        turns.append(c.command.turn)
    assert max(turns) > 0.3 and min(turns) < -0.3


def test_look_at_ball_turns_only_and_combines_with_a_walk():
    c = controls_for(ball=(6.0, 1.5))
    c.go_to_pose()
    forward = c.command.forward
    c.command.turn = 0.0
    c.look_at_ball()  # a second action in the same state: keeps the roll, sets the turn
    assert c.command.forward == forward > 0.0
    assert c.command.turn > 0.0


def test_stand_brakes_and_stops_spinning():
    perception = Perception()
    c = BoxHeadControls()
    c.begin_step(perception.update(observation(gyro_z=2.0, speed=1.5), ORIGIN, 0.0), 0.0)
    c.stand()
    assert c.command.forward < 0.0 and c.command.turn < 0.0
