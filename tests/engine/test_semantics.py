"""Every rule of SPEC section 2, on small designs, against traces written by hand.

Each test runs twice: with the step compiled as one if-chain and as a dispatch table of
per-leaf functions (``chain_limit=0``), which must not differ in anything.
"""

from __future__ import annotations

import pytest

from fsc.engine import Engine
from fsc.model import Action, Machine, State, Transition


@pytest.fixture(params=["chain", "table"])
def chain_limit(request) -> int:
    return 100 if request.param == "chain" else 0


def S(sid: str, *transitions: Transition, actions: tuple[str, ...] = (),
      children: tuple[State, ...] = (), initial: str | None = None) -> State:
    return State(sid, actions=[Action(a) for a in actions], transitions=list(transitions),
                 children=list(children), initial=initial)


def T(tid: str, target: str | None, cond: str = "") -> Transition:
    return Transition(tid, target, cond)


def run(machine: Machine, inputs: list[dict], chain_limit: int) -> list[tuple]:
    """(state, active, actions, transition) per step: the trace line without its number."""
    engine = Engine(machine, chain_limit=chain_limit)
    records = engine.run(inputs=inputs)
    assert [r.step for r in records] == list(range(len(inputs)))
    return [(r.state, r.active, r.actions, r.transition) for r in records]


def test_initial_state_then_first_true_condition_in_priority_order(chain_limit):
    m = Machine("M", states=[
        S("A", T("ToB", "B", "robot.x"), T("ToC", "C", "robot.y"), actions=("Wait",)),
        S("B", T("BackB", "A", "robot.z")),
        S("C", T("BackC", "A", "robot.z")),
    ])
    both = {"x": True, "y": True, "z": False}
    assert run(m, [both, both], chain_limit) == [
        ("A", ("A",), ("Wait",), "ToB"),  # ToB and ToC both true: the first listed wins
        ("B", ("B",), (), None),
    ]
    assert run(m, [{"x": False, "y": True, "z": False}], chain_limit) == [
        ("A", ("A",), ("Wait",), "ToC"),
    ]


def test_design_initial_attribute_is_honoured(chain_limit):
    m = Machine("M", initial="B", states=[S("A"), S("B", actions=("Kick",))])
    assert run(m, [{}], chain_limit) == [("B", ("B",), ("Kick",), None)]


def test_one_transition_per_step_and_target_actions_wait_for_next_step(chain_limit):
    m = Machine("M", states=[
        S("A", T("AB", "B", "robot.go"), actions=("ActA",)),
        S("B", T("BC", "C", "robot.go"), actions=("ActB",)),
        S("C", T("CA", "A", "robot.go"), actions=("ActC",)),
    ])
    go = {"go": True}
    assert run(m, [go, go, go, go], chain_limit) == [
        ("A", ("A",), ("ActA",), "AB"),  # B is entered, but BC is not looked at before step 1
        ("B", ("B",), ("ActB",), "BC"),
        ("C", ("C",), ("ActC",), "CA"),
        ("A", ("A",), ("ActA",), "AB"),
    ]


def test_inputs_hold_their_last_value(chain_limit):
    m = Machine("M", states=[S("A", T("AB", "B", "robot.go")), S("B", T("BA", "A", "!robot.go"))])
    assert run(m, [{"go": False}, {"go": True}, {}, {}, {"go": False}], chain_limit) == [
        ("A", ("A",), (), None),
        ("A", ("A",), (), "AB"),
        ("B", ("B",), (), None),  # go is still true: BA stays false
        ("B", ("B",), (), None),
        ("B", ("B",), (), "BA"),
    ]


def test_empty_condition_is_always_true(chain_limit):
    m = Machine("M", states=[
        S("A", T("Always", "B"), T("Never", "C", "robot.x")),
        S("B", T("Back", "A")),
        S("C"),
    ])
    assert run(m, [{"x": True}] * 3, chain_limit) == [
        ("A", ("A",), (), "Always"),
        ("B", ("B",), (), "Back"),
        ("A", ("A",), (), "Always"),
    ]


