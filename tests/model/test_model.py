"""The editing operations the designer calls: each validates, refuses cleanly, and can be undone."""

import copy
import random

import pytest

from fsc.errors import ModelError
from fsc.model import (
    Action,
    Constant,
    Machine,
    Source,
    State,
    Transition,
    is_identifier,
    parse_literal,
)
from helpers.machines import random_machine


def striker() -> Machine:
    return Machine(
        name="Striker", initial="Search", platform="soccer",
        states=[
            State("Search", 369, 503, actions=[Action("SearchObject")],
                  transitions=[Transition("Known", "GoTo", "robot.ballknown")]),
            State("Kick", 804, 455, actions=[Action("Kick")],
                  transitions=[Transition("Unknown", "Search", "!robot.ballknown")]),
            State("GoTo", 506, 709, actions=[Action("GoToPose")],
                  transitions=[Transition("Close", "Kick", "robot.ball.distance < threshold")]),
        ],
    )


def nested() -> Machine:
    m = striker()
    m.add_state(State("Play", 0, 0, w=400, h=300, initial="P2",
                      children=[State("P1", -10, 5, transitions=[Transition("Out", "Kick")]),
                                State("P2", 10, 5, children=[State("Deep", 12, 7)])]))
    m.add_transition("Search", Transition("IntoPlay", "Deep", "robot.go"))
    return m


def test_identifiers_and_literals():
    assert is_identifier("_a9") and is_identifier("SearchBallState")
    assert not any(is_identifier(t) for t in ("", "9a", "a-b", "a b", "ä", "a\n"))
    assert parse_literal(" 0.3 ") == 0.3 and parse_literal("5") == 5
    assert parse_literal("true") is True and parse_literal("false") is False
    for bad in ("nan", "inf", "robot.x", ""):
        with pytest.raises(ModelError):
            parse_literal(bad)
    assert Constant("k", "-2").value == -2


def test_equality_ignores_source_positions():
    a, b = striker(), striker()
    a.states[0].source = Source(3, 4, {"id": (3, 12)})
    a.states[0].transitions[0].source = Source(9, 1)
    assert a == b


def test_queries_on_nested_machine():
    m = nested()
    assert [s.id for s in m.all_states()] == ["Search", "Kick", "GoTo", "Play", "P1", "P2",
                                              "Deep"]
    assert [s.id for s in m.ancestors("Deep")] == ["Play", "P2", "Deep"]
    assert m.parent_of("Deep").id == "P2" and m.parent_of("Play") is None
    assert m.state("Play").initial_child.id == "P2"
    assert m.state("P2").initial_child.id == "Deep"  # no initial: the first child
    assert m.initial_state.id == "Search"
    assert m.transition("Out")[0].id == "P1"
    assert m.unique_id("State") == "State" and m.unique_id("Kick") == "Kick1"
    with pytest.raises(ModelError, match="no state 'Nope'"):
        m.state("Nope")
    with pytest.raises(ModelError, match="no transition"):
        m.transition("Nope")


def test_add_state_top_level_and_nested_and_refusals():
    m = nested()
    m.add_state(State("New", 1, 2), index=0)
    assert m.states[0].id == "New"
    m.add_state(State("Child"), parent_id="Kick")
    assert m.state("Kick").is_composite and m.parent_of("Child").id == "Kick"
    before = copy.deepcopy(m)
    for bad, match in [(State("Deep"), "already exists"), (State("9x"), "not a valid"),
                       (State("Y", children=[State("Y")]), "already exists"),
                       (State("Z", transitions=[Transition("Close")]), "transition"),
                       (State("Z", transitions=[Transition("a b")]), "not a valid")]:
        with pytest.raises(ModelError, match=match):
            m.add_state(bad)
    with pytest.raises(ModelError):
        m.add_state(State("Q"), parent_id="Nope")
    assert m == before  # every refusal changed nothing


def test_remove_state_removes_incoming_transitions_and_restores_exactly():
    m = nested()
    original = copy.deepcopy(m)
    record = m.remove_state("Kick")
    assert m.find_state("Kick") is None
    assert m.find_transition("Close") is None and m.find_transition("Out") is None
    assert m.find_transition("Unknown") is None  # went with its state
    m.restore_state(record)
    assert m == original
    # Removing a composite removes the transitions into any of its states.
    record = m.remove_state("Play")
    assert m.find_transition("IntoPlay") is None
    m.restore_state(record)
    assert m == original


