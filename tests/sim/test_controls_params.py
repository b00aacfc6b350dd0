"""The soccer actions with parameters (SPEC section 8.2) honour them, and the engine hands the
design's arguments to them."""

from __future__ import annotations

import math

import pytest

from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc_bytes
from fsc.platform import load_profile
from fsc.sim.soccer import BoxHeadControls, Perception, Pose, fields_to_robot
from helpers.soccer import observation

SOCCER = load_profile("soccer")


ORIGIN = Pose(0.0, 0.0, 0.0)


def controls_for(ball=(3.0, 0.0), pose: Pose = ORIGIN, speed=0.0) -> BoxHeadControls:
    percept = Perception().update(observation(ball=ball, speed=speed), pose, 0.0)
    controls = BoxHeadControls()
    controls.begin_step(percept, 0.0)
    return controls


def test_parameters_and_defaults_match_the_profile():
    assert list(SOCCER.actions["WalkTo"].params) == ["x", "y", "speed"]
    assert SOCCER.actions["WalkTo"].params["speed"].default == 1.0
    assert SOCCER.actions["Shoot"].params["strength"].default == 1.0
    assert SOCCER.actions["LineUp"].params["behind"].default == 1.8
    assert SOCCER.actions["TurnTo"].params["angle"].required
    assert SOCCER.period == 0.025


@pytest.mark.parametrize(("target", "sign"), [((0.0, 5.0), 1.0), ((0.0, -5.0), -1.0)])
def test_walk_to_turns_towards_its_target_point(target, sign):
    c = controls_for()
    c.walk_to(x=target[0], y=target[1])
    assert math.copysign(1.0, c.command.turn) == sign


def test_walk_to_rolls_slower_at_a_lower_speed():
    # Rolling at 2 m/s: full speed pushes on, 30 % of it brakes.
    fast, slow = controls_for(speed=2.0), controls_for(speed=2.0)
    fast.walk_to(x=10.0, y=0.0, speed=1.0)
    slow.walk_to(x=10.0, y=0.0, speed=0.3)
    assert fast.command.forward > 0.0 > slow.command.forward


def test_walk_to_reads_the_target_in_the_pitch_frame():
    # Standing at (5, 0) facing the own goal (theta = pi): the point (0, 0) is straight ahead.
    c = controls_for(pose=Pose(5.0, 0.0, math.pi))
    c.walk_to(x=0.0, y=0.0)
    assert c.command.forward > 0.3 and abs(c.command.turn) < 0.05


def test_shoot_strength_sets_the_charge():
    hard, soft = controls_for(ball=(1.2, 0.0), speed=2.0), controls_for(ball=(1.2, 0.0),
                                                                        speed=2.0)
    hard.shoot(strength=1.0)
    soft.shoot(strength=0.3)
    assert hard.command.forward > 0.0 > soft.command.forward


@pytest.mark.parametrize("angle", [0.8, -0.8])
def test_turn_to_turns_to_the_bearing(angle):
    c = controls_for()
    c.turn_to(angle=angle)
    assert math.copysign(1.0, c.command.turn) == math.copysign(1.0, angle)


def test_line_up_keeps_the_distance_it_is_given():
    # Behind the ball already (ball ahead, goal beyond it) at 3 m: a 1.8 m line-up rolls in,
    # a 4 m one backs off; the gains are left as they were.
    near, far = controls_for(ball=(3.0, 0.0)), controls_for(ball=(3.0, 0.0))
    near.line_up(behind=1.8)
    far.line_up(behind=4.0)
    assert near.command.forward > 0.0 > far.command.forward
    assert far.gains.behind == 1.8


def test_the_percept_gives_ball_and_own_goal_on_the_pitch():
    percept = Perception().update(observation(ball=(2.0, 1.0), own_goal=(-10.0, 0.0)),
                                  Pose(3.0, 0.0, math.pi / 2), 0.0)
    assert percept.fields["ball.x"] == pytest.approx(2.0)
    assert percept.fields["ball.y"] == pytest.approx(2.0)
    assert percept.fields["own_goal.x"] == pytest.approx(3.0)
    assert percept.fields["own_goal.y"] == pytest.approx(-10.0)


def test_the_engine_hands_the_designs_arguments_to_the_controller():
    design = read_fsc_bytes(b'''<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" platform="soccer">
  <state id="S">
    <action id="Shoot"><param name="strength" expr="robot.ball.distance / 10"/></action>
  </state>
</scxml>''').machine
    controls = controls_for(ball=(4.7, 0.0))
    seen = {}
    actions = controls.actions()
    actions["Shoot"] = lambda robot, **kw: seen.update(kw)
    robot = fields_to_robot(controls._p().fields)
    engine = Engine(design, profile=SOCCER, actions=actions, robot=robot)
    record = engine.step_record()
    assert seen == {"strength": pytest.approx(0.4)}
    assert record.args == ({"strength": pytest.approx(0.4)},)
