"""The guard analysis against the engine, on random designs.

- every transition claimed dead or shadowed is never taken, whatever the robot (many random
  robots, from every atomic state whose chain holds it);
- every witness of an overlap, given to the engine, makes each of the two guards true.
"""

from __future__ import annotations

import copy
import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsc.analysis import analyse_design, chains
from fsc.engine import Engine
from fsc.model import Machine, State, Transition
from fsc.trace import InputRobot
from helpers.guards import guard, guard_profile, random_robot

PROFILE = guard_profile()


def condition(rng: random.Random) -> str:
    return "" if rng.random() < 0.08 else guard(rng)


def random_design(seed: int) -> Machine:
    """A composite P (children L1, L2) and a top-level Q, each with random guards; P's own
    transitions are checked after its children's."""
    rng = random.Random(seed)
    ids = iter(f"T{i}" for i in range(100))
    targets = ["P", "L1", "L2", "Q"]

    def transitions(count: int) -> list[Transition]:
        return [Transition(next(ids), rng.choice(targets), condition(rng))
                for _ in range(count)]

    l1 = State("L1", transitions=transitions(rng.randint(1, 4)))
    l2 = State("L2", transitions=transitions(rng.randint(0, 3)))
    p = State("P", transitions=transitions(rng.randint(0, 3)), children=[l1, l2], initial="L1")
    q = State("Q", transitions=transitions(rng.randint(1, 4)))
    return Machine("Random", [p, q], initial="P")


def engine_for(machine: Machine) -> tuple[Engine, InputRobot]:
    robot = InputRobot.for_profile(PROFILE)
    return Engine(machine, profile=PROFILE, robot=robot), robot


def test_random_designs_have_findings():
    """The generator is not too tame: the designs it makes do have dead and shadowed
    transitions and overlaps (otherwise the properties below would prove nothing)."""
    kinds = set()
    for seed in range(40):
        kinds |= {f.code for f in analyse_design(random_design(seed), PROFILE).findings}
    assert {"dead-transition", "shadowed-transition", "overlapping-transitions"} <= kinds


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
def test_dead_and_shadowed_transitions_never_fire(seed):
    machine = random_design(seed)
    analysis = analyse_design(machine, PROFILE)
    never = set(analysis.never_fires)
    if not never:
        return
    engine, robot = engine_for(machine)
    rng = random.Random(seed)
    leaves = [leaf.id for leaf, chain in chains(machine)
              if any(t.id in never for s in chain for t in s.transitions)]
    for _ in range(150):
        values = random_robot(rng)
        robot.apply(values)
        for leaf in leaves:
            engine.resume(leaf)
            taken = engine.step()
            assert taken not in never, (
                f"seed {seed}: {taken} was claimed {analysis.never_fires.get(taken)} but fired "
                f"in {leaf} for {values}")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
def test_every_witness_makes_both_guards_true_on_the_engine(seed):
    machine = random_design(seed)
    analysis = analyse_design(machine, PROFILE)
    for finding in analysis.by_code("overlapping-transitions"):
        if not finding.witness:
            continue  # shown as unconfirmed (over the reals); never handed out as a witness
        for transition_id in (finding.related[0], finding.element):
            alone, leaf = only(machine, transition_id)
            engine, robot = engine_for(alone)
            robot.apply({n.removeprefix("robot."): v for n, v in finding.witness})
            engine.resume(leaf)
            assert engine.step() == transition_id, (seed, finding.message)


def only(machine: Machine, transition_id: str) -> tuple[Machine, str]:
    """A copy of ``machine`` where ``transition_id`` is the one transition left, and an atomic
    state whose chain holds it."""
    alone = copy.deepcopy(machine)
    holder = ""
    for state in alone.all_states():
        kept = [t for t in state.transitions if t.id == transition_id]
        if kept:
            holder = state.id
        state.transitions = kept
    leaf = next(leaf.id for leaf, chain in chains(alone) if any(s.id == holder for s in chain))
    return alone, leaf
