"""Where the Run panel's robot comes from: manual controls, a recorded INPUTS.jsonl, or a
simulator plug-in. Qt-free, so the same sources can drive a run from a script or a test.

A :class:`RobotSource` owns the abstract robot (and, for a simulator, the action bindings) and
makes one planner step: it sets the robot's inputs, calls ``engine.step()`` exactly once and
applies what the actions commanded. The :class:`~fsc.designer.run_session.RunSession` owns the
engine; a source only asks for one with ``build_engine(robot, actions)`` when it opens, so an
edit made while paused can rebuild the engine on the same robot (:meth:`RobotSource.rebind`).

Simulators are plug-ins: a factory registered under a name with :func:`register_simulator`
(the soccer simulator of :mod:`fsc.sim` is registered as ``"soccer"``). A simulator source may
offer a picture of the world as :attr:`RobotSource.frame` (an :class:`fsc.sim.frame.Frame`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fsc.errors import FscError
from fsc.trace import InputRobot, read_inputs

if TYPE_CHECKING:
    from fsc.sim.episode import SoccerEpisode

BuildEngine = Callable[[Any, Mapping[str, Callable] | None], Any]
"""``build_engine(robot, actions)`` -> a new engine for the current design on that robot."""


class SourceError(FscError):
    """A robot source that cannot start (a missing simulator, an unreadable inputs file)."""


def design_fields(machine) -> dict[str, str]:
    """For a design without a platform: the robot fields its conditions read, with the type
    their use implies (``bool`` when used as a truth value, else ``float``), in first-use
    order. Raw-code and unparsable conditions are skipped."""
    from fsc.conditions import Binary, Call, Name, Unary, analyse_condition

    found: dict[str, str] = {}

    def visit(node, as_truth: bool) -> None:
        if isinstance(node, Name):
            if node.is_robot and node.field:
                kind = "bool" if as_truth else "float"
                if found.get(node.field) != "float":  # a number anywhere wins
                    found[node.field] = kind
        elif isinstance(node, Unary):
            visit(node.operand, node.op == "!")
        elif isinstance(node, Binary):
            logical = node.op in ("&&", "||")
            visit(node.left, logical)
            visit(node.right, logical)
        elif isinstance(node, Call):
            for arg in node.args:
                visit(arg, False)

    for _, transition in machine.all_transitions():
        if transition.lang:
            continue
        analysis = analyse_condition(transition.cond)
        if analysis.expr is not None:
            visit(analysis.expr, True)
    return found


class RobotSource:
    """Base class of robot sources; see the module docstring."""

    label = "robot"
    frame = None
    """A picture of the world for a live view (simulators), else None."""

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
        """Release what the source holds (a simulator's physics)."""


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
            fields = design_fields(machine)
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
        engine.step()
        return True


class RecordedSource(RobotSource):
    """Inputs from an INPUTS.jsonl file (as ``fsc run --inputs``): line N feeds step N, a
    field keeps its last value; the run ends after the last line."""

    label = "Recorded inputs"

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.lines = read_inputs(self.path)  # TraceError names file and line
        self.position = 0
        self.robot: InputRobot | None = None

    def open(self, machine, profile, build_engine: BuildEngine):
        self.position = 0
        self.robot = InputRobot.for_profile(profile)
        return build_engine(self.robot, None)

    def step(self, engine) -> bool:
        if self.position >= len(self.lines):
            return False
        if self.robot is None:
            raise SourceError(f"{self.path}: the recorded inputs are not open yet")
        try:
            self.robot.apply(self.lines[self.position])
        except ValueError as exc:
            raise SourceError(f"{self.path}:{self.position + 1}: {exc}") from None
        self.position += 1
        engine.step()
        return True

    def describe(self) -> str:
        return f"{self.path.name}: line {self.position} of {len(self.lines)}"


# ---- simulator plug-ins ------------------------------------------------------------------

_SIMULATORS: dict[str, Callable[..., RobotSource]] = {}


def register_simulator(name: str, factory: Callable[..., RobotSource]) -> None:
    """Offer a simulator in the Run panel: ``factory(**options)`` makes its source."""
    _SIMULATORS[name] = factory


def simulator_names() -> list[str]:
    return sorted(_SIMULATORS)


def make_simulator(name: str, **options) -> RobotSource:
    try:
        factory = _SIMULATORS[name]
    except KeyError:
        raise SourceError(f"no simulator named {name!r} (known: "
                          f"{', '.join(simulator_names()) or 'none'})") from None
    return factory(**options)


class SoccerSimSource(RobotSource):
    """The dm-control soccer simulator (:class:`fsc.sim.episode.SoccerEpisode`): the design
    plays the home robot; its actions drive the simulated walker."""

    label = "Soccer simulator"

    def __init__(self, seed: int = 0, opponent: str = "still",
                 time_limit: float | None = None) -> None:
        self.seed, self.opponent, self.time_limit = seed, opponent, time_limit
        self.episode: SoccerEpisode | None = None

    def open(self, machine, profile, build_engine: BuildEngine):
        from fsc.sim.episode import DEFAULT_TIME_LIMIT, SimulatorUnavailable, SoccerEpisode

        if machine.platform not in (None, "soccer") and profile is not None \
                and profile.name != "soccer":
            raise SourceError(f"the soccer simulator runs soccer designs; this one is for "
                              f"{machine.platform!r}")
        self.close()

        def factory(machine, *, robot, actions, **_):
            return build_engine(robot, actions)

        try:
            self.episode = SoccerEpisode(
                machine, profile=profile, seed=self.seed, opponent=self.opponent,
                time_limit=self.time_limit or DEFAULT_TIME_LIMIT, engine_factory=factory)
        except SimulatorUnavailable as exc:
            raise SourceError(str(exc)) from None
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

    @property
    def frame(self):
        return self.episode.frame if self.episode is not None else None

    def describe(self) -> str:
        e = self.episode
        if e is None:
            return ""
        return f"seed {e.seed}: t = {e.time:.1f} s, goals {e.goals_for}:{e.goals_against}"

    def close(self) -> None:
        if self.episode is not None:
            close = getattr(self.episode.env, "close", None)
            if close is not None:
                close()
            self.episode = None


register_simulator("soccer", SoccerSimSource)
