"""What SPEC section 8 costs per engine step: a design using time in state and action
parameters, the same design without them, and each written by hand.

Run: ``.venv/bin/python bench/behaviour.py [--quick]``

The design (a small striker): Search turns its head by a parameter until the ball has been seen
for 50 ms (``state.time``) and gives up after 2 s (a self loop that restarts its clock);
Approach walks to the ball (``WalkTo(x, y, speed)``) and goes back to Search when the ball has
been lost for more than 10 steps (``state.steps``); Kick shoots with a strength computed from
the goal distance for 4 steps. The version *without* section 8 has the same states, actions and
transitions, but its timeouts are robot fields the host would have to compute (``robot.t50``,
...) and its actions take no parameters. The hand-written versions are what a programmer writes
for each: an int state, an entry step and entry time kept by hand, the parameters computed just
before each call. Every contestant runs the same inputs and must give the same states as the
engine (checked before timing). Figures are the best of several repeats, loop included.
"""

from __future__ import annotations

import argparse
import random
import sys
import types

from timing import best

from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc_bytes

HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n<scxml xmlns="http://www.w3.org/2005/07/scxml"'
        ' version="1.0" name="Bench">\n')

TIMED = HEAD + """
<state id="Search">
  <transition id="SeenT" cond="robot.ballknown &amp;&amp; state.time &gt;= 0.05" target="Approach"/>
  <transition id="GiveUpT" cond="state.time &gt;= 2.0" target="Search"/>
  <action id="Look"><param name="angle" expr="robot.ball.angle * 0.5"/></action>
</state>
<state id="Approach">
  <transition id="CloseT" cond="robot.ball.distance &lt; 0.3" target="Kick"/>
  <transition id="LostT" cond="!robot.ballknown &amp;&amp; state.steps &gt; 10" target="Search"/>
  <action id="WalkTo"><param name="x" expr="robot.ball.x"/><param name="y" expr="robot.ball.y"/>
    <param name="speed" expr="0.8"/></action>
</state>
<state id="Kick">
  <transition id="DoneT" cond="state.steps &gt;= 4" target="Search"/>
  <action id="Shoot"><param name="strength" expr="min(1.0, robot.goal.distance / 10)"/>
  </action>
</state>
</scxml>
"""

PLAIN = HEAD + """
<state id="Search">
  <transition id="SeenT" cond="robot.ballknown &amp;&amp; robot.t50" target="Approach"/>
  <transition id="GiveUpT" cond="robot.t2000" target="Search"/>
  <action id="Look"/>
</state>
<state id="Approach">
  <transition id="CloseT" cond="robot.ball.distance &lt; 0.3" target="Kick"/>
  <transition id="LostT" cond="!robot.ballknown &amp;&amp; robot.lost10" target="Search"/>
  <action id="WalkTo"/>
</state>
<state id="Kick">
  <transition id="DoneT" cond="robot.kicked4" target="Search"/>
  <action id="Shoot"/>
</state>
</scxml>
"""


def look(robot, angle=0.0):
    return None


def walk_to(robot, x=0.0, y=0.0, speed=1.0):
    return None


def shoot(robot, strength=1.0):
    return None


def plain_action(robot):
    return None


TIMED_ACTIONS = {"Look": look, "WalkTo": walk_to, "Shoot": shoot}
PLAIN_ACTIONS = {"Look": plain_action, "WalkTo": plain_action, "Shoot": plain_action}


def hand_timed(robot, period: float = 0.01):
    """The timed design by hand: entry step and time per state, parameters before each call."""
    ball = robot.ball
    goal = robot.goal
    s = 0
    k = 0
    entry_step = 0
    entry_time = 0.0
    entered = True

    def step():
        nonlocal s, k, entry_step, entry_time, entered
        now = k * period
        if entered:
            entry_step, entry_time, entered = k, now, False
        k += 1
        if s == 0:
            look(robot, angle=ball.angle * 0.5)
            if robot.ballknown and now - entry_time >= 0.05:
                s, entered = 1, True
            elif now - entry_time >= 2.0:
                entered = True
        elif s == 1:
            walk_to(robot, x=ball.x, y=ball.y, speed=0.8)
            if ball.distance < 0.3:
                s, entered = 2, True
            elif not robot.ballknown and k - 1 - entry_step > 10:
                s, entered = 0, True
        else:
            shoot(robot, strength=min(1.0, goal.distance / 10))
            if k - 1 - entry_step >= 4:
                s, entered = 0, True
        return s

    return step


