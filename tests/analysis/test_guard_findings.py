"""One hand-built design per finding of the guard analysis, with the exact diagnostics."""

from __future__ import annotations

from textwrap import dedent

import pytest

from fsc.analysis import analyse_chain, check, equivalent
from fsc.analysis.guards import Guard
from fsc.checker import check as check_without_solver
from fsc.conditions.context import ConditionContext
from fsc.conditions.evaluate import evaluate
from fsc.conditions.parser import parse_condition
from fsc.io.fsc_format import read_fsc_bytes
from fsc.platform.profile import parse_profile

SOLVER_CODES = {"dead-transition", "shadowed-transition", "overlapping-transitions",
                "stuck-state", "unreachable-state", "opaque-condition", "guard-unknown"}

PROFILE = parse_profile(dedent("""\
    name = "probe"
    [robot]
    seen = "bool"
    near = "bool"
    count = "int"
    p = "int"
    q = "int"
    level = "float"
    x = "float"
    y = "float"
    [constants]
    limit = { type = "int", value = 3 }
    close = { type = "float", value = 0.3 }
    [functions.heading]
    params = ["float"]
    returns = "float"
    [actions]
    Wait = "wait"
    """))


def design(body: str, constants: str = ""):
    text = ('<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A">\n'
            f'{constants}{body}</scxml>\n')
    return read_fsc_bytes(text.encode(), file="d.fsc").machine


def findings(body: str, constants: str = "", profile=PROFILE, **kw):
    machine = design(body, constants)
    return [(d.code, d.element, d.message) for d in
            check(machine, profile=profile, file="d.fsc", **kw) if d.code in SOLVER_CODES]


def state(state_id: str, *transitions: tuple[str, str, str]) -> str:
    lines = [f'  <state id="{state_id}">']
    for tid, cond, target in transitions:
        cond = cond.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
        lines.append(f'    <transition id="{tid}" cond="{cond}" target="{target}"/>')
    lines.append("  </state>")
    return "\n".join(lines) + "\n"


# ---- dead ------------------------------------------------------------------------------------


def test_dead_guard_is_a_warning_at_its_line():
    machine = design(state("A", ("Never", "robot.x > 2 && robot.x < 1", "A")))
    found = [d for d in check(machine, profile=PROFILE, file="d.fsc")
             if d.code in SOLVER_CODES]
    assert [(d.format(), d.element) for d in found] == [
        ("d.fsc:2:3: warning: state 'A' is stuck: none of its transitions ('Never') can ever "
         "be true", "A"),
        ("d.fsc:3:5: warning: transition 'Never' of state 'A' can never fire: its condition "
         "is never true", "Never"),
    ]
    assert found[0].related == ("Never",)


def test_int_and_float_boundaries_differ():
    body = state("A", ("IntGap", "robot.count > 2 && robot.count < 3", "A"),
                 ("FloatGap", "robot.level > 2 && robot.level < 3", "A"))
    assert findings(body) == [
        ("dead-transition", "IntGap",
         "transition 'IntGap' of state 'A' can never fire: its condition is never true"),
    ]


def test_abs_min_max_and_constants():
    body = state("A",
                 ("AbsNegative", "abs(robot.x) < 0", "A"),
                 ("MaxBelow", "max(robot.x, robot.y) < robot.x", "A"),
                 ("MinAbove", "min(robot.count, limit) > 3", "A"),
                 ("ConstGap", "robot.count > limit && robot.count < 4", "A"),
                 ("FloatConst", "robot.level < close && robot.level > 0.3", "A"),
                 ("Fine", "min(robot.x, robot.y) < close", "A"))
    assert [(code, element) for code, element, _ in findings(body)] == [
        ("dead-transition", "AbsNegative"), ("dead-transition", "MaxBelow"),
        ("dead-transition", "MinAbove"), ("dead-transition", "ConstGap"),
        ("dead-transition", "FloatConst"),
    ]


