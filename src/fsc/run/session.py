"""One run of a design, stepped by ``fsc run``, the designer's Run panel or a script.

A :class:`RunSession` owns the planner (the engine by default, in explain mode unless told
otherwise, so every step's record says which conditions were evaluated with what value), the
trace of the steps made so far and the breakpoints. A :class:`~fsc.run.sources.RobotSource`
(manual, recorded inputs, a simulator) makes each step: this is the one loop that steps a
design, whatever drives it.

Editing while paused: :meth:`RunSession.update_design` rebuilds the engine from the edited
model on the same robot and puts it back in the active state (renames followed), so the run
goes on where it stopped. When that cannot be done (a condition the engine cannot run, the
active state deleted), it raises :class:`RunBlocked` saying why; the session keeps its old
engine and refuses to step until the design can run again or the run is reset.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from fsc.errors import FscError
from fsc.run.sources import RobotSource
from fsc.trace import StepRecord, write_trace

if TYPE_CHECKING:
    from fsc.engine import Engine


class RunBlocked(FscError):
    """The run cannot go on with the design as it is now; the message says why."""


class StepOutcome(NamedTuple):
    """What one step came to (a tuple: made once per step, it must cost next to nothing)."""

    record: StepRecord | None
    """The step's trace record; None when the source had nothing left."""
    breakpoint: str | None = None
    """The state entered or the transition taken that has a breakpoint."""

    @property
    def finished(self) -> bool:
        return self.record is None


def place_engine(engine, state_id: str, steps: int) -> None:
    """Put a fresh engine in the configuration of state ``state_id`` after ``steps`` steps
    (a composite state is entered down to its initial leaf): :meth:`Engine.resume`."""
    engine.resume(state_id, steps)


