"""The evaluation report: per design summaries, paired comparisons, in text, JSON and CSV.

The first design is the baseline; every other design is compared with it, paired on the same
seeds and opponents (:mod:`fsc.evaluate.stats`). Episodes are listed in (opponent, seed)
order, whatever order they were played in, so the report of a run on one process, two
processes or a cluster is the same. Wall times are not part of it.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from fsc.evaluate.episodes import Outcome
from fsc.evaluate.stats import DesignSummary, PairedDifference, paired, summarise

METRICS = ("goals_for", "goal_difference", "first_touch")


@dataclass
class Entry:
    """One design of the evaluation."""

    name: str
    path: str
    design: str
    """Its hash."""
    outcomes: list[Outcome]


@dataclass
class Report:
    sim: str
    steps: int
    seeds: list[int]
    opponents: list[str]
    entries: list[Entry]
    summaries: list[DesignSummary] = field(default_factory=list)
    comparisons: list[PairedDifference] = field(default_factory=list)

    @classmethod
    def build(cls, sim: str, steps: int, seeds: Sequence[int], opponents: Sequence[str],
              entries: Sequence[Entry]) -> Report:
        ordered = [Entry(e.name, e.path, e.design,
                         sorted(e.outcomes, key=lambda o: (o.opponent, o.seed)))
                   for e in entries]
        report = cls(sim, steps, list(seeds), list(opponents), ordered)
        report.summaries = [summarise(e.name, e.design, e.outcomes) for e in ordered if
                            e.outcomes]
        if ordered and ordered[0].outcomes:
            base = ordered[0]
            for other in ordered[1:]:
                for metric in METRICS:
                    found = paired(metric, (base.name, base.outcomes),
                                   (other.name, other.outcomes))
                    if found is not None:
                        report.comparisons.append(found)
        return report

    # ---- text -------------------------------------------------------------------------------

    def verdicts(self) -> list[str]:
        """The comparisons in words, goals first."""
        return [c.sentence() for c in self.comparisons]

    def text(self, width: int = 100) -> str:
        """Tables and sentences as the terminal shows them (Rich, no colour)."""
        from rich.console import Console
        from rich.table import Table

        out = io.StringIO()
        console = Console(file=out, width=width, color_system=None, highlight=False)
        opponents = ", ".join(self.opponents)
        console.print(f"{self.sim}: {len(self.seeds)} seeds ({_seed_range(self.seeds)}) "
                      f"x {len(self.opponents)} opponent(s) ({opponents}), {self.steps} steps "
                      "per episode", markup=False)
        table = Table("design", "episodes", "goals for", "goals against", "W/D/L",
                      "first touch", title=None)
        for s in self.summaries:
            touch = "never" if s.first_touch is None else \
                f"{s.first_touch:.2f} s ({s.touched}/{s.episodes})"
            table.add_row(s.name, str(s.episodes), f"{s.goals_for:.2f}",
                          f"{s.goals_against:.2f}", f"{s.wins}/{s.draws}/{s.losses}", touch)
        console.print(table)
        for s in self.summaries:
            states = ", ".join(f"{name} {seconds:.1f} s"
                               for name, seconds in s.time_in_state.items())
            console.print(f"time per state, {s.name}: {states or 'none'}", markup=False,
                          soft_wrap=True)
        for line in self.verdicts():
            console.print(line, markup=False, soft_wrap=True)
        return out.getvalue()

    # ---- data -------------------------------------------------------------------------------

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "sim": self.sim, "steps": self.steps, "seeds": self.seeds,
            "opponents": self.opponents,
            "designs": [asdict(s) for s in self.summaries],
            "comparisons": [{**{k: v for k, v in asdict(c).items() if k != "differences"},
                             "sentence": c.sentence()} for c in self.comparisons],
            "episodes": [self._episode_row(e, o) for e in self.entries for o in e.outcomes],
        }

    @staticmethod
    def _episode_row(entry: Entry, o: Outcome) -> dict[str, Any]:
        return {"design": entry.name, "hash": entry.design, "seed": o.seed,
                "opponent": o.opponent, "goals_for": o.goals_for,
                "goals_against": o.goals_against, "result": o.result,
                "first_touch": o.first_touch, "state_steps": o.state_steps}

    def csv_text(self) -> str:
        """One row per episode (states' steps as ``steps:STATE`` columns)."""
        states: list[str] = []
        for e in self.entries:
            for o in e.outcomes:
                states += [s for s in o.state_steps if s not in states]
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["design", "hash", "seed", "opponent", "goals_for", "goals_against",
                         "result", "first_touch", *[f"steps:{s}" for s in states]])
        for e in self.entries:
            for o in e.outcomes:
                writer.writerow([e.name, e.design, o.seed, o.opponent, o.goals_for,
                                 o.goals_against, o.result,
                                 "" if o.first_touch is None else f"{o.first_touch:.3f}",
                                 *[o.state_steps.get(s, 0) for s in states]])
        return out.getvalue()


def _seed_range(seeds: Sequence[int]) -> str:
    if not seeds:
        return "none"
    if list(seeds) == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)