def hand_plain(robot):
    ball = robot.ball
    s = 0

    def step():
        nonlocal s
        if s == 0:
            plain_action(robot)
            if robot.ballknown and robot.t50:
                s = 1
        elif s == 1:
            plain_action(robot)
            if ball.distance < 0.3:
                s = 2
            elif not robot.ballknown and robot.lost10:
                s = 0
        else:
            plain_action(robot)
            if robot.kicked4:
                s = 0
        return s

    return step


def make_robot():
    return types.SimpleNamespace(
        ballknown=False, t50=False, t2000=False, lost10=False, kicked4=False,
        ball=types.SimpleNamespace(angle=0.1, distance=5.0, x=1.0, y=0.5),
        goal=types.SimpleNamespace(distance=8.0))


def inputs(n: int, seed: int = 1) -> list[tuple[bool, float, bool]]:
    rng = random.Random(seed)
    rows = []
    for _ in range(n):
        rows.append((rng.random() < 0.7, rng.choice([0.1, 0.2, 2.0, 5.0]), rng.random() < 0.5))
    return rows


def feed(robot, row) -> None:
    robot.ballknown, robot.ball.distance, flag = row
    robot.t50 = robot.t2000 = robot.lost10 = robot.kicked4 = flag


STATES = ("Search", "Approach", "Kick")


def run_states(step_fn, robot, rows, names) -> list[str]:
    out = []
    for row in rows:
        feed(robot, row)
        out.append(names(step_fn()))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    steps = 20_000 if args.quick else 200_000
    repeat = 3 if args.quick else 7
    rows = inputs(steps)

    contestants = {}
    for label, text, actions in (("engine, with time + parameters", TIMED, TIMED_ACTIONS),
                                 ("engine, without (plain step)", PLAIN, PLAIN_ACTIONS)):
        robot = make_robot()
        engine = Engine(read_fsc_bytes(text.encode()).machine, actions=actions, robot=robot)
        contestants[label] = (engine, robot)

    # The same states first: the engine (timed) against its hand-written twin, and so on.
    check = rows[:5000]
    for label, hand in (("engine, with time + parameters", hand_timed),
                        ("engine, without (plain step)", hand_plain)):
        engine, robot = contestants[label]

        def engine_step(engine=engine):
            engine.step()
            return engine.active_state

        want = run_states(engine_step, robot, check, lambda s: s)
        hand_robot = make_robot()
        got = run_states(hand(hand_robot), hand_robot, check, lambda s: STATES[s])
        assert want == got, f"{label}: the hand-written step gives other states"
        engine.reset()

    def loop_of(step_fn, robot):
        ball = robot.ball

        def loop():
            for known, distance, flag in rows:
                robot.ballknown = known
                ball.distance = distance
                robot.t50 = robot.t2000 = robot.lost10 = robot.kicked4 = flag
                step_fn()
        return loop

    figures = {}
    empty_robot = make_robot()
    figures["loop alone"] = best(repeat, loop_of(lambda: None, empty_robot))[0]
    for label, (engine, robot) in contestants.items():
        engine.reset()
        figures[label] = best(repeat, loop_of(engine.step, robot))[0]
    for label, hand in (("hand-written, with time + parameters", hand_timed),
                        ("hand-written, without", hand_plain)):
        robot = make_robot()
        figures[label] = best(repeat, loop_of(hand(robot), robot))[0]

    ns = {k: v / steps * 1e9 for k, v in figures.items()}
    print(f"{steps} steps, best of {repeat}; ns per step (the input loop included)")
    for label, value in ns.items():
        print(f"  {label:40s} {value:7.0f} ns")
    timed, plain = ns["engine, with time + parameters"], ns["engine, without (plain step)"]
    hand_t, hand_p = ns["hand-written, with time + parameters"], ns["hand-written, without"]
    print(f"engine with / hand-written with:    {timed / hand_t:.2f}x")
    print(f"engine without / hand-written without: {plain / hand_p:.2f}x")
    print(f"section 8 costs the engine {timed - plain:+.0f} ns/step, "
          f"hand-written code {hand_t - hand_p:+.0f} ns/step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
