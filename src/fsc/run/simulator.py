"""The simulator interface and its one registry.

A simulator plays a design on a simulated robot. It says what it is called, which options it
accepts, which platforms' designs it plays, how to make one episode and what it can draw; the
command line (``fsc run --sim NAME``), the designer's Run panel and evaluation scripts all find
it here. Adding a simulator is one module implementing :class:`Simulator` plus one line in
:data:`BUILTIN` (or a :func:`register_simulator` call from a plug-in).

An :class:`Episode` owns the simulated world and the engine's robot: each :meth:`Episode.step`
observes, fills the robot's fields, calls ``engine.step_record()`` exactly once (the numbered
step: a bare ``engine.step()`` keeps no record) and applies what the actions commanded. The
engine comes from ``build_engine(robot, actions)``, so the caller (a
:class:`fsc.run.session.RunSession`) decides how the planner is made.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fsc.errors import FscError

BuildEngine = Callable[[Any, Mapping[str, Callable] | None], Any]
"""``build_engine(robot, actions)`` -> a new engine for the current design on that robot."""


class SimulatorError(FscError):
    """A simulator that cannot start: unknown, not installed, wrong options or design."""


@dataclass(frozen=True)
class SimOption:
    """One option a simulator accepts (``fsc run --sim NAME --sim-option NAME=VALUE``)."""

    name: str
    default: Any
    help: str = ""
    choices: tuple[str, ...] = ()
    """The allowed values of a choice option (empty: any value of ``type(default)``)."""
    designs: bool = False
    """The value may also name design files, comma-separated (``opponent=a.fsc,b.fsc``): a
    front end opens them (``fsc.app.open_design``, the simulator layer cannot) and passes a
    tuple of :class:`PlayerDesign` instead of the text."""

    def parse(self, text: str) -> Any:
        """The value ``text`` gives this option; SimulatorError when it is not one. The text
        of a :attr:`designs` option that is none of its choices is kept as it is (file
        names, for the front end to open)."""
        if self.designs and text not in self.choices:
            return text
        if self.choices:
            if text not in self.choices:
                raise SimulatorError(f"{self.name}={text}: choose one of "
                                     f"{', '.join(self.choices)}")
            return text
        kind = type(self.default)
        try:
            if kind is bool:
                if text.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(text)
                return text.lower() in ("true", "1", "yes")
            return kind(text)
        except ValueError:
            raise SimulatorError(f"{self.name}={text}: not a {kind.__name__}") from None


@dataclass(frozen=True)
class PlayerDesign:
    """A design opened by a front end for a simulator option that names design files (a
    teammate, an opponent of its own): the runnable machine, its profile and its file."""

    machine: Any
    profile: Any = None
    file: str | None = None


def design_files(value: Any) -> list[str]:
    """The file names of a :attr:`SimOption.designs` option's text (comma-separated)."""
    return [part.strip() for part in str(value).split(",") if part.strip()]


class Episode(ABC):
    """One seeded run of a design in a simulated world, stepped by its caller."""

    engine: Any
    """The planner; replaced when the design is rebuilt while paused."""
    seed: int
    frame: Any = None
    """A picture of the world as the simulator's :attr:`Simulator.draws` says (else None)."""

    @property
    @abstractmethod
    def done(self) -> bool:
        """Whether the episode is over (its time is up)."""

    @abstractmethod
    def step(self) -> Any:
        """One planner step (``engine.step_record()`` once); returns its StepRecord."""

    @abstractmethod
    def result(self) -> Any:
        """What the episode came to so far (score, records, frame)."""

    def describe(self) -> str:
        """One short line on where the episode stands (shown beside the run controls)."""
        return ""

    def controllers(self) -> dict[str, Any]:
        """A team episode's controllers by player key (:attr:`Simulator.players`), each
        stepped once per :meth:`step`; one design on one robot: just :attr:`engine`."""
        return {"robot": self.engine}

    def close(self) -> None:
        """Release the simulated world (nothing to release by default)."""
        return None


