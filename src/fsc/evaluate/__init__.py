"""Evaluation over many games: does design B win more than design A?

:func:`evaluate` plays every design on the same seeds and opponents (:mod:`.episodes`: one
job per episode, played through the simulator interface), in this process, in local worker
processes or on a Dask cluster (:mod:`.runner`), keeping each outcome in SQLite as it arrives
(:mod:`.store`) so a rerun skips what is done; :mod:`.stats` and :mod:`.report` sum it up
(goals, win/draw/loss, first touch, time per state, paired differences with bootstrap
intervals and a signed-rank test) and :mod:`.html` draws it for a team's chat.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from fsc.evaluate.episodes import EvaluationError, Job, Outcome, PortableProfile, design_hash
from fsc.evaluate.report import Entry, Report
from fsc.evaluate.runner import WorkerLost, run_cluster, run_local
from fsc.evaluate.store import ResultStore
from fsc.model import Machine

__all__ = ["Contender", "Entry", "EvaluationError", "Job", "Outcome", "Report",
           "ResultStore", "WorkerLost", "design_hash", "evaluate", "parse_seeds", "plan"]


@dataclass
class Contender:
    """A design in the evaluation: its name in the report, its file, model and profile."""

    name: str
    path: str
    machine: Machine
    profile: Any

    @property
    def hash(self) -> str:
        return design_hash(self.machine)


def parse_seeds(text: str) -> list[int]:
    """``0-99`` (both ends included), ``5`` or ``1,4,9-12``."""
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        first, dash, last = part.partition("-")
        try:
            if dash:
                a, b = int(first), int(last)
                if b < a:
                    raise EvaluationError(f"seed range {part!r} ends before it starts")
                seeds += range(a, b + 1)
            else:
                seeds.append(int(part))
        except ValueError:
            raise EvaluationError(f"{part!r} is not a seed or a seed range (such as 0-99)") \
                from None
    if len(set(seeds)) != len(seeds):
        raise EvaluationError(f"seeds {text!r} name a seed twice")
    return seeds


def plan(contenders: Sequence[Contender], seeds: Sequence[int], opponents: Sequence[str],
         steps: int, sim: str) -> list[Job]:
    """Every (design, opponent, seed) episode, seed-major so early results pair up."""
    return [Job(c.hash, seed, opponent, steps, sim)
            for seed in seeds for opponent in opponents for c in contenders]


def evaluate(contenders: Sequence[Contender], seeds: Sequence[int], opponents: Sequence[str],
             *, steps: int, sim: str, store: ResultStore, jobs: int = 1,
             cluster: str | None = None,
             on_start: Callable[[int, int], None] | None = None,
             on_outcome: Callable[[Outcome], None] | None = None) -> Report:
    """Play what the store does not hold yet and report on all of it.

    ``on_start(stored, to_play)`` is called once before playing; ``on_outcome`` after each
    episode is stored. Raises WorkerLost (what finished is stored) or EvaluationError.
    """
    hashes = [c.hash for c in contenders]
    if len(set(hashes)) != len(hashes):
        twins = [c.name for c, h in zip(contenders, hashes, strict=True) if hashes.count(h) > 1]
        raise EvaluationError(f"{' and '.join(twins)} are the same design (apart from layout)")
    for c, h in zip(contenders, hashes, strict=True):
        store.name_design(h, c.name, c.path)
    all_jobs = plan(contenders, seeds, opponents, steps, sim)
    done = store.done(all_jobs)
    todo = [j for j in all_jobs if (j.design, j.seed, j.opponent, j.steps, j.sim) not in done]
    if on_start is not None:
        on_start(len(done), len(todo))
    designs = {h: (c.machine, PortableProfile.of(c.profile))
               for c, h in zip(contenders, hashes, strict=True)}

    def arrived(outcome: Outcome) -> None:
        store.add(outcome)
        if on_outcome is not None:
            on_outcome(outcome)

    if todo:
        if cluster is not None:
            run_cluster(todo, designs, cluster, arrived)
        else:
            run_local(todo, designs, jobs, arrived)
    done = store.done(all_jobs)
    entries = [Entry(c.name, c.path, h, [o for o in done.values() if o.design == h])
               for c, h in zip(contenders, hashes, strict=True)]
    return Report.build(sim, steps, seeds, opponents, entries)