def test_c_modulo_and_division_by_zero():
    body = state("A",
                 # C's % keeps the sign of the dividend: -3 % 2 is -1, never 1
                 ("NegativeOdd", "robot.count < 0 && robot.count % 2 == 1", "A"),
                 # the division errors first when the divisor is 0: never true without an error
                 ("ZeroDivisor", "1 / robot.x > 2 && robot.x == 0", "A"),
                 # short-circuit: the division is never evaluated at 0, so this can fire
                 ("Guarded", "robot.x != 0 && 1 / robot.x > 2", "A"),
                 ("Odd", "robot.count % 2 == -1", "A"))
    assert [(code, element) for code, element, _ in findings(body, )
            if code != "overlapping-transitions"] == [
        ("dead-transition", "NegativeOdd"), ("dead-transition", "ZeroDivisor")]


# ---- shadowed --------------------------------------------------------------------------------


def test_shadowed_by_two_earlier_guards_together_names_a_minimal_set():
    body = state("A",
                 ("Redundant", "robot.seen && robot.x > 3", "A"),
                 ("Low", "robot.x <= 1", "A"),
                 ("High", "robot.x > 1", "A"),
                 ("Seen", "robot.seen", "A"))
    shadowed = [f for f in findings(body) if f[0] == "shadowed-transition"]
    assert shadowed == [
        ("shadowed-transition", "Seen",
         "transition 'Seen' of state 'A' can never fire: whenever it is true, one of the "
         "earlier transitions 'Low', 'High' is taken first"),
    ]
    machine = design(body)
    diagnostic = next(d for d in check(machine, profile=PROFILE)
                      if d.code == "shadowed-transition")
    assert diagnostic.related == ("Low", "High")


def test_shadowed_at_an_int_boundary_but_not_at_a_float_one():
    body = state("A", ("Below", "robot.count <= 2", "A"), ("Above", "robot.count >= 3", "A"),
                 ("Between", "robot.count > 1 && robot.count < 4", "A"))
    assert ("shadowed-transition", "Between") in [(c, e) for c, e, _ in findings(body)]
    floats = state("A", ("Below", "robot.level <= 2", "A"), ("Above", "robot.level >= 3", "A"),
                   ("Between", "robot.level > 1 && robot.level < 4", "A"))
    assert "shadowed-transition" not in [c for c, _, _ in findings(floats)]


def test_after_an_unconditional_transition_as_the_structural_rule_says():
    body = state("A", ("Always", "", "A"), ("Later", "robot.seen", "A"))
    assert [f for f in findings(body) if f[0] == "shadowed-transition"] == [
        ("shadowed-transition", "Later",
         "transition 'Later' of state 'A' can never fire: the earlier transition 'Always' "
         "has no condition and is always taken first"),
    ]
    # without the solver, the checker's own rule says the same under the same code
    plain = [d.code for d in check_without_solver(design(body), profile=PROFILE)]
    assert "shadowed-transition" in plain


def test_an_ancestor_transition_is_shadowed_only_if_shadowed_in_every_child():
    body = dedent("""\
        <state id="A" initial="A1">
          <state id="A1">
            <transition id="Own1" cond="robot.seen" target="A2"/>
          </state>
          <state id="A2">
            <transition id="Own2" cond="robot.near" target="A1"/>
          </state>
          <transition id="Out" cond="robot.seen &amp;&amp; robot.near" target="B"/>
          <transition id="Out2" cond="robot.seen" target="B"/>
        </state>
        <state id="B"/>
        """)
    found = [(c, e, m) for c, e, m in findings(body) if c != "overlapping-transitions"]
    # Out (seen && near) is covered by Own1 in A1 and by Own2 in A2; Out2 (seen) fires in A2
    assert found == [
        ("shadowed-transition", "Out",
         "transition 'Out' of state 'A' can never fire: whenever it is true, one of the "
         "earlier transitions 'Own1', 'Own2' is taken first in every state inside 'A'"),
    ]
    body2 = body.replace('cond="robot.near" target="A1"', 'cond="robot.seen" target="A1"')
    found2 = [(c, e) for c, e, _ in findings(body2) if c == "shadowed-transition"]
    assert found2 == [("shadowed-transition", "Out"), ("shadowed-transition", "Out2")]


# ---- overlap, witness ------------------------------------------------------------------------