class Simulator(ABC):
    """See the module docstring."""

    name: str
    """What ``--sim`` and the Run panel call it."""
    title: str
    """A few words for menus (``Soccer simulator``)."""
    options: Sequence[SimOption] = ()
    platforms: tuple[str, ...] = ()
    """Profile names of the designs it plays (empty: any); the first is the default profile."""
    draws: str | None = None
    """What ``Episode.frame`` shows (``"pitch"``: a :class:`fsc.sim.frame.Frame`), or None."""
    steps_per_second: float = 1.0
    """Planner steps per simulated second (for a default episode length in seconds)."""
    default_steps: int = 1
    players: tuple[str, ...] = ()
    """The keys of the players a team simulator has (``home1``, ...; :meth:`player_traces`);
    empty for one design on one robot."""

    @abstractmethod
    def make_episode(self, machine, profile, *, seed: int, steps: int | None,
                     build_engine: BuildEngine, options: Mapping[str, Any]) -> Episode:
        """A fresh episode; ``steps`` its length (None: :attr:`default_steps`)."""

    def summary(self, results: Sequence[Any]) -> list[str]:
        """One line per episode result, then a total. A result carries at least ``seed``
        and ``records`` (the StepRecord of every step)."""
        return [f"episode seed {r.seed}: {len(r.records)} steps" for r in results] + \
            [f"total over {len(results)} episode(s)"]

    def player_designs(self, machine, profile, file: str | None,
                       options: Mapping[str, Any]) -> dict[str, PlayerDesign]:
        """The designs a team episode with these options plays, by player key (FILE's
        ``machine`` among them), for a front end that serves each controller (a live link
        per player); empty for one design on one robot."""
        return {}

    def player_traces(self, result: Any) -> dict[str, list[Any]]:
        """Each player's records by a short key (``home1``, ``away2``: ``fsc run --trace-dir``
        writes ``DIR/KEY.jsonl``); a simulator with one design refuses: use ``--trace``."""
        raise SimulatorError(f"the {self.name} simulator plays one design: use --trace, "
                             "not --trace-dir")

    def save_picture(self, result: Any, path: Path) -> Path:
        """Draw an episode's result into ``path`` (the file written); only a simulator that
        :attr:`draws` something can."""
        raise SimulatorError(f"the {self.name} simulator draws no pictures")

    def option_values(self, given: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Every option's value: ``given`` (strings are parsed) over the defaults."""
        known = {o.name: o for o in self.options}
        values = {o.name: o.default for o in self.options}
        for name, value in (given or {}).items():
            if name not in known:
                raise SimulatorError(f"the {self.name} simulator has no option {name!r} "
                                     f"(it has: {', '.join(known) or 'none'})")
            values[name] = known[name].parse(value) if isinstance(value, str) else value
        return values

    def check_design(self, machine, profile) -> None:
        """SimulatorError when the design is for a platform this simulator does not play."""
        if not self.platforms:
            return
        named = profile.name if profile is not None else machine.platform
        if named is not None and named not in self.platforms:
            raise SimulatorError(f"the {self.name} simulator plays designs for the "
                                 f"{' or '.join(self.platforms)} platform, and this one is "
                                 f"for {named!r}")

    def default_profile(self):
        """The profile a platform-less design plays with (the first of :attr:`platforms`)."""
        if not self.platforms:
            return None
        from fsc.platform import load_profile

        return load_profile(self.platforms[0])


BUILTIN: dict[str, str] = {
    "soccer": "fsc.sim.episode:SOCCER",
    "soccer2": "fsc.sim.team:SOCCER_TEAM",
}
"""The simulators that come with fsc: name -> ``module:attribute`` (imported on first use, so
``fsc check`` never pays for a simulator)."""

_registered: dict[str, Simulator] = {}


def register_simulator(simulator: Simulator) -> None:
    """Offer a simulator everywhere (``fsc run --sim``, the Run panel) under its name."""
    _registered[simulator.name] = simulator


def unregister_simulator(name: str) -> None:
    _registered.pop(name, None)


def simulator_names() -> list[str]:
    return sorted(set(BUILTIN) | set(_registered))


def get_simulator(name: str) -> Simulator:
    """The simulator called ``name``; SimulatorError naming the known ones otherwise."""
    if name not in _registered and name in BUILTIN:
        module_name, _, attribute = BUILTIN[name].partition(":")
        _registered[name] = getattr(importlib.import_module(module_name), attribute)
    try:
        return _registered[name]
    except KeyError:
        raise SimulatorError(f"no simulator named {name!r} (known: "
                             f"{', '.join(simulator_names()) or 'none'})") from None