class RunSession:
    """See the module docstring."""

    def __init__(self, machine, profile, source: RobotSource, *, file: str | None = None,
                 explain: bool = True, actions: Mapping[str, Callable] | None = None,
                 on_error: str = "raise", planner: Callable[..., Any] | None = None,
                 keep_records: bool = True,
                 on_record: Callable[[StepRecord], None] | None = None) -> None:
        """``actions`` binds the design's actions when the source brings no bindings of its
        own (a simulator does); ``planner(machine, profile=, actions=, robot=, explain=,
        on_error=, file=)`` makes the planner (default: :class:`fsc.engine.Engine`).
        ``on_record`` gets each step's record as it is made; with ``keep_records`` False the
        session keeps none itself (a run of 10^9 steps streamed to a file)."""
        self.machine = machine
        self.profile = profile
        self.source = source
        self.file = file
        self.explain = explain
        self.actions = actions
        self.on_error = on_error
        self.planner = planner
        self.keep_records = keep_records
        self.on_record = on_record
        self.records: list[StepRecord] = []
        self.steps_made = 0
        """Steps made since the last reset (also when the records are not kept)."""
        self._last: StepRecord | None = None
        self.breakpoints: set[str] = set()
        self.blocked: str | None = None
        """Why the run cannot go on (None: it can)."""
        self.error: Exception | None = None
        """The error that blocked the run (an EngineLoadError, StepError, SourceError...)."""
        self._robot = None
        self._input_names: list[str] | None = None
        self._actions = None
        self.engine: Engine | None = None
        self.reset()

    # ---- engine ----------------------------------------------------------------------------

    def _make(self, machine, profile, robot, actions):
        make = self.planner
        if make is None:
            from fsc.engine import Engine as make
        return make(machine, profile=profile, actions=actions, robot=robot,
                    explain=self.explain, on_error=self.on_error, file=self.file)

    def _build(self, robot, actions):
        self._robot = robot
        self._input_names = None
        self._actions = actions if actions is not None else self.actions
        return self._make(self.machine, self.profile, robot, self._actions)

    def reset(self) -> None:
        """Back to the start: a fresh engine in the initial state, an empty trace.
        Raises :class:`RunBlocked` when the design cannot run at all."""
        self.records.clear()
        self.steps_made = 0
        self._last = None
        try:
            self.engine = self.source.open(self.machine, self.profile, self._build)
        except FscError as exc:
            self.engine = None
            self.error = exc
            self.blocked = _why(exc)
            raise RunBlocked(self.blocked) from exc
        self.blocked = None
        self.error = None

    def update_design(self, machine, profile, renamed: dict[str, str] | None = None) -> None:
        """The design changed while paused: rebuild the engine on it, keeping the active
        state (``renamed``: old id -> new id). Raises :class:`RunBlocked` when it cannot."""
        from fsc.engine.plan import initial_leaf

        old = self.engine
        self.machine, self.profile = machine, profile
        self._input_names = None
        if old is None:  # never started: try from the beginning
            self.reset()
            return
        active = old.active_state
        for before, after in (renamed or {}).items():
            if active == before:
                active = after
        state = machine.find_state(active)
        if state is None:
            self.blocked = (f"the active state {active} no longer exists: "
                            "Reset to start again from the initial state")
            raise RunBlocked(self.blocked)
        try:
            engine = self._make(machine, profile, self._robot, self._actions)
        except FscError as exc:
            self.error = exc
            self.blocked = f"cannot resume: {_why(exc)}"
            raise RunBlocked(self.blocked) from exc
        # a state that became composite is entered: its initial leaf becomes active
        place_engine(engine, initial_leaf(state).id, old.steps_done)
        self.engine = engine
        self.source.rebind(engine)
        self.blocked = None
        self.error = None

    # ---- stepping --------------------------------------------------------------------------

    @property
    def active_chain(self) -> tuple[str, ...]:
        return self.engine.active_chain if self.engine is not None else ()

    @property
    def last_record(self) -> StepRecord | None:
        return self._last

    def input_values(self) -> dict[str, bool | int | float]:
        """The robot's input fields now, dotted name -> value: after a step, the values its
        conditions read (the profile's fields; without a platform the ones the conditions
        read). A field no input has given yet is left out."""
        if self._robot is None:
            return {}
        if self._input_names is None:
            if self.profile is not None:
                self._input_names = list(self.profile.fields)
            else:
                from fsc.conditions.fields import infer_fields

                self._input_names = list(infer_fields(self.machine))
        return robot_values(self._robot, self._input_names)

    def state_clock(self) -> tuple[tuple[str, float, int], ...]:
        """Each active state's (id, state.time, state.steps) in the last step, outermost first
        (SPEC section 8.1); () before a step, or when the planner keeps no clock (a design that
        does not use time, a plug-in planner without ``state_clock``)."""
        clock = getattr(self.engine, "state_clock", None)  # optional in the planner protocol
        return tuple(clock()) if clock is not None else ()

    def step(self) -> StepOutcome:
        """One planner step; says which breakpoint (if any) it hit. A step that fails (an
        action or condition raising, an input that does not fit) blocks the run:
        :class:`RunBlocked`, with the original error as :attr:`error`."""
        if self.blocked is not None:
            raise RunBlocked(self.blocked)
        assert self.engine is not None  # not blocked: reset or update_design made one
        try:
            if not self.source.step(self.engine):
                return StepOutcome(None)
        except FscError as exc:  # StepError (a field read before any input gave it), ...
            self.error = exc
            self.blocked = str(exc)
            raise RunBlocked(self.blocked) from exc
        record = self.engine.last_record
        assert record is not None, "a step was just made"
        self._last = record
        self.steps_made += 1
        if self.keep_records:
            self.records.append(record)
        if self.on_record is not None:
            self.on_record(record)
        if not self.breakpoints:
            return StepOutcome(record)
        hit = None
        if record.transition is not None:
            if record.transition in self.breakpoints:
                hit = record.transition
            else:
                hit = next((s for s in self.entered(record.transition)
                            if s in self.breakpoints), None)
        return StepOutcome(record, hit)

    def run(self, steps: int | None = None) -> list[StepRecord]:
        """Step until the source has nothing left, a breakpoint is hit or ``steps`` steps are
        made; the records of this call's steps. RunBlocked as :meth:`step`."""
        start, made = len(self.records), self.steps_made
        while steps is None or self.steps_made - made < steps:
            outcome = self.step()
            if outcome.finished or outcome.breakpoint is not None:
                break
        return self.records[start:]

    def entered(self, transition_id: str) -> tuple[str, ...]:
        """The states that taking ``transition_id`` has just entered: the target and its
        active descendants (nothing for a targetless transition)."""
        _, transition = self.machine.transition(transition_id)
        chain = self.active_chain
        if transition.target is None or transition.target not in chain:
            return ()
        return chain[chain.index(transition.target):]

    def toggle_breakpoint(self, element_id: str) -> bool:
        """Set or clear a breakpoint on a state (pause when entered) or a transition (pause
        when taken); returns whether it is set now."""
        if element_id in self.breakpoints:
            self.breakpoints.discard(element_id)
            return False
        self.breakpoints.add(element_id)
        return True

    def save_trace(self, path: str | Path) -> None:
        """The steps so far as a SPEC section 7 trace (with ``checked``: explain mode)."""
        write_trace(self.records, path)

    def close(self) -> None:
        self.source.close()


def robot_values(robot, names) -> dict[str, bool | int | float]:
    """The scalar values of the dotted fields ``names`` of ``robot`` (one not given yet, or
    not a number or a truth value, is left out)."""
    values = {}
    for name in names:
        level = robot
        try:
            for part in name.split("."):
                level = getattr(level, part)
        except AttributeError:  # an InputRobot's field that no input gave yet
            continue
        if isinstance(level, bool | int | float):
            values[name] = level
    return values


def _why(exc: Exception) -> str:
    """An engine or source error as one line with its place."""
    element = getattr(exc, "element", None)
    text = str(exc)
    if element and element not in text:
        text = f"{element}: {text}"
    return text