def test_overlap_is_a_note_with_a_witness_that_makes_both_true():
    body = state("A", ("Seen", "robot.seen", "A"),
                 ("Close", "robot.x < 0.2 && robot.x > 0.1", "A"))
    machine = design(body)
    [overlap] = [d for d in check(machine, profile=PROFILE, file="d.fsc")
                 if d.code == "overlapping-transitions"]
    assert overlap.severity == "note"
    assert (overlap.element, overlap.related) == ("Close", ("Seen",))
    witness = dict(overlap.witness)
    assert set(witness) == {"robot.seen", "robot.x"}
    assert witness["robot.seen"] is True and 0.1 < witness["robot.x"] < 0.2
    assert overlap.message.startswith(
        "transitions 'Seen' and 'Close' are both true when robot.seen = true, robot.x = ")
    assert overlap.message.endswith(": 'Seen' is taken, by priority")


def test_exclusive_guards_do_not_overlap():
    body = state("A", ("Low", "robot.x < 1", "A"), ("High", "robot.x >= 1", "A"))
    assert findings(body) == []


def test_a_witness_that_needs_a_platform_function_says_what_it_assumes():
    body = state("A", ("Turned", "heading(robot.x) > 1", "A"), ("Seen", "robot.seen", "A"))
    [(code, _, message)] = findings(body)
    assert code == "overlapping-transitions"
    assert "(assuming heading(robot.x) = " in message


def test_platform_functions_are_uninterpreted_but_consistent():
    body = state("A", ("Turned", "heading(robot.x) > 1", "A"),
                 ("Same", "heading(robot.x) > 2", "A"),
                 ("Either", "heading(robot.y) > 1 || heading(robot.y) <= 1", "A"))
    codes = [(c, e) for c, e, _ in findings(body) if c != "overlapping-transitions"]
    assert codes == [("shadowed-transition", "Same")]


# ---- stuck, unreachable ----------------------------------------------------------------------


def test_unreachable_through_a_shadowed_transition():
    body = (state("A", ("Go", "robot.seen || !robot.seen", "C"), ("ToB", "robot.near", "B"))
            + state("B", ("Back", "robot.near", "A")) + state("C", ("Home", "robot.seen", "A")))
    assert [f for f in findings(body) if f[0] != "overlapping-transitions"] == [
        ("shadowed-transition", "ToB",
         "transition 'ToB' of state 'A' can never fire: whenever it is true, the earlier "
         "transition 'Go' is taken first"),
        ("unreachable-state", "B",
         "state 'B' is unreachable: every way to it from the initial state 'A' goes through "
         "a transition that can never fire: 'ToB' (shadowed)"),
    ]


def test_a_state_without_transitions_is_not_stuck():
    assert findings(state("A")) == []


# ---- raw code and time limits ----------------------------------------------------------------


def test_raw_code_is_opaque_and_claims_nothing_about_its_value():
    body = dedent("""\
        <state id="A">
          <transition id="Raw" cond="std::rand() &gt; 3" lang="cpp" target="A"/>
          <transition id="After" cond="robot.seen" target="A"/>
          <transition id="Dead" cond="robot.seen &amp;&amp; !robot.seen" target="A"/>
        </state>
        """)
    assert findings(body) == [
        ("opaque-condition", "Raw", "transition 'Raw' of state 'A' is raw cpp code: the guard "
         "analysis cannot see into it and assumes it may be true or false"),
        ("dead-transition", "Dead",
         "transition 'Dead' of state 'A' can never fire: its condition is never true"),
    ]


def test_raw_code_after_an_unconditional_transition_is_still_shadowed():
    body = dedent("""\
        <state id="A">
          <transition id="Always" target="A"/>
          <transition id="Raw" cond="go()" lang="cpp" target="A"/>
        </state>
        """)
    assert [(c, e) for c, e, _ in findings(body)] == [
        ("opaque-condition", "Raw"), ("shadowed-transition", "Raw")]


def test_a_query_out_of_time_is_unknown_never_a_claim():
    # Fermat's last theorem for cubes: nonlinear integer arithmetic, beyond any solver
    fermat = ("robot.p > 0 && robot.q > 0 && robot.count > 0 && robot.p * robot.p * robot.p "
              "+ robot.q * robot.q * robot.q == robot.count * robot.count * robot.count")
    body = state("A", ("Hard", fermat, "A"))
    found = findings(body, timeout_ms=20)
    assert [(c, e) for c, e, _ in found] == [("guard-unknown", "Hard")]
    assert found[0][2] == ("transition 'Hard' of state 'A': the solver ran out of time; "
                           "nothing is claimed about whether it can fire")


