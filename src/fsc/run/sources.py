"""Where a run's robot comes from: manual controls, recorded inputs, or a simulator.

A :class:`RobotSource` owns the abstract robot (and, for a simulator, the action bindings) and
makes one planner step: it sets the robot's inputs, calls ``engine.step_record()`` exactly
once (the numbered step, whose record the session reads as ``engine.last_record``) and applies
what the actions commanded. The :class:`~fsc.run.session.RunSession` owns the engine;
a source only asks for one with ``build_engine(robot, actions)`` when it opens, so an edit made
while paused can rebuild the engine on the same robot (:meth:`RobotSource.rebind`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from fsc.conditions.fields import infer_fields
from fsc.errors import FscError
from fsc.run.simulator import BuildEngine, Episode, Simulator, get_simulator
from fsc.trace import TIME_KEY, InputRobot, read_inputs

__all__ = ["BuildEngine", "ManualSource", "RecordedSource", "RobotSource", "SimulatorSource",
           "SourceError"]


class SourceError(FscError):
    """A robot source that cannot start or go on (a missing simulator, a bad input line)."""


class RobotSource:
    """Base class of robot sources; see the module docstring."""

    label = "robot"
    frame: Any = None
    """A picture of the world for a live view (simulators), else None."""
    draws: str | None = None
    """What :attr:`frame` shows (a simulator's :attr:`Simulator.draws`)."""

    def open(self, machine, profile, build_engine: BuildEngine):
        """Start from the beginning; return the engine made with ``build_engine``."""
        raise NotImplementedError

    def rebind(self, engine) -> None:
        """A rebuilt engine (the design was edited while paused) takes over the robot."""

    def step(self, engine) -> bool:
        """Make one planner step on ``engine``; False (and no step) when nothing is left."""
        raise NotImplementedError

    def describe(self) -> str:
        """One short line on where the source stands (shown beside the run controls)."""
        return ""

    def close(self) -> None:
        """Release what the source holds (a simulator's world)."""


class ManualSource(RobotSource):
    """The user sets every field by hand (the Run panel's check boxes and spin boxes); values
    hold until changed, also while running."""

    label = "Manual"

    def __init__(self) -> None:
        self.robot: InputRobot | None = None
        self._profile = None
        self._fields: dict[str, str] = {}

    def open(self, machine, profile, build_engine: BuildEngine):
        if profile is None:
            # no platform: the fields the conditions read, so the user can set them
            fields = infer_fields(machine)
            if self.robot is None or self._profile is not None or fields != self._fields:
                self.robot = InputRobot(fields)
                self._fields = fields
        elif self.robot is None or profile is not self._profile:
            self.robot = InputRobot.for_profile(profile)  # values the user set survive a reset
        self._profile = profile
        return build_engine(self.robot, None)

    def set(self, name: str, value) -> None:
        """Set one dotted field (refused with ValueError when the profile says otherwise)."""
        if self.robot is None:
            raise SourceError("the manual robot is not open yet")
        self.robot.set(name, value)

    def value(self, name: str):
        level: Any = self.robot
        for part in name.split("."):
            level = getattr(level, part)
        return level

    def step(self, engine) -> bool:
        engine.step_record()
        return True


class RecordedSource(RobotSource):
    """Inputs from an INPUTS.jsonl file (as ``fsc run --inputs``): line N feeds step N, a
    field keeps its last value. The run ends after the last line, or, with ``steps``, after
    that many steps (the last values hold)."""

    label = "Recorded inputs"

    def __init__(self, path: str | Path, lines: Sequence[Mapping[str, Any]] | None = None,
                 *, steps: int | None = None) -> None:
        self.path = Path(path)
        self.lines = list(lines) if lines is not None else read_inputs(self.path)
        """The input lines (read from ``path`` unless given; TraceError names file and line)."""
        self.steps = len(self.lines) if steps is None else steps
        self.position = 0
        self.robot: InputRobot | None = None

    def open(self, machine, profile, build_engine: BuildEngine):
        self.position = 0
        self.robot = InputRobot.for_profile(profile)
        return build_engine(self.robot, None)

    def step(self, engine) -> bool:
        if self.position >= self.steps:
            return False
        if self.robot is None:
            raise SourceError(f"{self.path}: the recorded inputs are not open yet")
        now = None
        if self.position < len(self.lines):
            line = self.lines[self.position]
            try:
                self.robot.apply(line)
            except ValueError as exc:
                raise SourceError(f"{self.path}:{self.position + 1}: {exc}") from exc
            now = line.get(TIME_KEY)
        self.position += 1
        if now is not None and getattr(engine, "timed", None) is not None:
            engine.step_record(now)  # the line's "@time" (SPEC section 8.1), for a timed design
        else:
            engine.step_record()
        return True

    def describe(self) -> str:
        return f"{self.path.name}: line {min(self.position, len(self.lines))} of {len(self.lines)}"


class SimulatorSource(RobotSource):
    """A :class:`~fsc.run.simulator.Simulator`'s episode: the design plays its robot; its
    actions drive the simulated one. ``options`` as the simulator accepts them (strings are
    parsed)."""

    def __init__(self, simulator: Simulator | str, *, seed: int = 0, steps: int | None = None,
                 **options: Any) -> None:
        self.simulator = get_simulator(simulator) if isinstance(simulator, str) else simulator
        self.options = self.simulator.option_values(options)
        self.seed, self.steps = seed, steps
        self.label = self.simulator.title
        self.draws = self.simulator.draws
        self.episode: Episode | None = None

    def open(self, machine, profile, build_engine: BuildEngine):
        self.simulator.check_design(machine, profile)
        self.close()
        self.episode = self.simulator.make_episode(machine, profile, seed=self.seed,
                                                   steps=self.steps, build_engine=build_engine,
                                                   options=self.options)
        return self.episode.engine

    def rebind(self, engine) -> None:
        if self.episode is not None:
            self.episode.engine = engine

    def step(self, engine) -> bool:
        if self.episode is None or self.episode.done:
            return False
        self.episode.engine = engine
        self.episode.step()
        return True

    @property  # type: ignore[override]
    def frame(self):
        return self.episode.frame if self.episode is not None else None

    def describe(self) -> str:
        return self.episode.describe() if self.episode is not None else ""

    def close(self) -> None:
        if self.episode is not None:
            self.episode.close()
            self.episode = None