def test_targetless_transition_is_taken_and_stops_the_search(chain_limit):
    m = Machine("M", states=[
        S("A", T("Stay", None, "robot.hold"), T("Leave", "B", "robot.go"), actions=("ActA",)),
        S("B"),
    ])
    engine = Engine(m, explain=True, chain_limit=chain_limit)
    engine.robot.apply({"hold": True, "go": True})
    record = engine.step_record()
    assert (record.state, record.transition) == ("A", "Stay")
    assert record.checked == (("Stay", True),)  # Leave is not even evaluated
    assert engine.active_state == "A"
    engine.robot.apply({"hold": False})
    record = engine.step_record()
    assert (record.state, record.transition, record.checked) == (
        "A", "Leave", (("Stay", False), ("Leave", True)))
    assert engine.active_state == "B"


def nested_machine() -> Machine:
    """Top: Play (composite; initial Attack) and Paused. Attack holds Dribble, Shooting."""
    return Machine("Match", states=[
        S("Play",
          T("Whistle", "Paused", "robot.whistle"),
          actions=("Listen", "Look"),
          initial="Attack",
          children=(
              S("Defend", T("GotBall", "Shooting", "robot.ballknown"), actions=("Block",)),
              S("Attack",
                T("LostBall", "Defend", "!robot.ballknown"),
                T("Restart", "Play", "robot.restart"),
                actions=("Run",),
                children=(
                    S("Dribble",
                      T("Shoot", "Shooting", "robot.close"),
                      T("Again", "Dribble", "robot.stumbled"),
                      actions=("GoToPose",)),
                    S("Shooting", T("Shot", "Attack"), actions=("Kick",)),
                )),
          )),
        S("Paused", T("Resume", "Play", "!robot.whistle")),
    ])


QUIET = {"whistle": False, "ballknown": True, "restart": False, "close": False,
         "stumbled": False}


def test_entering_a_composite_enters_its_initial_child_down_to_a_leaf(chain_limit):
    # Initial: Play -> its initial child Attack (not the first child Defend) -> Dribble.
    assert run(nested_machine(), [QUIET], chain_limit) == [
        ("Dribble", ("Play", "Attack", "Dribble"), ("Listen", "Look", "Run", "GoToPose"), None),
    ]


def test_composite_without_initial_enters_its_first_child(chain_limit):
    m = Machine("M", states=[
        S("A", T("In", "P", "robot.go")),
        S("P", children=(S("P1", actions=("One",)), S("P2", actions=("Two",)))),
    ])
    assert run(m, [{"go": True}, {}], chain_limit) == [
        ("A", ("A",), (), "In"),
        ("P1", ("P", "P1"), ("One",), None),
    ]


def test_actions_run_outermost_first_each_state_in_order(chain_limit):
    m = nested_machine()
    trace = run(m, [QUIET, {"close": True}, {"close": False}], chain_limit)
    assert [t[2] for t in trace] == [
        ("Listen", "Look", "Run", "GoToPose"),
        ("Listen", "Look", "Run", "GoToPose"),
        ("Listen", "Look", "Run", "Kick"),
    ]


def test_leaf_transitions_win_over_ancestors_then_parent_then_grandparent(chain_limit):
    m = nested_machine()
    # Shoot (leaf), Restart (parent Attack) and Whistle (grandparent Play) all true.
    assert run(m, [{**QUIET, "close": True, "restart": True, "whistle": True}],
               chain_limit)[0][3] == "Shoot"
    # Leaf false: the parent's LostBall comes before its own Restart, then Play's Whistle.
    assert run(m, [{**QUIET, "ballknown": False, "restart": True, "whistle": True}],
               chain_limit)[0][3] == "LostBall"
    assert run(m, [{**QUIET, "restart": True, "whistle": True}], chain_limit)[0][3] == "Restart"
    assert run(m, [{**QUIET, "whistle": True}], chain_limit)[0][3] == "Whistle"


