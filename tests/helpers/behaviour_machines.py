"""Random designs that use SPEC section 8, for the differential tests of every back end.

:func:`behaviour_case` builds, from a ``random.Random``, a valid design of
:func:`helpers.machines.random_machine`'s shape whose conditions read ``state.time`` and
``state.steps`` against thresholds on or right beside a multiple of the period (``state.time
>= 0.08`` with period 0.01: ``now(k) - now(e)`` in doubles is 0.08 for some k and e and
0.07999999999999999 for others, so every back end must compute exactly SPEC 8.1's
arithmetic), whose actions take typed parameters (given or left at their defaults, expressions
over the robot and the state's clock), in either step order, with inputs that give ``"@time"``
or leave ``now(k) = k * period``. The same seed gives the same case.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from fsc.model import ACT_DECIDE, DECIDE_ACT, Action, Machine, Param
from fsc.platform.profile import Profile, parse_profile
from helpers.machines import random_machine

PERIODS = (0.01, 0.025, 0.1, 0.05, 0.3)
"""0.01 and 0.1 are not binary fractions: k * period rounds, differently for each k."""

PROFILE = """
name = "behaviour"
description = "Random section 8 designs: typed action parameters with defaults"
period = {period!r}

[robot]
b0 = "bool"
b1 = "bool"
i0 = "int"
f0 = "float"

[actions]
SearchObject = "Look around"
Wait = "Stand still"

[actions.GoToPose]
description = "Walk to a pose"
[actions.GoToPose.params]
x = {{ type = "float" }}
y = {{ type = "float", default = 0.0 }}
speed = {{ type = "float", default = 0.5 }}

[actions.Kick]
description = "Kick"
params = {{ power = {{ type = "int", default = 3 }}, far = {{ type = "bool", default = false }} }}

[actions.TurnHead]
description = "Turn the head"
params = {{ angle = {{ type = "float" }} }}
"""

PARAMS = {"GoToPose": {"x": "float", "y": "float", "speed": "float"},
          "Kick": {"power": "int", "far": "bool"}, "TurnHead": {"angle": "float"}}
REQUIRED = {"GoToPose": ("x",), "TurnHead": ("angle",)}
FIELDS = {"b0": "bool", "b1": "bool", "i0": "int", "f0": "float"}


@dataclass
class BehaviourCase:
    machine: Machine
    profile: Profile
    inputs: list[dict]
    seed: int


def profile_for(period: float) -> Profile:
    return parse_profile(PROFILE.format(period=period))


def threshold(rng: random.Random, period: float) -> str:
    """A time on a multiple of the period, or a hair beside it."""
    m = rng.randint(0, 12)
    value = m * period
    r = rng.random()
    if r < 0.5:
        text = repr(round(value, 10))  # the decimal a user writes: 0.08, 0.3
    elif r < 0.8:
        text = repr(value)  # the double k * period itself: 0.30000000000000004
    else:
        text = repr(round(value + rng.choice((-1, 1)) * period / 1000, 12))
    return text


def time_condition(rng: random.Random, period: float) -> str:
    parts = []
    for _ in range(rng.randint(1, 2)):
        r = rng.random()
        if r < 0.45:
            op = rng.choice((">=", ">", "<", "<=", "=="))
            parts.append(f"state.time {op} {threshold(rng, period)}")
        elif r < 0.7:
            op = rng.choice((">=", ">", "==", "<"))
            parts.append(f"state.steps {op} {rng.randint(0, 6)}")
        elif r < 0.85:
            parts.append(f"state.time >= state.steps * {period!r}")  # equal only sometimes
        else:
            parts.append(("!" if rng.random() < 0.4 else "") + rng.choice(("robot.b0",
                                                                           "robot.b1")))
    return f" {rng.choice(('&&', '||'))} ".join(parts)


def number(rng: random.Random, kind: str, depth: int = 0) -> str:
    """An expression of type ``kind`` (int or float) over the robot and the state's clock."""
    atoms = ["robot.i0", "state.steps", "2", "-3"] if kind == "int" else \
        ["robot.f0", "robot.i0", "state.time", "state.steps", "0.5", "1", "-0.25"]
    if depth > 1 or rng.random() < 0.4:
        return rng.choice(atoms)
    a, b = number(rng, kind, depth + 1), number(rng, kind, depth + 1)
    r = rng.random()
    if r < 0.5:
        return f"({a} {rng.choice('+-*')} {b})"
    if r < 0.7:
        return f"({a} % {rng.choice(('2', '3', '-4'))})"  # a zero divisor is refused by Python
    if kind == "float" and r < 0.85:
        return f"({a} / {rng.choice(('2', '0.5', '-4'))})"
    return rng.choice((f"abs({a})", f"min({a}, {b})", f"max({a}, {b})"))


def argument(rng: random.Random, kind: str) -> str:
    if kind == "bool":
        return rng.choice(("robot.b0", "!robot.b1", "state.steps >= 2",
                           "state.time > robot.f0"))
    return number(rng, kind)


def give_params(rng: random.Random, action: Action) -> None:
    declared = PARAMS.get(action.id, {})
    names = [n for n in declared if n in REQUIRED.get(action.id, ()) or rng.random() < 0.5]
    rng.shuffle(names)  # the design's order need not be the profile's
    action.params = [Param(n, argument(rng, declared[n])) for n in names]


def inputs_for(rng: random.Random, steps: int, period: float, timed: bool) -> list[dict]:
    lines: list[dict] = []
    now = 0.0
    for k in range(steps):
        line: dict = {"b0": rng.random() < 0.5, "b1": rng.random() < 0.3,
                      "i0": rng.randint(-5, 5), "f0": round(rng.uniform(-1, 1), 2)}
        if timed:
            # the host's own clock: steady, jittered, or standing still for a step
            last = now
            now += rng.choice((period, period, period / 2, 0.0, 2 * period, 0.013))
            if rng.random() < 0.3 and round(now, 3) >= last:
                now = round(now, 3)
            line["@time"] = now
        elif k and rng.random() < 0.4:
            del line["i0"]  # a field a line omits keeps its value
        lines.append(line)
    return lines


def behaviour_case(seed: int, *, steps: int = 30) -> BehaviourCase:
    rng = random.Random(seed)
    period = rng.choice(PERIODS)
    machine = random_machine(rng, n_states=rng.randint(2, 8),
                             condition=lambda r: time_condition(r, period),
                             p_unconditional=0.1)
    machine.platform = "behaviour"
    machine.constants = []
    machine.order = rng.choice((None, ACT_DECIDE, DECIDE_ACT, DECIDE_ACT))
    for state in machine.all_states():
        for action in state.actions:
            give_params(rng, action)
    timed = rng.random() < 0.35
    return BehaviourCase(machine, profile_for(period),
                         inputs_for(rng, steps, period, timed), seed)
