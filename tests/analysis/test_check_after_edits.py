"""The check after edits, as the designer runs it (the caches filled by the checks before it),
says exactly what a check from scratch says.

After every random edit of a random design (a condition changed to one used elsewhere, a
transition moved up or down or to another state, added or removed, a state or transition
renamed, a state moved into another composite state or out of it) the design is checked
again, so the caches hold results of the edits before. At the end:

- with the proved chains kept and every text of a finding made again: the same diagnostics,
  equal in every field;
- with every cache emptied (every chain solved again): the same diagnostics, except the
  numbers the solver picks for an overlap's witness (another solver run may pick others).
"""

from __future__ import annotations

import copy
import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsc.analysis import check, clear_caches
from fsc.analysis.design import _OVERLAP_FINDINGS
from fsc.diagnostics import Diagnostic
from fsc.errors import ModelError
from fsc.model import Machine, Transition
from helpers.guards import guard, guard_profile
from helpers.machines import random_machine

PROFILE = guard_profile()


def design(rng: random.Random, pool: list[str]) -> Machine:
    """Guards from a small pool: states share chains (the cache's hits) and shadow each
    other."""
    return random_machine(rng, n_states=rng.randint(4, 14),
                          condition=lambda r: r.choice(pool), max_depth=3)


def edit(machine: Machine, rng: random.Random, pool: list[str], serial: int) -> None:
    states = list(machine.all_states())
    pairs = list(machine.all_transitions())
    kind = rng.choice(("condition", "order", "add", "remove", "rename transition",
                       "rename state", "reparent", "reparent", "move transition"))
    if kind == "condition" and pairs:
        machine.set_condition(rng.choice(pairs)[1].id, rng.choice(pool))
    elif kind == "order" and pairs:
        holder, transition = rng.choice(pairs)
        machine.move_transition(transition.id, rng.randrange(len(holder.transitions)))
    elif kind == "add":
        source, target = rng.choice(states), rng.choice(states)
        machine.add_transition(source.id, Transition(f"New{serial}", target.id,
                                                     rng.choice(pool)))
    elif kind == "remove" and pairs:
        machine.remove_transition(rng.choice(pairs)[1].id)
    elif kind == "rename transition" and pairs:
        machine.rename_transition(rng.choice(pairs)[1].id, f"Renamed{serial}")
    elif kind == "rename state":
        machine.rename_state(rng.choice(states).id, f"State{serial}")
    elif kind == "move transition" and pairs:  # to another state, keeping its id
        *_, transition = machine.remove_transition(rng.choice(pairs)[1].id)
        machine.add_transition(rng.choice(states).id, transition)
    elif kind == "reparent":
        moved = rng.choice(states)
        into = rng.choice([None, *states])
        try:
            machine.reparent_state(moved.id, into.id if into is not None else None)
        except ModelError:
            pass  # into itself or its own descendant: refused, the design is unchanged


def without_witness_values(d: Diagnostic) -> tuple:
    message = d.message
    if d.code == "overlapping-transitions":  # "... are both true when robot.x = 0.5 ..."
        message = message.split(" when ")[0].split(" always")[0]
    return (d.severity, d.code, d.element, d.related, d.file, d.line, d.column, message)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32), edits=st.integers(1, 10))
def test_after_random_edits_the_check_says_what_a_fresh_check_says(seed, edits):
    rng = random.Random(seed)
    # an outer state's clock in a witness is named after the state: renames show there too
    clocks = ["state.time > 0.5", "state.steps >= 2 && robot.b0"]
    pool = [guard(rng) for _ in range(rng.randint(2, 5))] + [rng.choice(clocks), ""]
    machine = design(rng, pool)
    check(machine, profile=PROFILE)
    for serial in range(edits):
        edit(machine, rng, pool, serial)
        after = check(machine, profile=PROFILE)
    assert after == check(copy.deepcopy(machine), profile=PROFILE)

    _OVERLAP_FINDINGS.clear()  # each finding's text made again, the proved chains kept
    assert check(copy.deepcopy(machine), profile=PROFILE) == after

    clear_caches()  # every chain solved again
    fresh = check(copy.deepcopy(machine), profile=PROFILE)
    assert [without_witness_values(d) for d in fresh] == \
        [without_witness_values(d) for d in after]


def test_a_rename_changes_the_overlaps_that_name_the_state():
    """An overlap of a composite state's transitions is said of the state inside it, and an
    outer state's clock in the witness carries the outer state's id: renaming either state,
    the next check says the new name, as a fresh check does."""
    from fsc.model import State

    machine = Machine("Clocks", [
        State("Outer", initial="Inner", children=[
            State("Inner", transitions=[Transition("Soon", "Other", "state.time > 0.25")]),
        ], transitions=[Transition("Late", "Other", "state.time > 0.5"),
                        Transition("Seen", "Other", "robot.b0")]),
        State("Other", transitions=[Transition("Back", "Outer", "")]),
    ], initial="Outer")
    before = [d.message for d in check(machine, profile=PROFILE)
              if d.code == "overlapping-transitions"]
    assert any("(in state 'Inner')" in m for m in before)
    assert any("state.time of Outer = " in m for m in before)
    machine.rename_state("Inner", "Nested")
    messages = [d.message for d in check(machine, profile=PROFILE)
                if d.code == "overlapping-transitions"]
    assert any("(in state 'Nested')" in m for m in messages)
    assert not any("Inner" in m for m in messages)
    machine.rename_state("Outer", "Around")
    after = check(machine, profile=PROFILE)
    messages = [d.message for d in after if d.code == "overlapping-transitions"]
    assert any("state.time of Around = " in m for m in messages)
    assert not any("Outer" in m for m in messages)
    _OVERLAP_FINDINGS.clear()
    assert check(copy.deepcopy(machine), profile=PROFILE) == after


def test_a_transition_moved_into_the_inner_state_is_no_longer_said_of_it():
    """An overlap of the inner state's transition with its parent's is said of the inner
    state; once the parent's transition moves into the inner state (the same id), the pair is
    the inner state's own and the next check says so, as a fresh check does."""
    from fsc.model import State

    machine = Machine("Moved", [
        State("Outer", initial="Inner", children=[
            State("Inner", transitions=[Transition("First", "Other", "robot.b0")]),
        ], transitions=[Transition("Second", "Other", "robot.b0 || robot.b1")]),
        State("Other", transitions=[Transition("Back", "Outer", "")]),
    ], initial="Outer")

    def overlap() -> str:
        return next(d.message for d in check(machine, profile=PROFILE)
                    if d.code == "overlapping-transitions")

    assert "(in state 'Inner')" in overlap()
    *_, moved = machine.remove_transition("Second")
    machine.add_transition("Inner", moved)
    assert "(in state" not in overlap()
    after = check(machine, profile=PROFILE)
    _OVERLAP_FINDINGS.clear()
    assert check(copy.deepcopy(machine), profile=PROFILE) == after