def test_remove_initial_states_and_restore():
    m = nested()
    original = copy.deepcopy(m)
    record = m.remove_state("Search")
    assert m.initial is None and m.initial_state.id == "Kick"
    m.restore_state(record)
    assert m == original
    record = m.remove_state("P2")
    assert m.state("Play").initial is None
    m.restore_state(record)
    assert m == original


def test_remove_state_with_several_incoming_from_one_source_restores_order():
    m = Machine(states=[State("A", transitions=[Transition("T1", "B"), Transition("T2", "A"),
                                                Transition("T3", "B")]), State("B")])
    original = copy.deepcopy(m)
    m.restore_state(m.remove_state("B"))
    assert m == original


def test_rename_state_retargets_transitions_and_initials():
    m = nested()
    m.rename_state("Kick", "KickBall")
    assert m.transition("Close")[1].target == "KickBall"
    assert m.transition("Out")[1].target == "KickBall"
    m.rename_state("Search", "Look")
    assert m.initial == "Look" and m.transition("Unknown")[1].target == "Look"
    m.rename_state("P2", "Phase2")
    assert m.state("Play").initial == "Phase2"
    m.rename_state("Look", "Look")  # no-op
    with pytest.raises(ModelError, match="already exists"):
        m.rename_state("Look", "Deep")
    with pytest.raises(ModelError, match="not a valid"):
        m.rename_state("Look", "look around")


def test_rename_transition():
    m = striker()
    m.rename_transition("Known", "BallKnownT")
    assert m.states[0].transitions[0].id == "BallKnownT"
    with pytest.raises(ModelError, match="already exists"):
        m.rename_transition("BallKnownT", "Close")
    with pytest.raises(ModelError, match="not a valid"):
        m.rename_transition("BallKnownT", "")


def test_add_remove_reorder_transitions():
    m = striker()
    m.add_transition("Search", Transition("Timeout", "Kick", "robot.t > 3"))
    m.add_transition("Search", Transition("Stay", None, ""))
    assert [t.id for t in m.state("Search").transitions] == ["Known", "Timeout", "Stay"]
    old = m.move_transition("Stay", 0)
    assert old == 2 and [t.id for t in m.state("Search").transitions] == ["Stay", "Known",
                                                                           "Timeout"]
    m.move_transition("Stay", old)
    source, index, t = m.remove_transition("Timeout")
    assert (source, index, t.id) == ("Search", 1, "Timeout")
    m.add_transition(source, t, index)
    assert [t.id for t in m.state("Search").transitions] == ["Known", "Timeout", "Stay"]
    for bad, match in [(Transition("Known"), "already exists"),
                       (Transition("X", "Nowhere"), "no state"),
                       (Transition("1x"), "not a valid")]:
        with pytest.raises(ModelError, match=match):
            m.add_transition("Search", bad)
    with pytest.raises(ModelError, match="out of range"):
        m.move_transition("Known", 3)


def test_set_target_and_condition():
    m = striker()
    assert m.set_transition_target("Known", None) == "GoTo"
    assert m.transition("Known")[1].target is None
    with pytest.raises(ModelError):
        m.set_transition_target("Known", "Nowhere")
    assert m.set_condition("Known", "x < 1", "cpp") == ("robot.ballknown", None)
    assert (m.transition("Known")[1].cond, m.transition("Known")[1].lang) == ("x < 1", "cpp")


def test_set_initial_of_machine_and_composite():
    m = nested()
    assert m.set_initial("Kick") == "Search" and m.initial_state.id == "Kick"
    assert m.set_initial(None) == "Kick" and m.initial_state.id == "Search"
    assert m.set_initial("P1") == "P2" and m.state("Play").initial_child.id == "P1"
    assert m.set_initial("P1", "Play") == "P1"
    with pytest.raises(ModelError, match="not a child"):
        m.set_initial("Deep", "Play")
    with pytest.raises(ModelError):
        m.set_initial("Nope")


def test_move_moves_children_and_resize():
    m = nested()
    assert m.move_state("Play", 100, 50) == (0, 0)
    assert (m.state("P1").x, m.state("P1").y) == (90, 55)
    assert (m.state("Deep").x, m.state("Deep").y) == (112, 57)
    assert m.resize_state("Play", 500, 320) == (400, 300)
    assert (m.state("Play").w, m.state("Play").h) == (500, 320)


