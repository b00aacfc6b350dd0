"""Each structural rule of the checker, with its code, element and position."""

from pathlib import Path

from fsc.checker import RULES, check, reachable_states
from fsc.diagnostics import Severity
from fsc.io.fsc_format import read_fsc, read_fsc_bytes
from fsc.model import Action, Constant, Machine, State, Transition

DATA = Path(__file__).parent.parent / "data"


# The structural rules tested here; condition and action rules (fsc.conditions) have their own
# tests, so their diagnostics are left out of these comparisons.
STRUCTURAL = {"no-states", "invalid-id", "duplicate-id", "unknown-target", "unknown-initial",
              "initial-on-atomic", "bad-constant", "targetless-transition",
              "shadowed-transition", "unreachable-state", "no-kick"}


def structural(diagnostics):
    return [d for d in diagnostics if d.code in STRUCTURAL]


def codes(diagnostics):
    return sorted((d.code, d.element, d.severity.value) for d in structural(diagnostics))


def design(body: str, root_attributes: str = "") -> tuple[Machine, list]:
    text = ('<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"'
            f'{root_attributes}>\n{body}</scxml>\n')
    loaded = read_fsc_bytes(text.encode(), file="d.fsc")
    return loaded.machine, structural(check(loaded.machine, file="d.fsc"))


def test_figure3_warnings_exactly():
    path = DATA / "figure3.fsc"
    found = structural(check(read_fsc(path).machine, file=str(path)))
    assert codes(found) == [
        ("targetless-transition", "BallKnownT", "warning"),
        ("unreachable-state", "GoToBallState", "warning"),
        ("unreachable-state", "KickState", "warning"),
    ]
    unreachable = next(d for d in found if d.element == "GoToBallState")
    assert (unreachable.file, unreachable.line, unreachable.column) == (str(path), 12, 3)
    assert unreachable.format().startswith(f"{path}:12:3: warning: state 'GoToBallState'")


def test_clean_designs_have_no_diagnostics():
    for name in ("flat.fsc",):
        assert structural(check(read_fsc(DATA / name).machine)) == []


def test_no_states():
    m, found = design("")
    assert codes(found) == [("no-states", None, "error")]
    assert (found[0].line, found[0].column) == (1, 1)


def test_invalid_and_missing_ids():
    m, found = design('<datamodel><data id="2x" expr="1"/></datamodel>\n'
                      '<state id="A">\n'
                      '  <transition id="bad-id" target="A" cond="c"/>\n'
                      '  <action id="Go Now"/>\n'
                      '</state>\n<state/>\n<state id="9lives"/>\n')
    assert [(d.code, d.element, d.line) for d in found if d.code == "invalid-id"] == [
        ("invalid-id", None, 2),
        ("invalid-id", "bad-id", 4),
        ("invalid-id", "A", 5),
        ("invalid-id", "", 7),
        ("invalid-id", "9lives", 8),
    ]
    missing = next(d for d in found if d.element == "")
    assert missing.message == "state without an id"
    bad = next(d for d in found if d.element == "bad-id")
    assert bad.column == 19  # the id's value, not the element


def test_duplicate_ids_of_states_transitions_and_constants():
    m, found = design('<datamodel><data id="k" expr="1"/><data id="k" expr="2"/></datamodel>\n'
                      '<state id="A"><transition id="T" cond="c" target="B"/></state>\n'
                      '<state id="B"><transition id="T" target="A"/>\n'
                      '  <state id="A"/>\n'
                      '</state>\n')
    dups = [d for d in found if d.code == "duplicate-id"]
    assert [(d.element, d.line) for d in dups] == [(None, 2), ("T", 4), ("A", 5)]
    assert "first defined on line 3" in dups[2].message


def test_unknown_target_points_at_the_target_attribute():
    m, found = design('<state id="A">\n  <transition id="T" cond="c" target="Nowhere"/>\n'
                      '</state>\n')
    assert codes(found) == [("unknown-target", "T", "error")]
    assert (found[0].line, found[0].column) == (3, 39)


