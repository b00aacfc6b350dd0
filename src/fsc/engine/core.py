"""The planner engine: runs a design exactly as SPEC section 2 says, compiled once.

::

    engine = fsc.app.open_engine("striker.fsc", actions=registry, robot=my_robot)
    # or Engine(machine, profile=profile, ...) for a machine already in hand
    while playing:
        update(my_robot)           # sensors
        engine.step()              # one planner cycle: actions, then at most one transition
    engine.active_state, engine.active_chain
    record = engine.step_record()  # a numbered step and its trace record (engine.last_record)
    engine.resume("GoToBallState", step=120)   # go on from a given state (the designer)

``step()`` is the hot call: it returns the id of the transition taken (None when none),
allocates nothing and, like a hand-written step function, numbers nothing: the steps are
numbered, and their SPEC section 7 records built, by :meth:`step_record`, :meth:`run` and the
listeners (:attr:`steps_done`, :attr:`last_record` say where those stand). A design that keeps
a clock (SPEC section 8) counts its steps in the step anyway, so there a bare ``step()`` is
numbered too. Explain mode, listeners and ``on_error="log"`` each use a differently generated
step function, so the plain one never pays for them.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from fsc.engine.actions import ActionRegistry
from fsc.engine.compiler import CHAIN_LIMIT, Generated, generate
from fsc.engine.conditions import translate_conditions
from fsc.engine.errors import EngineError, EngineLoadError, StepError
from fsc.engine.plan import Plan, build_plan, validate_structure
from fsc.engine.robots import condition_view
from fsc.engine.timed import (
    TimedPlan,
    build_timed_plan,
    generate_timed,
    needs_timed,
    record_args,
    timed_globals,
)
from fsc.model import Machine
from fsc.trace import TIME_KEY, InputRobot, StepRecord, input_time

log = logging.getLogger("fsc.engine")

Listener = Callable[[StepRecord], Any]
_new_record = tuple.__new__  # StepRecord is a named tuple: skip its keyword-parsing __new__
_UNSET = (None,) * (len(StepRecord._fields) - 7)
"""The record's fields after ``args`` (what only a front end fills in, e.g. ``inputs``)."""


_serial = itertools.count()


class _Compiled:
    """One generated step function with its own state cells."""

    def __init__(self, generated: Generated, name: str, namespace: dict[str, Any]) -> None:
        # A file name of its own, so a traceback frame is known to be this code's.
        self.filename = f"<fsc engine {name} #{next(_serial)}>"
        code = compile(generated.source, self.filename, "exec")
        exec(code, namespace)  # source built by fsc.engine.compiler (or .timed); see there
        parts = namespace.pop("_factory")()
        self.step, self.get, self.put = parts[:3]
        self.clock = parts[3] if len(parts) > 3 else None
        """The timed step's ``_clock()`` (args, now, entry steps, entry times); None for
        the plain step."""
        self.timed = self.clock is not None
        """The timed step's ``get()`` is ``(n, leaf, outcome, step taken, checked)`` and its
        ``put(n, leaf, outcome, step taken)``; the plain step's ``(leaf, checked)`` and
        ``put(leaf)``."""
        self.sites = generated.sites
        self.site_lines = generated.site_lines

    def leaf(self) -> int:
        """The active leaf (from the next step on)."""
        return self.get()[1 if self.timed else 0]

    def place(self, leaf: int, step: int) -> None:
        """Make ``leaf`` active, with ``step`` steps made (the timed step counts them)."""
        if self.timed:
            self.put(step, leaf, -1, -1)
        else:
            self.put(leaf)

    def site_of(self, exc: BaseException) -> int | None:
        """The site of the innermost line of this code that ``exc`` passed through."""
        line = None
        tb = exc.__traceback__
        while tb is not None:
            if tb.tb_frame.f_code.co_filename == self.filename:
                line = tb.tb_lineno
            tb = tb.tb_next
        return None if line is None else self.site_lines.get(line)