def test_reparent_into_and_out_of_composites():
    m = nested()
    assert m.reparent_state("GoTo", "Play", 0) == (None, 2)
    assert m.parent_of("GoTo").id == "Play" and m.state("Play").children[0].id == "GoTo"
    assert m.transition("Known")[1].target == "GoTo"  # transitions keep their targets
    assert m.reparent_state("GoTo", None, 2) == ("Play", 0)
    assert m == nested()
    # Out of a composite whose initial it was: the composite falls back to its first child.
    m.reparent_state("P2", None)
    assert m.state("Play").initial is None and m.states[-1].id == "P2"
    # Into a composite: it can no longer be the machine's initial state.
    m.reparent_state("Search", "Play")
    assert m.initial is None
    with pytest.raises(ModelError, match="into itself"):
        m.reparent_state("Play", "Play")
    with pytest.raises(ModelError, match="into itself or its own descendant"):
        m.reparent_state("P2", "Deep")
    with pytest.raises(ModelError):
        m.reparent_state("Play", "Nope")


def test_actions_add_remove_reorder_replace():
    m = striker()
    assert m.add_action("Search", "TurnHead") == 1
    assert m.add_action("Search", "Wait", 0) == 0
    assert m.add_action("Search", "Beep", 99) == 3  # clamped to the end
    assert [a.id for a in m.state("Search").actions] == ["Wait", "SearchObject", "TurnHead",
                                                         "Beep"]
    m.move_action("Search", 0, 3)
    assert [a.id for a in m.state("Search").actions] == ["SearchObject", "TurnHead", "Beep",
                                                         "Wait"]
    assert m.remove_action("Search", 2).id == "Beep"
    assert m.set_action("Search", 0, "Look") == "SearchObject"
    assert [a.id for a in m.state("Search").actions] == ["Look", "TurnHead", "Wait"]
    with pytest.raises(ModelError, match="position 9"):
        m.remove_action("Search", 8)
    with pytest.raises(ModelError, match="out of range"):
        m.move_action("Search", 0, 3)
    with pytest.raises(ModelError, match="not a valid"):
        m.add_action("Search", "go now")
    with pytest.raises(ModelError, match="not a valid"):
        m.set_action("Search", 0, "")


def test_constants_and_machine_attributes():
    m = striker()
    assert m.set_constant("threshold", "0.3") is None
    assert m.set_constant("threshold", "0.5") == "0.3"
    assert m.constants == [Constant("threshold", "0.5")]
    with pytest.raises(ModelError):
        m.set_constant("threshold", "robot.x")
    with pytest.raises(ModelError):
        m.set_constant("a b", "1")
    assert m.remove_constant("threshold") == (0, Constant("threshold", "0.5"))
    with pytest.raises(ModelError):
        m.remove_constant("threshold")
    assert m.set_name("Goalie") == "Striker" and m.name == "Goalie"
    assert m.set_platform(None) == "soccer" and m.platform is None
    with pytest.raises(ModelError, match="blank"):
        m.set_platform("  ")


def test_walks_are_depth_first_in_document_order():
    def reference(states):  # the definition, recursively
        for s in states:
            yield s
            yield from reference(s.children)

    m = random_machine(random.Random(7), n_states=300, nested=True)
    assert any(s.children for s in m.states)
    assert [s.id for s in m.all_states()] == [s.id for s in reference(m.states)]
    for top in m.states:
        assert [s.id for s in top.walk()] == [s.id for s in reference([top])]
    assert [t.id for _, t in m.all_transitions()] == \
        [t.id for s in reference(m.states) for t in s.transitions]


@pytest.mark.parametrize("text", ["007", "00.5", "1_000", "\u0663", "nan", "inf", "0x10", "1e999"])
def test_constant_literals_every_back_end_reads_alike_only(text):
    with pytest.raises(ModelError):
        parse_literal(text)


@pytest.mark.parametrize(("text", "value"), [("3", 3), ("-0.25", -0.25), ("1e3", 1000.0),
                                             (".5", 0.5), ("0", 0), ("true", True)])
def test_constant_literals(text, value):
    assert parse_literal(text) == value and type(parse_literal(text)) is type(value)


@pytest.mark.parametrize("seed", range(4))
def test_parent_of_every_state_is_the_one_its_ancestors_end_in(seed):
    m = random_machine(random.Random(seed), n_states=120)
    for state in m.all_states():
        chain = m.ancestors(state.id)
        assert chain[-1] is state
        assert m.parent_of(state.id) is (chain[-2] if len(chain) > 1 else None)
        assert (m.parent_of(state.id) is None) == any(s is state for s in m.states)
    assert m.parent_of("NoSuchState") is None