def test_conditions_with_errors_are_left_to_the_checker():
    body = state("A", ("Broken", "robot.nothere > 1", "A"), ("Seen", "robot.seen", "A"))
    assert findings(body) == []


def test_no_solver_keeps_the_old_checks_only():
    body = state("A", ("Never", "robot.x > 2 && robot.x < 1", "A"))
    assert findings(body, solver=False) == []


# ---- without a platform ----------------------------------------------------------------------


def test_without_a_platform_fields_take_their_sort_from_their_use():
    body = state("A", ("Flag", "robot.a && robot.b > 2", "A"),
                 ("Dead", "robot.b > 2 && robot.b < 1", "A"),
                 ("Mixed", "robot.a > 1", "A"))  # robot.a: a bool above, a number here
    assert [(c, e) for c, e, _ in findings(body, profile=None)
            if c != "overlapping-transitions"] == [("dead-transition", "Dead")]


# ---- the chain API and equivalence -----------------------------------------------------------


def test_chain_results_are_cached_by_condition_text():
    from fsc.analysis import CHAIN_CACHE, analyse_design

    machine = design(state("A", ("One", "robot.seen", "A"), ("Two", "robot.near", "A"))
                     + state("B", ("Three", "robot.x > 1", "A")))
    CHAIN_CACHE.clear()
    first = analyse_design(machine, PROFILE)
    again = analyse_design(machine, PROFILE)
    assert (first.solved, again.solved) == (2, 0)
    machine.set_condition("Three", "robot.x > 2")
    edited = analyse_design(machine, PROFILE)
    assert (edited.chains, edited.solved) == (2, 1)


def test_analyse_chain_reports_indices():
    ctx = ConditionContext.typed({"x": "float"})
    result = analyse_chain([Guard("robot.x < 1"), Guard("robot.x >= 1"), Guard("robot.x > 5")],
                           ctx)
    assert [v.status for v in result.verdicts] == ["fires", "fires", "shadowed"]
    assert result.verdicts[2].cover == (1,)
    assert [(o.first, o.second) for o in result.overlaps] == []


@pytest.mark.parametrize(("a", "b", "same"), [
    ("robot.x > 1 && robot.seen", "robot.seen && 1 < robot.x", True),
    ("!(robot.x <= 1)", "robot.x > 1", True),
    ("robot.count > 2", "robot.count >= 3", True),
    ("robot.level > 2", "robot.level >= 3", False),
    ("", "robot.seen || !robot.seen", True),
])
def test_equivalent(a, b, same):
    ctx = ConditionContext.for_design(None, PROFILE)
    verdict = equivalent(a, b, ctx)
    assert verdict.proved is same
    if not same:
        robot = {name.removeprefix("robot."): v for name, v in verdict.witness}
        assert evaluate(parse_condition(a), robot, ctx) != evaluate(parse_condition(b), robot,
                                                                    ctx)


def test_equivalent_of_raw_or_broken_text_is_unknown():
    assert equivalent("robot.seen", "robot.nothere", ConditionContext.for_design(None, PROFILE)
                      ).proved is None


# ---- time ------------------------------------------------------------------------------------


def test_time_guards():
    body = state("A",
                 ("Never", "state.time > 2 && state.time < 1", "A"),
                 ("Negative", "state.time < 0", "A"),
                 ("NoStepBetween", "state.steps > 2 && state.steps < 3", "A"),
                 ("Later", "state.time > 2", "A"),
                 ("Steps", "state.steps >= 3", "A"))
    assert [(c, e) for c, e, _ in findings(body)] == [
        ("dead-transition", "Never"), ("dead-transition", "Negative"),
        ("dead-transition", "NoStepBetween"), ("overlapping-transitions", "Steps")]
    [overlap] = [d for d in check(design(body), profile=PROFILE)
                 if d.code == "overlapping-transitions"]
    witness = dict(overlap.witness)
    assert witness["state.time"] > 2 and witness["state.steps"] >= 3
    assert isinstance(witness["state.steps"], int)


