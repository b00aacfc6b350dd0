"""The compiled engine against a literal, slow reading of SPEC section 2 on random designs.

The reference below walks the model objects every step and evaluates conditions with
``fsc.conditions.evaluate`` (the condition language's reference semantics): it shares no code
with the engine's plan or compiler. Every compilation the engine has (if-chain or dispatch
table, one ``try`` per step or per site, explain on or off) must give the same trace lines.
"""

from __future__ import annotations

import random

import pytest

from fsc.conditions.analysis import analyse_condition
from fsc.conditions.context import ConditionContext
from fsc.conditions.evaluate import evaluate
from fsc.engine import Engine
from fsc.model import Machine, State
from helpers.conditions import random_condition
from helpers.machines import BOOL_FIELDS, random_machine


def reference_trace(machine: Machine, inputs: list[dict]) -> list[dict]:
    context = ConditionContext.for_design(machine, None)

    def enter(state: State) -> list[State]:
        """The chain from the top down to ``state``, then down its initial children."""
        chain = machine.ancestors(state.id)
        while chain[-1].children:
            chain.append(chain[-1].initial_child)
        return chain

    chain = enter(machine.initial_state)
    robot: dict = {}
    lines = []
    for step, line in enumerate(inputs):
        robot.update(line)
        actions = [a.id for s in chain for a in s.actions]  # outermost first
        checked, taken = [], None
        for state in reversed(chain):  # the leaf first, then outward
            for t in state.transitions:
                expr = analyse_condition(t.cond, context=context).expr
                try:
                    value = bool(evaluate(expr, robot, context))
                except Exception:  # like on_error="log": recorded as None, counts as false
                    value = None
                checked.append([t.id, value])
                if value:
                    taken = t
                    break
            if taken:
                break
        lines.append({"step": step, "state": chain[-1].id, "active": [s.id for s in chain],
                      "actions": actions, "transition": taken.id if taken else None,
                      "checked": checked})
        if taken and taken.target is not None:
            chain = enter(machine.state(taken.target))
    return lines


def random_inputs(rng: random.Random, fields: list[str], steps: int) -> list[dict]:
    first = {f: rng.random() < 0.5 for f in fields}
    return [first] + [{f: rng.random() < 0.5 for f in rng.sample(fields, rng.randint(0, 2))}
                      for _ in range(steps - 1)]


VARIANTS = [
    {"chain_limit": 100},
    {"chain_limit": 0},
    {"chain_limit": 100, "on_error": "log"},
    {"chain_limit": 0, "on_error": "log"},
]


@pytest.mark.parametrize("seed", range(40))
def test_engine_equals_reference_on_random_hierarchical_designs(seed):
    rng = random.Random(seed)
    machine = random_machine(rng, n_states=rng.randint(1, 12))
    fields = [f.removeprefix("robot.") for f in BOOL_FIELDS]
    inputs = random_inputs(rng, fields, 30)
    expected = reference_trace(machine, inputs)
    for variant in VARIANTS:
        for explain in (False, True):
            engine = Engine(machine, explain=explain, **variant)
            got = [r.to_json_dict() for r in engine.run(inputs=inputs)]
            want = expected if explain else [
                {k: v for k, v in line.items() if k != "checked"} for line in expected]
            assert got == want, (seed, variant, explain)


FIELDS = {"a": "int", "b": "int", "x": "float", "y": "float", "p": "bool", "q": "bool"}


@pytest.mark.parametrize("seed", range(15))
def test_engine_equals_reference_on_random_arithmetic_conditions(seed):
    # Conditions with arithmetic, comparisons and calls over typed fields (a division by zero
    # fails on both sides: logged by the engine, None in the reference).
    rng = random.Random(1000 + seed)
    machine = random_machine(rng, n_states=rng.randint(2, 8), condition=lambda r: (
        random_condition(r, fields=FIELDS, constants={})))
    inputs = [{"a": rng.randint(1, 9), "b": rng.randint(1, 9), "x": rng.uniform(0.5, 9),
               "y": rng.uniform(0.5, 9), "p": rng.random() < 0.5, "q": rng.random() < 0.5}
              for _ in range(15)]
    expected = reference_trace(machine, inputs)
    engine = Engine(machine, explain=True, chain_limit=rng.choice([0, 100]), on_error="log")
    assert [r.to_json_dict() for r in engine.run(inputs=inputs)] == expected
