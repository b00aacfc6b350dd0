"""One evaluation episode: what to play (a :class:`Job`) and what came of it (an
:class:`Outcome`), and :func:`play_job`, the function every worker runs.

A job carries the design itself, not a path: the model (plain data) and its profile as
:class:`PortableProfile` (the profile's TOML text: a loaded profile holds the solver's
callables, which do not pickle), so a worker on another machine of a cluster needs fsc
installed and nothing else. It is played through the one simulator interface
(:func:`fsc.run.simulate.play`), exactly as ``fsc run --sim`` plays it, and only the summary
travels back (not the trace of every step).
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from fsc.errors import FscError
from fsc.model import Machine


class EvaluationError(FscError):
    """An evaluation that cannot start or go on (a bad seed range, a simulator that reports no
    goals, a cluster that cannot be reached)."""


def design_hash(machine: Machine) -> str:
    """What identifies a design's behaviour in the results: the SHA-256 of its file as the
    writer writes it with every position and size cleared (moving a state on the canvas does
    not make old results stale; any other change does)."""
    import copy

    from fsc.io.fsc_format import write_fsc

    bare = copy.deepcopy(machine)
    for state in bare.all_states():
        state.x = state.y = 0.0
        state.w = state.h = None
    return hashlib.sha256(write_fsc(bare)).hexdigest()


@dataclass(frozen=True)
class PortableProfile:
    """A platform profile as what it was read from: a built-in's name, or a file's text and
    path (relative references in it, a template folder, keep their meaning)."""

    builtin: str | None
    text: str | None = None
    path: str | None = None

    @classmethod
    def of(cls, profile: Any) -> PortableProfile | None:
        if profile is None:
            return None
        if profile.builtin:
            return cls(profile.name)
        if profile.path is None:
            raise EvaluationError(f"the profile {profile.name!r} was not read from a file, so "
                                  "it cannot be sent to the workers")
        return cls(None, Path(profile.path).read_text("utf-8"), str(profile.path))

    def load(self) -> Any:
        return _load_profile(self.builtin, self.text, self.path)


@lru_cache(maxsize=16)
def _load_profile(builtin: str | None, text: str | None, path: str | None) -> Any:
    """Each worker parses a profile once, however many of its episodes use it."""
    from fsc.platform import load_profile
    from fsc.platform.profile import parse_profile

    if builtin is not None:
        return load_profile(builtin)
    assert text is not None, "a profile that is not built in travels with its text"
    return parse_profile(text, path=Path(path) if path is not None else None)


@dataclass(frozen=True)
class Job:
    design: str
    """The design's hash (:func:`design_hash`)."""
    seed: int
    opponent: str
    steps: int
    sim: str = "soccer"


@dataclass
class Outcome:
    """The summary of one played episode: one row of the results store."""

    design: str
    seed: int
    opponent: str
    steps: int
    sim: str
    goals_for: int
    goals_against: int
    first_touch: float | None
    """Seconds until the robot first touched the ball; None: never."""
    state_steps: dict[str, int] = field(default_factory=dict)
    """Planner steps spent in each state."""
    seconds: float = 0.0
    """Wall time the episode took to play."""

    @property
    def key(self) -> tuple[str, int, str, int, str]:
        return (self.design, self.seed, self.opponent, self.steps, self.sim)

    @property
    def result(self) -> str:
        """``win``, ``draw`` or ``loss``."""
        if self.goals_for > self.goals_against:
            return "win"
        return "draw" if self.goals_for == self.goals_against else "loss"


def job_key(job: Job) -> tuple[str, int, str, int, str]:
    return (job.design, job.seed, job.opponent, job.steps, job.sim)


def play_job(job: Job, machine: Machine, profile: Any) -> Outcome:
    """Play one episode of ``machine`` (the design ``job.design``) and sum it up; ``profile``
    a loaded profile, a :class:`PortableProfile` or None."""
    from fsc.run.simulate import play

    if isinstance(profile, PortableProfile):
        profile = profile.load()
    started = time.perf_counter()
    [result] = play(job.sim, machine, profile, episodes=1, seed=job.seed, steps=job.steps,
                    options={"opponent": job.opponent})
    try:
        goals_for, goals_against = int(result.goals_for), int(result.goals_against)
    except AttributeError:
        raise EvaluationError(f"the {job.sim} simulator reports no goals: fsc eval needs a "
                              "game with a score") from None
    touch = getattr(result, "first_touch", None)
    return Outcome(job.design, job.seed, job.opponent, job.steps, job.sim, goals_for,
                   goals_against, None if touch is None else float(touch),
                   dict(result.state_steps), time.perf_counter() - started)