def test_an_outer_state_was_entered_no_later_than_the_states_inside_it():
    body = dedent("""\
        <state id="A" initial="A1">
          <state id="A1">
            <transition id="Soon" cond="state.time &lt; 1" target="A1"/>
          </state>
          <transition id="Sooner" cond="state.time &lt; 0.5" target="B"/>
          <transition id="Late" cond="state.time &gt; 3" target="B"/>
        </state>
        <state id="B"/>
        """)
    found = findings(body)
    # A's time < 0.5 means A1's time < 0.5 too, so 'Soon' is taken first; A's time > 3 is not
    assert [(c, e) for c, e, _ in found] == [
        ("shadowed-transition", "Sooner"), ("overlapping-transitions", "Late")]
    assert found[1][2].startswith("transitions 'Soon' and 'Late' (in state 'A1') are both "
                                  "true when state.time = ")
    [overlap] = [d for d in check(design(body), profile=PROFILE)
                 if d.code == "overlapping-transitions"]
    witness = dict(overlap.witness)
    assert witness["state.time"] < 1 and witness["state.time@A"] > 3
    assert ", state.time of A = " in found[1][2]


def test_transition_findings_while_typing_solve_only_the_edited_state():
    from fsc.analysis import CHAIN_CACHE, transition_findings

    machine = design(state("A", ("Low", "robot.x <= 1", "A"), ("High", "robot.x > 1", "B"))
                     + state("B", ("Back", "robot.seen", "A")))
    CHAIN_CACHE.clear()
    typed = transition_findings(machine, PROFILE, "High", "robot.x < 0.5")
    assert [(f.code, f.element, f.related) for f in typed] == [
        ("shadowed-transition", "High", ("Low",))]
    assert CHAIN_CACHE.misses == 1 and len(CHAIN_CACHE) == 1  # state B was not looked at
    assert machine.find_transition("High")[1].cond == "robot.x > 1"  # the model is untouched
    assert transition_findings(machine, PROFILE, "High", "robot.x > 1") == []
    assert transition_findings(machine, PROFILE, "Nope", "true") == []


# ---- ranges ----------------------------------------------------------------------------------

RANGED = parse_profile(dedent("""\
    name = "ranged"
    [robot]
    distance = { type = "float", min = 0.0, max = 12.0 }
    battery = { type = "int", min = 0, max = 100 }
    seen = "bool"
    """))


def test_profile_ranges_bound_the_fields():
    body = state("A",
                 ("Negative", "robot.distance < 0", "A"),
                 ("TooFull", "robot.battery > 100", "A"),
                 ("Empty", "robot.battery <= 0 && robot.seen", "A"),
                 ("Far", "robot.distance >= 12 && robot.battery == 0", "A"))
    found = [(c, e) for c, e, _ in findings(body, profile=RANGED)]
    # at the range's ends the guards can still be true: Far needs distance 12, battery 0
    assert found == [("dead-transition", "Negative"), ("dead-transition", "TooFull"),
                     ("overlapping-transitions", "Far")]
    [overlap] = [d for d in check(design(body), profile=RANGED)
                 if d.code == "overlapping-transitions"]
    assert dict(overlap.witness) == {"robot.battery": 0, "robot.distance": 12.0,
                                     "robot.seen": True}


def test_a_time_budget_leaves_states_for_a_later_call():
    from fsc.analysis import CHAIN_CACHE

    body = "".join(state(f"S{i}", (f"T{i}", f"robot.x > {i} && robot.x < {i - 1}", "S0"))
                   for i in range(30))
    machine = design(body)
    CHAIN_CACHE.clear()
    first = check(machine, profile=PROFILE, budget_s=0)
    pending = [d for d in first if d.code == "guard-analysis-pending"]
    assert [d.message for d in pending] == [
        "the guard analysis is still proving 29 of 30 states"]  # the first chain is solved
    assert [d.element for d in first if d.code == "dead-transition"] == ["T0"]
    calls, done = 1, first
    while any(d.code == "guard-analysis-pending" for d in done):
        done = check(machine, profile=PROFILE, budget_s=0)
        calls += 1
    assert calls == 30  # each call solves one state at least, then stops
    assert sorted(d.element for d in done if d.code == "dead-transition") == sorted(
        f"T{i}" for i in range(30))
