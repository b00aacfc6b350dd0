"""The numbers of an evaluation: per design summaries and paired comparisons between designs.

Designs are compared *paired*: on the same seeds and opponents, so the luck of a seed (where
the ball starts) cancels out. For each metric the paired difference B − A per episode gives:

* its mean;
* a 95 % confidence interval for the mean by the bootstrap (``scipy.stats.bootstrap``, BCa,
  9,999 resamples, a fixed random seed so the report is the same on every run);
* the Wilcoxon signed-rank test (``scipy.stats.wilcoxon``): it assumes no normal distribution,
  which goal counts (small integers, many zeros) do not have.

The one-sentence verdict says it in words: "BetterStriker scores 1.8 more goals per game than
Striker (95 % CI 1.2 to 2.4, p = 0.002, Wilcoxon signed-rank over 20 paired episodes)".
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field

from fsc.evaluate.episodes import Outcome

CONTROL_PERIOD = 0.025
"""Seconds per planner step in the soccer simulator (for time per state)."""
RESAMPLES = 9999
BOOTSTRAP_SEED = 20260101


@dataclass
class DesignSummary:
    name: str
    design: str
    episodes: int
    goals_for: float
    """Mean per episode."""
    goals_against: float
    wins: int
    draws: int
    losses: int
    first_touch: float | None
    """Mean seconds to the first touch over the episodes with one; None: never touched."""
    touched: int
    """Episodes in which the robot touched the ball."""
    time_in_state: dict[str, float] = field(default_factory=dict)
    """Mean seconds per episode spent in each state."""


def summarise(name: str, design: str, outcomes: Sequence[Outcome],
              period: float = CONTROL_PERIOD) -> DesignSummary:
    n = len(outcomes)
    touches = [o.first_touch for o in outcomes if o.first_touch is not None]
    time_in: dict[str, float] = defaultdict(float)
    for o in outcomes:
        for state, steps in o.state_steps.items():
            time_in[state] += steps * period / n
    return DesignSummary(
        name, design, n,
        goals_for=sum(o.goals_for for o in outcomes) / n,
        goals_against=sum(o.goals_against for o in outcomes) / n,
        wins=sum(o.result == "win" for o in outcomes),
        draws=sum(o.result == "draw" for o in outcomes),
        losses=sum(o.result == "loss" for o in outcomes),
        first_touch=sum(touches) / len(touches) if touches else None,
        touched=len(touches),
        time_in_state=dict(time_in),
    )


@dataclass
class PairedDifference:
    metric: str
    """``goals_for``, ``goal_difference`` or ``first_touch``."""
    baseline: str
    other: str
    pairs: int
    mean: float
    low: float
    high: float
    """The 95 % bootstrap confidence interval of the mean difference."""
    p_value: float
    differences: list[float] = field(default_factory=list)

    @property
    def significant(self) -> bool:
        return self.p_value < 0.05

    def sentence(self) -> str:
        """The comparison in words (see the module docstring)."""
        size, more = abs(self.mean), self.mean >= 0
        if self.mean == 0:
            claim = {"goals_for": f"{self.other} scores as many goals per game as "
                                  f"{self.baseline}",
                     "goal_difference": f"{self.other}'s goal difference per game is that of "
                                        f"{self.baseline}",
                     "first_touch": f"{self.other} first touches the ball when "
                                    f"{self.baseline} does"}[self.metric]
        elif self.metric == "goals_for":
            claim = (f"{self.other} scores {size:.2f} {'more' if more else 'fewer'} goals per "
                     f"game than {self.baseline}")
        elif self.metric == "goal_difference":
            claim = (f"{self.other}'s goal difference is {size:.2f} "
                     f"{'higher' if more else 'lower'} per game than {self.baseline}'s")
        else:
            claim = (f"{self.other} first touches the ball {size:.2f} s "
                     f"{'later' if more else 'sooner'} than {self.baseline}")
        text = (f"{claim} (95 % CI {self.low:.2f} to {self.high:.2f}, {_p(self.p_value)}, "
                f"Wilcoxon signed-rank over {self.pairs} paired episodes)")
        if not self.significant:
            text += ": not a clear difference at the 5 % level"
        return text


def _p(p: float) -> str:
    """``p < 0.001`` or ``p = 0.012``."""
    return "p < 0.001" if p < 0.001 else f"p = {p:.3f}"


def bootstrap_ci(differences: Sequence[float]) -> tuple[float, float]:
    """95 % BCa bootstrap interval of the mean (a single value when all are equal)."""
    import numpy as np
    from scipy import stats

    data = np.asarray(differences, dtype=float)
    if len(data) == 0:
        return math.nan, math.nan
    if np.all(data == data[0]):
        return float(data[0]), float(data[0])
    result = stats.bootstrap((data,), np.mean, confidence_level=0.95, n_resamples=RESAMPLES,
                             method="BCa", random_state=np.random.default_rng(BOOTSTRAP_SEED))
    low, high = result.confidence_interval
    return float(low), float(high)


def signed_rank_p(differences: Sequence[float]) -> float:
    """Two-sided Wilcoxon signed-rank p-value (zero differences dropped; 1.0 when none is
    left)."""
    from scipy import stats

    if not any(d != 0 for d in differences):
        return 1.0
    return float(stats.wilcoxon(differences, zero_method="wilcox",
                                alternative="two-sided").pvalue)


def paired(metric: str, baseline: tuple[str, Sequence[Outcome]],
           other: tuple[str, Sequence[Outcome]]) -> PairedDifference | None:
    """The paired difference other − baseline on the episodes both played (None: none)."""
    def value(o: Outcome) -> float | None:
        if metric == "goals_for":
            return float(o.goals_for)
        if metric == "goal_difference":
            return float(o.goals_for - o.goals_against)
        return o.first_touch

    base = {(o.seed, o.opponent): value(o) for o in baseline[1]}
    differences = []
    for o in other[1]:
        a, b = base.get((o.seed, o.opponent)), value(o)
        if a is not None and b is not None:
            differences.append(b - a)
    if not differences:
        return None
    low, high = bootstrap_ci(differences)
    return PairedDifference(metric, baseline[0], other[0], len(differences),
                            sum(differences) / len(differences), low, high,
                            signed_rank_p(differences), differences)