class Engine:
    """Runs one design on one robot. See the module docstring.

    Each engine is an instance of its own subclass, whose ``step`` method is the compiled step
    of its design (a method call is Python's cheapest call); explain mode and listeners swap
    that method.
    """

    def __new__(cls, *args, **kwargs):
        own = type(cls.__name__, (cls,), {"__module__": cls.__module__,
                                          "__qualname__": cls.__qualname__})
        return super().__new__(own)

    def __init__(self, machine: Machine, *, profile=None,
                 actions: ActionRegistry | Mapping[str, Callable] | None = None,
                 robot: Any = None, functions: Mapping[str, Callable] | None = None,
                 explain: bool = False, on_error: str = "raise",
                 file: str | None = None, chain_limit: int = CHAIN_LIMIT) -> None:
        if on_error not in ("raise", "log"):
            raise ValueError(f"on_error must be 'raise' or 'log', not {on_error!r}")
        self.machine = machine
        self.profile = profile
        self._on_error = on_error
        self.file = file
        self.error_count = 0
        """How many action or condition failures were logged (``on_error="log"``)."""
        validate_structure(machine, file)
        self._context = _condition_context(machine, profile)
        self.plan: Plan = build_plan(machine, translate_conditions(machine, self._context, file))
        self.timed: TimedPlan | None = (
            build_timed_plan(machine, self.plan, self._context, profile, file)
            if needs_timed(machine, self._context, profile) else None)
        """SPEC section 8 (time in state, parameters, decide-act): the timed step's plan;
        None when the design uses none of it (the plain step)."""
        self._leaf_rows = [(leaf.id, leaf.chain, leaf.action_ids) for leaf in self.plan.leaves]
        self._outcome_rows = [(o.leaf, o.transition) for o in self.plan.outcomes]
        self._decide_act = self.timed is not None and self.timed.decide_act
        self._action_functions = _bind_actions(machine, actions, file)
        self._bound = {a: f"_a{i}" for i, a in enumerate(self._action_functions)}
        self._chain_limit = chain_limit
        self._namespace = self._make_namespace(functions)
        self._variants: dict[bool, _Compiled] = {}
        self._on_step: list[Listener] = []
        self._on_transition: list[Listener] = []
        self._explain = bool(explain)
        self._placed_at = 0
        """The step count at the last reset() or resume(): no record until a step is made."""
        self._steps = 0
        """Steps numbered so far (the timed step counts its own: see :attr:`steps_done`)."""
        self._current: int | None = None
        """The number of the step being made by :meth:`step_record` (None outside one)."""
        self._last: StepRecord | None = None
        """The record of the last numbered step of the plain step."""
        self._compiled = self._variant(self._explain)
        self.robot = robot if robot is not None else self.default_robot()
        self._install()

    def __repr__(self) -> str:
        return (f"Engine({self.machine.name or 'machine'!r}, state={self.active_state}, "
                f"steps={self.steps_done})")

    @property
    def on_error(self) -> str:
        """``"raise"``: a failing action or condition raises StepError; ``"log"``: it is
        logged (logger ``fsc.engine``) and the step goes on (a failed condition is false)."""
        return self._on_error

    # ---- the robot ---------------------------------------------------------------------

    def default_robot(self) -> InputRobot:
        """A robot with every profile field at its initial value (no profile: no field)."""
        return InputRobot.for_profile(self.profile)

    @property
    def robot(self) -> Any:
        return self._robot

    @robot.setter
    def robot(self, robot: Any) -> None:
        """Attach any robot: an object with attributes (nested objects), or a dict."""
        self._robot = robot
        # Conditions read a view (dicts get attribute access); actions get the robot itself.
        self._namespace["robot"] = condition_view(robot)
        self._namespace["_raw"] = robot

    # ---- stepping ----------------------------------------------------------------------

    def step(self) -> str | None:  # replaced per instance by the compiled step
        """Run one planner step; return the id of the transition taken, or None.

        A design that uses time (SPEC section 8) takes ``step(now=None)``: the step's time
        in seconds, never earlier than the last one's (EngineError otherwise); None:
        ``k * period``. Its ``step`` accepts ``now`` only when :attr:`timed` is set."""
        raise AssertionError("unreachable: __init__ installs the compiled step")

    def step_record(self, now: float | None = None) -> StepRecord:
        """Run one planner step, numbered, and return its trace record (listeners are told).
        ``now``: the step's time for a design that uses time (see :meth:`step`); ignored by
        one that does not (its step keeps no clock)."""
        compiled = self._compiled
        if compiled.timed:
            if now is None:
                compiled.step(self)
            else:
                compiled.step(self, now)
            record = self.last_record
            assert record is not None, "a step was just made"
        else:
            before = compiled.get()[0]
            self._current = self._steps
            try:
                taken = compiled.step(self)
            finally:
                self._current = None
                self._steps += 1  # a failed step was made too, as far as it went
            state, active, actions = self._leaf_rows[before]
            checked = compiled.get()[1] if self._explain else None
            # checked is None when explain mode was switched on after the last step
            record = self._last = _new_record(StepRecord, (
                self._steps - 1, state, active, actions, taken,
                tuple(checked) if checked is not None else None, None, *_UNSET))
        if self._on_step or self._on_transition:
            for listener in list(self._on_step):
                listener(record)
            if record.transition is not None:
                for listener in list(self._on_transition):
                    listener(record)
        return record

    def run(self, steps: int | None = None, inputs: Iterable[Mapping[str, Any]] | None = None
            ) -> list[StepRecord]:
        """Step ``steps`` times (default: once per input line), applying each input line
        (flattened, dotted names) to the robot before its step; fields keep their values."""
        lines = list(inputs or [])
        count = len(lines) if steps is None else steps
        apply = getattr(self._robot, "apply", None)
        timed = self.timed is not None
        last_time = None
        records = []
        for i in range(count):
            now = None
            if i < len(lines):
                if apply is None:
                    raise TypeError("run(inputs=...) needs an InputRobot (the default robot)")
                line = lines[i]
                if TIME_KEY in line:
                    try:
                        now = last_time = input_time(line[TIME_KEY], last_time)
                    except ValueError as exc:
                        raise EngineError(f"inputs line {i + 1}: {exc}") from None
                apply(line)
            records.append(self.step_record(now if timed else None))
        return records

    def reset(self) -> None:
        """Back to before the first step: the initial configuration, step 0."""
        self._place(self.plan.initial_leaf, 0)

    def resume(self, state_id: str, step: int = 0) -> None:
        """Go on from state ``state_id`` as if ``step`` steps had been made.

        ``state_id`` becomes active from the next step on, with its ancestors; a composite
        state is entered as a transition enters it, down its initial children to a leaf. The
        next step runs that leaf's chain and is numbered ``step`` (``steps_done == step``);
        until then :attr:`last_record` and :attr:`last_transition` are None (no step was made
        here). Listeners and explain mode are kept. Raises :class:`EngineError` when the
        design has no state ``state_id`` (the engine is left as it was).
        """
        leaf = self.plan.entries.get(state_id)
        if leaf is None:
            from fsc.suggest import suggest

            best = suggest(str(state_id), self.plan.entries)
            hint = f"; did you mean {best!r}?" if best else ""
            raise EngineError(f"cannot resume in state {state_id!r}: the design "
                              f"{self.machine.name or 'machine'!r} has no such state{hint}")
        if isinstance(step, bool) or not isinstance(step, int) or step < 0:
            raise ValueError(f"step must be a whole number of steps, 0 or more, not {step!r}")
        self._place(leaf, step)

    def _place(self, leaf: int, step: int) -> None:
        # Every compiled variant keeps its own position: move them all, so switching explain
        # mode later goes on from here too.
        for variant in self._variants.values():
            variant.place(leaf, step)
        self._placed_at = self._steps = step
        self._last = None

    # ---- what is active ----------------------------------------------------------------

    @property
    def steps_done(self) -> int:
        """Steps numbered so far (by :meth:`step_record`, :meth:`run`, listeners; and every
        ``step()`` of a design that keeps a clock), counting from :meth:`reset`/:meth:`resume`."""
        return self._compiled.get()[0] if self._compiled.timed else self._steps

    @property
    def active_state(self) -> str:
        """The active leaf (from the next step on, if a transition was just taken)."""
        return self.plan.leaves[self._compiled.leaf()].id

    @property
    def active_chain(self) -> tuple[str, ...]:
        """The whole active configuration, outermost state first."""
        return self.plan.leaves[self._compiled.leaf()].chain

    @property
    def last_transition(self) -> str | None:
        """The transition taken at the end of the last numbered step (None: none, or no
        step yet)."""
        record = self.last_record
        return record.transition if record is not None else None

    @property
    def last_record(self) -> StepRecord | None:
        """The SPEC section 7 record of the last numbered step (None before the first one;
        see :attr:`steps_done`)."""
        if not self._compiled.timed:
            return self._last
        n, s, o, tn, checked = self._compiled.get()
        if n == self._placed_at:  # no step since reset() or resume() (or ever)
            return None
        # (state, active, actions) per leaf, and (leaf, transition) per outcome, precomputed:
        # listeners get a record every step, so building one must be cheap.
        if self._decide_act:  # the actions ran in the leaf the decision led to
            leaf, transition = s, (self._outcome_rows[o][1] if tn == n else None)
        elif tn == n:  # the last step took a transition: it ran in the outcome's leaf
            leaf, transition = self._outcome_rows[o]
        else:  # it took none, so it ran in the leaf still active
            leaf, transition = s, None
        state, active, actions = self._leaf_rows[leaf]
        args = None
        if self.timed is not None and self.timed.has_args[leaf]:
            clock = self._compiled.clock
            assert clock is not None
            args = record_args(self.timed.calls[leaf], clock()[0])
        # checked is None when explain mode was switched on after the last step
        return _new_record(StepRecord, (n - 1, state, active, actions, transition,
                                        tuple(checked) if checked is not None else None, args,
                                        *_UNSET))

    def state_clock(self) -> tuple[tuple[str, float, int], ...]:
        """(state id, state.time, state.steps) of each state of the chain whose actions ran
        in the last step (its record's ``active``), outermost first (SPEC section 8.1); ()
        before the first step, and for a design that uses no section 8 feature (its plain
        step keeps no clock)."""
        clock = self._compiled.clock
        if clock is None:  # the plain step keeps no entry steps: only the engine's own
            return ()
        n, s, _, _, _ = self._compiled.get()
        if n == self._placed_at:
            return ()
        record = self.last_record
        # act-decide: a transition taken in the last step enters its states at the next one,
        # so until then the entry steps and times are still those of the chain that ran
        chain = record.active if record is not None else self.plan.leaves[s].chain
        _, now, entry_steps, entry_times = clock()
        k = n - 1
        return tuple((state, now - entry_times[d], k - entry_steps[d])
                     for d, state in enumerate(chain))

    # ---- explain and listeners ---------------------------------------------------------

    @property
    def explain(self) -> bool:
        """Record every condition evaluated in each step (``StepRecord.checked``)."""
        return self._explain

    @explain.setter
    def explain(self, on: bool) -> None:
        on = bool(on)
        if on == self._explain:
            return
        before = self._compiled
        self._explain = on
        self._compiled = self._variant(on)
        if before.timed:
            self._compiled.put(*before.get()[:4])
        else:
            self._compiled.put(before.get()[0])
        self._install()

    def add_listener(self, on_step: Listener | None = None,
                     on_transition: Listener | None = None) -> Callable[[], None]:
        """Call ``on_step(record)`` after every step and ``on_transition(record)`` after every
        step that took a transition (the engine is already in the new configuration).
        Returns a function that removes these listeners."""
        if on_step is not None:
            self._on_step.append(on_step)
        if on_transition is not None:
            self._on_transition.append(on_transition)
        self._install()

        def remove() -> None:
            for listeners, listener in ((self._on_step, on_step),
                                        (self._on_transition, on_transition)):
                if listener is not None and listener in listeners:
                    listeners.remove(listener)
            self._install()

        return remove

    # ---- internals ---------------------------------------------------------------------

    def _install(self) -> None:
        """Make ``self.step`` the plain compiled step, or a wrapper when someone listens."""
        fast = self._compiled.step
        if not (self._on_step or self._on_transition):
            # Each Engine has its own subclass (__new__), so this replaces only its step.
            type(self).step = fast  # type: ignore[method-assign]
            return

        def step(engine: Engine, now: float | None = None) -> str | None:
            return engine.step_record(now).transition  # numbered, listeners told

        type(self).step = step  # type: ignore[method-assign, assignment]  # as above

    def _variant(self, explain: bool) -> _Compiled:
        if explain not in self._variants:
            if self.timed is not None:
                generated = generate_timed(self.plan, self.timed, self._bound,
                                           explain=explain, resume=self._on_error == "log")
            else:
                generated = generate(self.plan, self._bound, explain=explain,
                                     resume=self._on_error == "log",
                                     chain_limit=self._chain_limit)
            self._variants[explain] = _Compiled(generated, self.machine.name or "machine",
                                                self._namespace)
        return self._variants[explain]

    def _make_namespace(self, functions: Mapping[str, Callable] | None) -> dict[str, Any]:
        from fsc.conditions.runtime import runtime_globals

        # No built-ins: conditions reach only what the translator emits and the condition
        # runtime provides; the generated code itself names `_bool` and `_Exception`.
        declared = [name for name, f in self._context.functions.items() if not f.builtin]
        namespace = runtime_globals(functions, declared)
        namespace["_bool"] = bool
        namespace["_Exception"] = Exception
        for outcome_index, outcome in enumerate(self.plan.outcomes):
            if outcome.transition is not None:
                namespace[f"_t{outcome_index}"] = outcome.transition
        for action_id, name in self._bound.items():
            namespace[name] = self._action_functions[action_id]
        namespace["_fail"] = self._fail
        namespace["_fail_at"] = self._fail_at
        if self.timed is not None:
            namespace.update(timed_globals(self.timed.period, _backwards))
        return namespace

    def _fail_at(self, exc: Exception, n: int | None) -> None:
        """The whole-step ``try`` caught ``exc``: find where from the line, then fail."""
        site = self._compiled.site_of(exc)
        if site is None:  # not an action or a condition: an engine bug, shown as it is
            raise exc
        self._fail(exc, site, n)

    def _fail(self, exc: Exception, site_index: int, n: int | None) -> None:
        """A condition or an action raised: raise a StepError, or log it and go on. ``n``:
        the timed step's count (this step's number + 1); the plain step gives None, and the
        number is :meth:`step_record`'s (None in a bare ``step()``: it numbers nothing)."""
        site = self._compiled.sites[site_index]
        error = StepError(step=n - 1 if n is not None else self._current, state=site.leaf,
                          kind=site.kind, element=site.element, owner=site.owner,
                          detail=site.detail.strip(), cause=exc)
        if self._on_error == "raise":
            raise error from exc
        self.error_count += 1
        log.error("%s", error)
        return None


def _backwards(now: float, last: float, n: int) -> None:
    raise EngineError(f"step {n}: time {now!r} s is earlier than the last step's {last!r} s "
                      "(a step's time never goes backwards)")


def _condition_context(machine: Machine, profile):
    from fsc.conditions.context import ConditionContext

    return ConditionContext.for_design(machine, profile)


def _bind_actions(machine: Machine, actions, file: str | None) -> dict[str, Callable]:
    """Action id -> callable for every action the design uses (none without bindings).

    Given bindings must cover every action of the design: a missing one is a load error
    rather than a silent no-op on the field.
    """
    if actions is None:
        return {}
    bound: dict[str, Callable] = {}
    for state in machine.all_states():
        for action in state.actions:
            function = actions.get(action.id)
            if function is None:
                where = action.source
                raise EngineLoadError(
                    f"state {state.id}: action {action.id} has no Python binding "
                    f"(bound: {', '.join(sorted(actions)) or 'none'})", file=file,
                    line=where.line if where else None, column=where.column if where else None,
                    element=state.id)
            if not callable(function):
                raise EngineLoadError(f"action {action.id}: {function!r} is not callable",
                                      file=file, element=state.id)
            bound[action.id] = function
    return bound