def test_unknown_initial_of_machine_and_composite():
    _, found = design('<state id="A"/>\n', ' initial="Z"')
    assert codes(found) == [("unknown-initial", None, "error")]
    assert "not a state" in found[0].message
    assert (found[0].line, found[0].column) == (1, 71)
    _, found = design('<state id="A"><state id="B"/></state>\n', ' initial="B"')
    assert codes(found) == [("unknown-initial", None, "error")]
    assert "top-level" in found[0].message
    _, found = design('<state id="A" initial="C"><state id="B"/></state>\n<state id="C"/>\n')
    assert ("unknown-initial", "A", "error") in codes(found)
    _, found = design('<state id="A" initial="A"/>\n')
    assert codes(found) == [("initial-on-atomic", "A", "warning")]


def test_bad_constant():
    _, found = design('<datamodel><data id="k" expr="robot.x"/></datamodel><state id="A"/>\n')
    assert codes(found) == [("bad-constant", None, "error")]
    assert "k" in found[0].message


def test_targetless_and_shadowed_transitions():
    _, found = design('<state id="A">\n'
                      '  <transition id="Stay" cond="robot.a"/>\n'
                      '  <transition id="Always" target="A"/>\n'
                      '  <transition id="Never1" cond="robot.b" target="A"/>\n'
                      '  <transition id="Never2" cond="" target="A"/>\n'
                      '  <transition id="RawIsNotEmpty" cond="" lang="cpp" target="A"/>\n'
                      '</state>\n'
                      '<state id="B">\n'
                      '  <transition id="Blank" cond="   " target="A"/>\n'
                      '  <transition id="AfterBlank" cond="robot.c" target="A"/>\n'
                      '</state>\n')
    assert codes(found) == [
        ("shadowed-transition", "AfterBlank", "warning"),
        ("shadowed-transition", "Never1", "warning"),
        ("shadowed-transition", "Never2", "warning"),
        ("shadowed-transition", "RawIsNotEmpty", "warning"),
        ("targetless-transition", "Stay", "warning"),
        ("unreachable-state", "B", "warning"),
    ]
    never = next(d for d in found if d.element == "Never1")
    assert "'Always'" in never.message and never.line == 5


def test_unreachable_with_hierarchy():
    m = read_fsc(DATA / "nested.fsc").machine
    assert reachable_states(m) == m.state_ids()
    # Without the transition into it, Defend can only be reached... not at all.
    m.remove_transition("LostBall")
    found = check(m)
    assert codes(found) == [("targetless-transition", "Wait", "warning"),
                            ("unreachable-state", "Defend", "warning")]
    # A composite that is unreachable gets one warning, not one per child.
    m2 = Machine(states=[State("A"), State("B", children=[State("B1"), State("B2")])])
    assert codes(check(m2)) == [("unreachable-state", "B", "warning")]
    # Entering a composite enters its initial child; the other child needs a transition.
    m3 = Machine(states=[State("A", transitions=[Transition("T", "B")]),
                         State("B", initial="B2", children=[State("B1"), State("B2")])])
    assert codes(check(m3)) == [("unreachable-state", "B1", "warning")]
    # A transition to a nested state makes its ancestors active too.
    m4 = Machine(states=[State("A", transitions=[Transition("T", "C1")]),
                         State("C", children=[State("C0"), State("C1", transitions=[
                             Transition("U", "C0")])])])
    assert codes(check(m4)) == []


def test_diagnostics_without_a_file_have_no_positions():
    m = Machine(states=[State("A", actions=[Action("x y")],
                              transitions=[Transition("T", "Q")])],
                constants=[Constant("c", "1")])
    found = structural(check(m))
    assert codes(found) == [("invalid-id", "A", "error"), ("unknown-target", "T", "error")]
    assert all(d.line is None and d.file is None for d in found)
    assert all(d.severity is Severity.ERROR for d in found)


def test_rules_are_a_list_that_can_be_extended():
    def rule_no_kick(ctx):
        for state in ctx.machine.all_states():
            if any(a.id == "Kick" for a in state.actions):
                yield from ()
                return
        from fsc.diagnostics import note
        yield note("nobody kicks", code="no-kick")

    RULES.append(rule_no_kick)
    try:
        assert codes(check(Machine(states=[State("A")]))) == [("no-kick", None, "note")]
    finally:
        RULES.remove(rule_no_kick)
