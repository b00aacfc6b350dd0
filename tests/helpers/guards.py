"""Random guards for the guard analysis: comparisons, ``abs``/``min``/``max``, C's ``%``,
constants and sums over a small typed robot, near one another's boundaries, so that random
designs have dead, shadowed and overlapping transitions (tests/analysis, bench/guards.py)."""

from __future__ import annotations

import random
from textwrap import dedent

from fsc.platform.profile import Profile, parse_profile
from helpers.machines import ACTIONS

PROFILE_TEXT = dedent("""\
    name = "random"
    [robot]
    b0 = "bool"
    b1 = "bool"
    n = "int"
    m = "int"
    x = "float"
    y = "float"
    [constants]
    k = { type = "int", value = 2 }
    half = { type = "float", value = 0.5 }
    [actions]
    """) + "".join(f'{a} = "{a}"\n' for a in ACTIONS)

INTS = (-3, -2, -1, 0, 1, 2, 3)
FLOATS = (-1.5, -0.5, 0.0, 0.25, 0.5, 1.0, 1.5)


def guard_profile() -> Profile:
    """The typed robot the guards read: bools b0, b1; ints n, m; floats x, y."""
    return parse_profile(PROFILE_TEXT)


def atom(rng: random.Random) -> str:
    op = rng.choice(("<", "<=", ">", ">=", "==", "!="))
    i, f = rng.choice(INTS), rng.choice(FLOATS)
    n, x = rng.choice(("robot.n", "robot.m")), rng.choice(("robot.x", "robot.y"))
    return rng.choice((
        lambda: rng.choice(("robot.b0", "robot.b1", "!robot.b0", "!robot.b1")),
        lambda: f"{n} {op} {i}",
        lambda: f"{x} {op} {f}",
        lambda: f"{n} {op} k",
        lambda: f"{x} {op} half",
        lambda: f"abs({x}) {op} {f}",
        lambda: f"min({n}, {i}) {op} {rng.choice(INTS)}",
        lambda: f"max({x}, {n}) {op} {f}",
        lambda: f"{n} % 3 {op} {rng.choice((-2, -1, 0, 1, 2))}",
        lambda: f"robot.x + robot.y {op} {f}",
        lambda: f"robot.n - robot.m {op} {i}",
        lambda: f"2 * {n} {op} {i}",
    ))()


def guard(rng: random.Random, depth: int = 0) -> str:
    """A random guard: an atom, or atoms joined with ``&&``/``||`` (sometimes negated)."""
    if depth >= 2 or rng.random() < 0.45:
        return atom(rng)
    text = f"({guard(rng, depth + 1)}) {rng.choice(('&&', '||'))} ({guard(rng, depth + 1)})"
    return f"!({text})" if rng.random() < 0.15 else text


def random_robot(rng: random.Random) -> dict:
    """Field values for :func:`guard_profile`: mostly the guards' own constants, some next to
    them, some anywhere."""
    def number(values, spread):
        roll = rng.random()
        if roll < 0.6:
            return rng.choice(values)
        if roll < 0.8:
            return rng.choice(values) + rng.choice((-1, 1)) * spread
        return rng.uniform(-4, 4) if spread < 1 else rng.randint(-6, 6)

    return {"b0": rng.random() < 0.5, "b1": rng.random() < 0.5,
            "n": int(number(INTS, 1)), "m": int(number(INTS, 1)),
            "x": float(number(FLOATS, 1e-9)), "y": float(number(FLOATS, 1e-9))}
