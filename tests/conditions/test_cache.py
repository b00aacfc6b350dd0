"""The analysis cache: the same diagnostics with and without it, keyed by text, lang and the
context's fingerprint, each caller's own copy, bounded, safe across threads."""

from __future__ import annotations

import random
import threading

import pytest

from fsc.checker import check
from fsc.conditions import ConditionContext, analyse_condition
from fsc.conditions.analysis import ANALYSIS_CACHE, AnalysisCache, cached_analysis
from fsc.model import Constant, Machine, State, Transition
from fsc.platform import load_profile
from helpers.conditions import random_condition
from helpers.machines import random_machine

SOCCER = load_profile("soccer")

# Every kind of condition, good and bad, so the comparison covers every diagnostic path.
AWKWARD = [
    "", "  ", "robot.ballknown", "if (robot.ball.distance < threshold) return true;",
    "robot.ball.distanse < threshold", "robot.ballknown &&", "robot.__class__", "1 + 2",
    "not robot.ballknown == robot.fallen", "robot.ball.distance == robot.ball.distance",
    "abs(robot.ball.distance, 1) > 0", "robot.ball", "threshold(1)", "x < 1; return",
    "robot.ball.distance < 99999999999999999999", "(" * 3000 + "1" + ")" * 3000,
]


@pytest.fixture
def cache_size():
    """Lets a test change the cache size; puts the size back and empties the cache."""
    size = ANALYSIS_CACHE.maxsize
    yield
    ANALYSIS_CACHE.maxsize = size
    ANALYSIS_CACHE.clear()


def awkward_machine(rng: random.Random, n_states: int = 60) -> Machine:
    fields = {name: f.type for name, f in SOCCER.fields.items()}
    constants = {name: c.value for name, c in SOCCER.constants.items()}

    def condition(r: random.Random) -> str:
        return r.choice(AWKWARD) if r.random() < 0.3 else \
            random_condition(r, fields, constants, max_depth=3)

    machine = random_machine(rng, n_states=n_states, condition=condition)
    for i, (_, t) in enumerate(machine.all_transitions()):
        if i % 7 == 3:
            t.lang = "cpp"  # raw code, some of it also a valid portable condition
    return machine


@pytest.mark.parametrize("seed", range(6))
def test_checks_with_and_without_the_cache_agree(seed, cache_size):
    machine = awkward_machine(random.Random(seed))
    machine.constants = [Constant("threshold", "1"), Constant("limit", "true")]
    size = ANALYSIS_CACHE.maxsize
    for profile in (SOCCER, None):
        ANALYSIS_CACHE.maxsize = 0
        uncached = check(machine, profile=profile, file="m.fsc")
        assert len(ANALYSIS_CACHE) == 0
        ANALYSIS_CACHE.maxsize = size
        ANALYSIS_CACHE.clear()
        cold = check(machine, profile=profile, file="m.fsc")
        misses = ANALYSIS_CACHE.misses
        warm = check(machine, profile=profile, file="m.fsc")
        assert ANALYSIS_CACHE.misses == misses  # the second check analysed nothing again
        assert uncached == cold == warm
        assert any(d.code == "condition-syntax" for d in warm)


def test_each_distinct_condition_is_analysed_once_per_check(cache_size):
    ANALYSIS_CACHE.clear()
    machine = Machine("M", [State("A", transitions=[
        Transition(f"T{i}", "A", "robot.ballknown" if i % 2 else "robot.fallen")
        for i in range(10)])])
    check(machine, profile=SOCCER)
    assert (ANALYSIS_CACHE.misses, len(ANALYSIS_CACHE)) == (2, 2)


def test_the_context_is_part_of_the_key():
    text = "robot.ball.distance < threshold"
    as_float = ConditionContext.typed({"ball.distance": "float"}, {"threshold": 0.3})
    as_bool = ConditionContext.typed({"ball.distance": "bool"}, {"threshold": 0.3})
    assert analyse_condition(text, context=as_float).ok
    assert [i.code for i in analyse_condition(text, context=as_bool).issues] == \
        ["type-mismatch"]
    assert analyse_condition(text, context=as_float).ok
    # no platform: syntax only
    assert analyse_condition("robot.anything", context=None).ok


def test_editing_a_design_constant_changes_the_analysis():
    machine = Machine("M", [State("A", transitions=[
        Transition("T", "A", "robot.ball.distance < threshold")])])
    assert not [d for d in check(machine, profile=SOCCER) if d.is_error]
    machine.constants = [Constant("threshold", "true")]  # now a bool: cannot compare
    assert [d.code for d in check(machine, profile=SOCCER) if d.is_error] == ["type-mismatch"]
    machine.constants = []
    assert not [d for d in check(machine, profile=SOCCER) if d.is_error]