def test_leaving_from_deep_inside_exits_the_whole_chain(chain_limit):
    m = nested_machine()
    trace = run(m, [{**QUIET, "whistle": True}, {}, {"whistle": False}, {}], chain_limit)
    assert trace == [
        ("Dribble", ("Play", "Attack", "Dribble"), ("Listen", "Look", "Run", "GoToPose"),
         "Whistle"),
        ("Paused", ("Paused",), (), None),
        ("Paused", ("Paused",), (), "Resume"),
        # Back into Play: its initial child again, not where it was left (no history).
        ("Dribble", ("Play", "Attack", "Dribble"), ("Listen", "Look", "Run", "GoToPose"), None),
    ]


def test_transition_between_siblings_deep_inside_keeps_common_ancestors(chain_limit):
    m = nested_machine()
    trace = run(m, [{**QUIET, "ballknown": False}, {}, {"ballknown": True}, {}], chain_limit)
    assert trace == [
        ("Dribble", ("Play", "Attack", "Dribble"), ("Listen", "Look", "Run", "GoToPose"),
         "LostBall"),
        ("Defend", ("Play", "Defend"), ("Listen", "Look", "Block"), None),
        ("Defend", ("Play", "Defend"), ("Listen", "Look", "Block"), "GotBall"),
        # Into a leaf of another composite: Attack is entered on the way, with its actions.
        ("Shooting", ("Play", "Attack", "Shooting"), ("Listen", "Look", "Run", "Kick"), "Shot"),
    ]


def test_reentering_an_ancestor_enters_its_initial_child_again(chain_limit):
    m = nested_machine()
    trace = run(m, [{**QUIET, "close": True}, {"close": False}, {}], chain_limit)
    assert [(t[0], t[3]) for t in trace] == [
        ("Dribble", "Shoot"),
        ("Shooting", "Shot"),  # Shot targets Attack, an ancestor of Shooting...
        ("Dribble", None),  # ...so Attack is re-entered: its initial child Dribble
    ]
    trace = run(m, [{**QUIET, "restart": True}, {"restart": False}], chain_limit)
    assert [(t[0], t[3]) for t in trace] == [("Dribble", "Restart"), ("Dribble", None)]


def test_self_transition_is_taken_and_stays(chain_limit):
    m = nested_machine()
    trace = run(m, [{**QUIET, "stumbled": True}], chain_limit)
    assert trace[0][0] == "Dribble" and trace[0][3] == "Again"


def test_unconditional_transition_in_a_leaf_hides_its_ancestors_transitions(chain_limit):
    m = Machine("M", states=[
        S("P", T("Out", "B", "robot.x"), children=(S("P1", T("Loop", "P1")),)),
        S("B"),
    ])
    engine = Engine(m, explain=True, chain_limit=chain_limit)
    engine.robot.apply({"x": True})
    record = engine.step_record()
    assert (record.transition, record.checked) == ("Loop", (("Loop", True),))


def test_state_reset_and_queries(chain_limit):
    engine = Engine(nested_machine(), chain_limit=chain_limit)
    assert engine.last_record is None and engine.last_transition is None
    assert engine.active_chain == ("Play", "Attack", "Dribble")
    engine.robot.apply({**QUIET, "whistle": True})
    assert engine.step_record().transition == "Whistle"
    assert engine.last_transition == "Whistle"
    assert engine.active_state == "Paused" and engine.steps_done == 1
    engine.robot.apply({"whistle": True})
    assert engine.step() is None  # a bare step: the hand-written shape, numbering nothing
    assert (engine.steps_done, engine.last_record.step) == (1, 0)
    assert engine.step_record().transition is None
    assert engine.last_transition is None and engine.last_record.state == "Paused"
    assert (engine.steps_done, engine.last_record.step) == (2, 1)
    engine.reset()
    assert engine.active_chain == ("Play", "Attack", "Dribble")
    assert engine.steps_done == 0 and engine.last_record is None
    assert engine.step_record().step == 0
