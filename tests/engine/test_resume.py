"""``Engine.resume(state_id, step)``: go on from a given state (the designer's Run panel after
an edit), entering a composite state's initial descendants, keeping explain mode and
listeners, refusing an unknown state; and switching explain mode after a step."""

from __future__ import annotations

import random

import pytest

from fsc.engine import Engine, EngineError
from fsc.errors import FscError
from fsc.model import Action, Machine, State, Transition
from helpers.machines import BOOL_FIELDS, random_machine


def nested() -> Machine:
    return Machine("Nested", states=[
        State("Idle", actions=[Action("Wait")], transitions=[
            Transition("Start", "Play", "robot.go")]),
        State("Play", actions=[Action("Watch")], initial="Attack", transitions=[
            Transition("Stop", "Idle", "!robot.go")], children=[
            State("Defend", actions=[Action("Block")]),
            State("Attack", actions=[Action("Run")], children=[
                State("Dribble", actions=[Action("Dribble")], transitions=[
                    Transition("Shoot", "Kick", "robot.near")]),
                State("Kick", actions=[Action("Kick")]),
            ]),
        ]),
    ])


@pytest.fixture(params=["chain", "table"])
def chain_limit(request) -> int:
    return 100 if request.param == "chain" else 0


def test_resume_in_a_leaf_with_its_step_count(chain_limit):
    engine = Engine(nested(), robot={"go": True, "near": False}, chain_limit=chain_limit)
    engine.resume("Kick", step=7)
    assert engine.active_state == "Kick"
    assert engine.active_chain == ("Play", "Attack", "Kick")
    assert engine.steps_done == 7
    assert engine.last_record is None and engine.last_transition is None
    record = engine.step_record()
    assert (record.step, record.state, record.active, record.actions, record.transition) == \
        (7, "Kick", ("Play", "Attack", "Kick"), ("Watch", "Run", "Kick"), None)
    assert engine.steps_done == 8


def test_resume_in_a_composite_state_enters_its_initial_descendants(chain_limit):
    engine = Engine(nested(), robot={"go": True, "near": True}, chain_limit=chain_limit)
    engine.resume("Play")
    assert engine.active_chain == ("Play", "Attack", "Dribble")  # initial, then first child
    engine.resume("Attack", 3)
    assert engine.active_state == "Dribble"
    record = engine.step_record()
    assert (record.step, record.state, record.transition) == (3, "Dribble", "Shoot")
    assert engine.active_state == "Kick"


def test_resume_at_step_zero_is_like_a_fresh_engine_in_that_state():
    engine = Engine(nested(), robot={"go": False, "near": False})
    engine.step()
    engine.resume("Defend")
    assert engine.steps_done == 0 and engine.last_record is None
    assert engine.step_record().step == 0
    engine.reset()
    assert (engine.active_state, engine.steps_done, engine.last_record) == ("Idle", 0, None)


def test_an_unknown_state_is_a_clear_error_and_changes_nothing():
    engine = Engine(nested(), robot={"go": True, "near": False})
    engine.step_record()
    with pytest.raises(EngineError, match=r"no such state; did you mean 'Dribble'\?") as info:
        engine.resume("Dribbel", 4)
    assert isinstance(info.value, FscError)
    assert "'Nested'" in str(info.value)
    assert (engine.active_state, engine.steps_done) == ("Dribble", 1)
    assert engine.last_record.transition == "Start"
    with pytest.raises(EngineError, match="'Nowhere': the design 'Nested' has no such state$"):
        engine.resume("Nowhere")


@pytest.mark.parametrize("step", [-1, 1.5, "3", True])
def test_the_step_count_must_be_a_whole_number(step):
    engine = Engine(nested())
    with pytest.raises(ValueError, match="0 or more"):
        engine.resume("Idle", step)
    assert engine.steps_done == 0


def test_explain_mode_and_listeners_are_kept():
    seen = []
    engine = Engine(nested(), robot={"go": True, "near": False}, explain=True)
    engine.add_listener(on_step=lambda r: seen.append((r.step, r.state, r.checked)))
    engine.resume("Dribble", 10)
    engine.step()
    assert seen == [(10, "Dribble", (("Shoot", False), ("Stop", False)))]


def test_switching_explain_on_after_resume_or_after_a_step():
    engine = Engine(nested(), robot={"go": True, "near": False})
    engine.resume("Dribble", 2)
    engine.explain = True
    assert engine.last_record is None
    record = engine.step_record()
    assert (record.step, record.checked) == (2, (("Shoot", False), ("Stop", False)))
    engine.explain = False
    engine.step_record()
    engine.explain = True  # the last step was made without explain: its conditions unknown
    assert (engine.last_record.step, engine.last_record.checked) == (3, None)
    assert engine.step_record().checked == (("Shoot", False), ("Stop", False))


def test_a_run_resumed_midway_goes_on_exactly_as_the_whole_run():
    rng = random.Random(11)
    for _ in range(8):
        machine = random_machine(rng, n_states=12)
        inputs = [{f.removeprefix("robot."): rng.random() < 0.5 for f in BOOL_FIELDS}
                  for _ in range(40)]
        whole = Engine(machine).run(inputs=inputs)
        cut = rng.randrange(1, 40)
        engine = Engine(machine)
        engine.run(inputs=inputs[:cut])
        active = engine.active_state
        again = Engine(machine)
        again.resume(active, step=cut)
        rest = again.run(inputs=inputs[cut:])
        assert rest == whole[cut:]
