"""The statistics of an evaluation against values computed by hand."""

from __future__ import annotations

import itertools
import math

import pytest

from fsc.evaluate.episodes import Outcome
from fsc.evaluate.stats import bootstrap_ci, paired, signed_rank_p, summarise


def outcome(seed, goals_for, goals_against, touch=None, states=None, design="h"):
    return Outcome(design, seed, "still", 100, "soccer", goals_for, goals_against, touch,
                   states or {})


def test_summary_means_results_first_touch_and_time_per_state():
    outcomes = [outcome(0, 2, 0, 1.0, {"Search": 40, "Kick": 60}),
                outcome(1, 1, 1, None, {"Search": 100}),
                outcome(2, 0, 3, 3.0, {"Search": 20, "Kick": 80})]
    s = summarise("A", "h", outcomes, period=0.025)
    assert (s.episodes, s.goals_for, s.goals_against) == (3, 1.0, 4 / 3)
    assert (s.wins, s.draws, s.losses) == (1, 1, 1)
    assert (s.first_touch, s.touched) == (2.0, 2)  # mean over the episodes with a touch
    assert s.time_in_state == pytest.approx({"Search": 160 * 0.025 / 3, "Kick": 140 * 0.025 / 3})


def test_signed_rank_p_is_the_exact_two_sided_probability():
    differences = [1, 2, 3, 4, 5, -6]  # ranks 1..6, the negative one has rank 6: W- = 6
    # by hand: of the 2^6 equally likely sign patterns, how many give a rank sum <= 6?
    low = sum(1 for signs in itertools.product((0, 1), repeat=6)
              if sum(r for r, s in zip(range(1, 7), signs, strict=True) if s) <= 6)
    assert low == 14
    assert signed_rank_p(differences) == pytest.approx(2 * low / 64)  # 0.4375


def test_signed_rank_p_of_no_difference_is_one():
    assert signed_rank_p([0, 0, 0]) == 1.0


def test_bootstrap_interval_of_equal_differences_is_that_value():
    assert bootstrap_ci([2, 2, 2, 2]) == (2.0, 2.0)


def test_bootstrap_interval_matches_the_normal_approximation_on_a_large_sample():
    differences = [0, 1] * 20  # mean 0.5, standard deviation 0.5, n = 40
    se = 0.5 / math.sqrt(40)
    low, high = bootstrap_ci(differences)
    assert low == pytest.approx(0.5 - 1.96 * se, abs=0.03)
    assert high == pytest.approx(0.5 + 1.96 * se, abs=0.03)
    assert bootstrap_ci(differences) == (low, high)  # a fixed random seed: the same report


def test_paired_difference_pairs_by_seed_and_words_it():
    base = [outcome(s, g, 0) for s, g in enumerate([0, 1, 0, 2, 1, 0])]
    other = [outcome(s, g, 0, design="o") for s, g in enumerate([1, 3, 2, 3, 2, 2])]
    other.append(outcome(99, 5, 0, design="o"))  # a seed the baseline did not play: left out
    found = paired("goals_for", ("A", base), ("B", other))
    assert found is not None
    assert found.pairs == 6 and found.differences == [1, 2, 2, 1, 1, 2]
    assert found.mean == 1.5
    assert found.low <= 1.5 <= found.high
    assert found.sentence().startswith("B scores 1.50 more goals per game than A (95 % CI ")
    assert "Wilcoxon signed-rank over 6 paired episodes" in found.sentence()


def test_first_touch_pairs_only_episodes_where_both_touched():
    base = [outcome(0, 0, 0, 2.0), outcome(1, 0, 0, None), outcome(2, 0, 0, 4.0)]
    other = [outcome(0, 0, 0, 1.0), outcome(1, 0, 0, 3.0), outcome(2, 0, 0, 3.0)]
    found = paired("first_touch", ("A", base), ("B", other))
    assert found is not None and found.differences == [-1.0, -1.0]
    assert found.sentence().startswith("B first touches the ball 1.00 s sooner than A")
    assert found.sentence().endswith("not a clear difference at the 5 % level")