def test_lang_is_part_of_the_key():
    text = "robot.ballknown"
    assert [i.code for i in analyse_condition(text).issues] == []
    assert [i.code for i in analyse_condition(text, lang="cpp").issues] == \
        ["raw-condition", "raw-condition-portable"]


def test_editing_a_condition_is_seen_by_the_next_check():
    machine = Machine("M", [State("A", transitions=[Transition("T", "A", "robot.ballknown")])])
    assert check(machine, profile=SOCCER) == []
    machine.states[0].transitions[0].cond = "robot.ballknwn"
    found = check(machine, profile=SOCCER)
    assert [(d.code, d.element) for d in found] == [("unknown-name", "T")]
    assert "did you mean 'robot.ballknown'?" in found[0].message
    machine.states[0].transitions[0].cond = "robot.ballknown"
    assert check(machine, profile=SOCCER) == []


def test_equal_contexts_share_entries(cache_size):
    ANALYSIS_CACHE.clear()
    text = "robot.ballknown && robot.ball.distance < threshold"
    first = cached_analysis(text, context=ConditionContext.for_design(None, SOCCER))
    again = cached_analysis(text, context=ConditionContext.for_design(None, SOCCER))
    assert again is first
    assert (ANALYSIS_CACHE.hits, ANALYSIS_CACHE.misses) == (1, 1)


def test_each_caller_gets_its_own_analysis():
    context = ConditionContext.for_design(None, SOCCER)
    text = "robot.ballknwn"
    mine = analyse_condition(text, context=context)
    mine.issues.clear()
    mine.type = "int"
    theirs = analyse_condition(text, context=context)
    assert [i.code for i in theirs.issues] == ["unknown-name"]
    assert theirs.type is None
    assert theirs.expr == mine.expr  # the tree is immutable, so it is shared


def test_the_cache_is_bounded_and_forgets_the_least_recently_used():
    cache = AnalysisCache(3)
    for text in ("a", "b", "c"):
        cache.put(text, analyse_condition(text))
    assert cache.get("a") is not None  # "a" is now the most recently used
    cache.put("d", analyse_condition("d"))
    assert len(cache) == 3
    assert cache.get("b") is None
    assert all(cache.get(t) is not None for t in ("a", "c", "d"))
    cache.maxsize = 1
    assert len(cache) == 1 and cache.get("d") is not None
    cache.maxsize = 0
    cache.put("e", analyse_condition("e"))
    assert len(cache) == 0
    with pytest.raises(ValueError, match="0 or more"):
        cache.maxsize = -1


def test_the_global_cache_stays_within_its_size(cache_size):
    ANALYSIS_CACHE.maxsize = 50
    for i in range(200):
        analyse_condition(f"robot.f{i}")
    assert len(ANALYSIS_CACHE) == 50
    assert analyse_condition("robot.f199").ok


def test_threads_get_the_same_analyses(cache_size):
    ANALYSIS_CACHE.maxsize = 64  # small, so threads evict each other's entries
    context = ConditionContext.for_design(None, SOCCER)
    fields = {name: f.type for name, f in SOCCER.fields.items()}
    texts = [random_condition(random.Random(i), fields, {}, max_depth=3) for i in range(150)]
    texts += AWKWARD[:-1]
    ANALYSIS_CACHE.maxsize = 0
    expected = [analyse_condition(t, context=context) for t in texts]
    ANALYSIS_CACHE.maxsize = 64
    results: list[list] = []
    errors: list[BaseException] = []

    def work(seed: int) -> None:
        order = list(range(len(texts)))
        random.Random(seed).shuffle(order)
        try:
            got = {i: analyse_condition(texts[i], context=context) for i in order}
            results.append([got[i] for i in range(len(texts))])
        except BaseException as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(seed,)) for seed in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors
    assert len(results) == 4
    for got in results:
        assert [(a.kind, a.type, a.issues) for a in got] == \
            [(a.kind, a.type, a.issues) for a in expected]


def test_a_context_that_cannot_be_hashed_is_analysed_without_the_cache():
    from fsc.platform import FunctionDecl

    clamp = FunctionDecl("clamp", ["float", "float"], "float")  # a list: unhashable
    context = ConditionContext.typed({"x": "float"}, functions=[clamp])
    misses = ANALYSIS_CACHE.misses
    assert analyse_condition("clamp(robot.x, 1) > 0", context=context).ok
    assert [i.code for i in analyse_condition("clamp(robot.x) > 0", context=context).issues] \
        == ["arity"]
    assert ANALYSIS_CACHE.misses == misses
