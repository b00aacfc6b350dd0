"""The step of a design that uses SPEC section 8: time in state, action parameters, and the
decide-act order; compiled, like the plain step (:mod:`fsc.engine.compiler`), into Python.

A design without these features never comes here, so its step pays nothing for them. Here the
generated ``_step(self, now=None)`` also keeps:

* the time of the step (``_now``: the host's ``now``, else ``k * period``, one multiplication
  in double precision) and, per depth of the active chain, the entry step and entry time of
  the state at that depth (``_es0``/``_et0``...). A transition taken notes from which depth its
  states are entered (``_p``, the outcome's *keep*: the chain's common states that are proper
  ancestors of the target keep their entry); in act-decide the entered states get the next
  step and its time when that step starts, in decide-act the current ones at once;
* ``state.time`` of a condition or parameter reads ``(_now - _etD)`` and ``state.steps``
  ``(_n - 1 - _esD)``, D being the depth of the state that holds it;
* an action with parameters gets them as keyword arguments, each evaluated just before the
  action runs (after the previous action changed the robot), coerced to the declared type; the
  dicts of the last step are kept for its record (``args``);
* per leaf one function (``_fN``) that runs its actions and then decides; in decide-act
  two, one that decides (``_dN``) and one that acts (``_xN``), called in that order.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from fsc.engine.compiler import Generated, Site, _Writer
from fsc.engine.errors import EngineLoadError
from fsc.engine.plan import Leaf, Plan
from fsc.model import DECIDE_ACT, Machine, Param, State
from fsc.platform.profile import ParamDecl

DEFAULT_PERIOD = 0.01
"""Seconds per step when the design has no platform (SPEC section 8.1)."""


@dataclass(frozen=True)
class Call:
    """One action of a leaf as the timed step runs it."""

    owner: str
    action: str
    depth: int
    """Depth of ``owner`` in the leaf's chain (0: outermost)."""
    params: tuple[tuple[str, str], ...]
    """(name, Python source of its value, already coerced), in record order."""


@dataclass(frozen=True)
class TimedPlan:
    """What the timed step needs beyond the plain plan."""

    calls: tuple[tuple[Call, ...], ...]
    """Per leaf, its actions."""
    checks: tuple[tuple[str | None, ...], ...]
    """Per leaf, per check of the plain plan: the condition's Python source with the state
    clock of its owner (None: always true)."""
    keep: tuple[int, ...]
    """Per outcome: the chain depth from which states are (re-)entered; the depth of the
    whole chain when nothing is entered (no transition, or a targetless one)."""
    depth: int
    """The longest chain."""
    decide_act: bool
    period: float
    has_args: tuple[bool, ...]
    """Per leaf: whether a step there has ``args`` (an action with parameters)."""


def needs_timed(machine: Machine, context, profile) -> bool:
    """True when the design needs the timed step: decide-act, an action with parameters
    (given, or declared by the profile), or a condition reading ``state.time`` or
    ``state.steps``."""
    from fsc.conditions.analysis import cached_analysis
    from fsc.conditions.translate import uses_state

    if machine.step_order == DECIDE_ACT:
        return True
    for state in machine.all_states():
        for action in state.actions:
            decl = profile.actions.get(action.id) if profile is not None else None
            if action.params or (decl is not None and decl.params):
                return True
    return any(not t.lang and uses_state(cached_analysis(t.cond, context=context).expr)
               for _, t in machine.all_transitions())


def period_of(profile) -> float:
    return float(profile.period) if profile is not None else DEFAULT_PERIOD


NEVER = float("-inf")
"""The time before the first step: any first ``now`` is later."""


def timed_globals(period: float, backwards) -> dict[str, Any]:
    """The names the timed step refers to besides those of the plain step."""
    return {"_period": float(period), "_float": float, "_NEVER": NEVER,
            "_backwards": backwards}


def build_timed_plan(machine: Machine, plan: Plan, context, profile, file: str | None
                     ) -> TimedPlan:
    """Translate parameters and state-reading conditions per owner depth; compute each
    outcome's entry depth."""
    from fsc.conditions.analysis import analyse_condition
    from fsc.conditions.translate import to_python, uses_state
    from fsc.ends import leaf_indices, uses_ends
    from fsc.engine.conditions import end_names

    by_id = {s.id: s for s in machine.all_states()}
    transitions = {t.id: t for _, t in machine.all_transitions()}
    calls: list[tuple[Call, ...]] = []
    checks: list[tuple[str | None, ...]] = []
    has_args: list[bool] = []
    translated: dict[tuple[str, int], str] = {}
    for leaf in plan.leaves:
        leaf_calls: list[Call] = []
        for depth, state_id in enumerate(leaf.chain):
            for action in by_id[state_id].actions:
                leaf_calls.append(Call(state_id, action.id, depth, tuple(
                    _params(by_id[state_id], action, depth, context, profile, file,
                            translated))))
        calls.append(tuple(leaf_calls))
        has_args.append(any(c.params for c in leaf_calls))
        leaf_checks: list[str | None] = []
        for check in leaf.checks:
            if check.python is None:
                leaf_checks.append(None)
                continue
            analysis = analyse_condition(check.cond, context=context)
            if uses_state(analysis.expr):
                assert analysis.expr is not None
                depth = leaf.chain.index(check.owner)
                names = _clock(depth)
                if uses_ends(analysis.expr):
                    names.update(end_names(by_id[check.owner], leaf_indices(machine)))
                leaf_checks.append(to_python(analysis.expr, context, state_names=names))
            else:
                leaf_checks.append(check.python)
        checks.append(tuple(leaf_checks))
    keep = tuple(_keep(plan, o.leaf, o.next_leaf, transitions[o.transition].target
                       if o.transition is not None else None, by_id)
                 for o in plan.outcomes)
    return TimedPlan(tuple(calls), tuple(checks), keep,
                     max(len(leaf.chain) for leaf in plan.leaves),
                     machine.step_order == DECIDE_ACT, period_of(profile), tuple(has_args))


def _clock(depth: int) -> dict[str, str]:
    return {"time": f"_now - _et{depth}", "steps": f"_n - 1 - _es{depth}"}


def _keep(plan: Plan, leaf: int, next_leaf: int, target: str | None,
          by_id: Mapping[str, State]) -> int:
    old = plan.leaves[leaf].chain
    if target is None:
        return len(old)
    new = plan.leaves[next_leaf].chain
    common = 0
    while common < min(len(old), len(new)) and old[common] == new[common]:
        common += 1
    # The target itself is exited and entered again (a self loop, an ancestor target).
    return min(common, new.index(target))


def _params(state: State, action, depth: int, context, profile, file: str | None,
            cache: dict) -> list[tuple[str, str]]:
    """(name, Python source) of the action's arguments: the profile's declared parameters in
    declaration order (a default where none is given), else the given ones in document
    order. Raises EngineLoadError for what the checker reports as an error."""
    from fsc.conditions.analysis import analyse_expression
    from fsc.conditions.translate import to_python

    given = {p.name: p for p in action.params}
    decl = profile.actions.get(action.id) if profile is not None else None
    out: list[tuple[str, str]] = []
    if decl is None:
        order: list[tuple[str, Param | None, ParamDecl | None]] = [
            (p.name, p, None) for p in action.params]
    else:
        for p in action.params:
            if p.name not in decl.params:
                raise _param_error(f"action {action.id} has no parameter {p.name!r}", state,
                                   p, file, "name")
        order = []
        for name, pd in decl.params.items():
            if name not in given and pd.default is None:
                raise _param_error(f"action {action.id} needs parameter {name!r}", state,
                                   action, file, None)
            order.append((name, given.get(name), pd))
    for name, param, pd in order:
        if param is None:
            assert pd is not None, "a parameter not given has a declared default"
            out.append((name, repr(pd.default)))
            continue
        analysis = analyse_expression(param.expr, context=context,
                                      expected=pd.type if pd is not None else None,
                                      what=f"parameter {name} of {action.id}")
        if analysis.expr is None or analysis.errors:
            first = analysis.errors[0].message if analysis.errors else "no expression"
            raise _param_error(f"action {action.id}, parameter {name}: {first}", state, param,
                               file, "expr")
        source = to_python(analysis.expr, context, state_names=_clock(depth),
                           condition=False)
        if pd is not None and pd.type == "float":
            source = f"_float({source})"
        out.append((name, source))
    return out


def _param_error(message: str, state: State, element, file: str | None,
                 attribute: str | None) -> EngineLoadError:
    source = element.source
    line, column = (source.of(attribute) if attribute else (source.line, source.column)) \
        if source is not None else (None, None)
    shown = source.file if source is not None and source.file else file
    return EngineLoadError(f"state {state.id}: {message}", file=shown, line=line,
                           column=column, element=state.id)


# ---- generating the step --------------------------------------------------------------------


def generate_timed(plan: Plan, timed: TimedPlan, bound: Mapping[str, str], *, explain: bool,
                   resume: bool) -> Generated:
    """Source defining ``_factory() -> (_step, _get, _put, _clock)``; see the module
    docstring. ``_clock()`` returns ``(args of the last step, now, entry steps, entry
    times)``."""
    resume = resume or explain
    out = _Writer()
    depth = timed.depth
    entries = [f"_es{d}" for d in range(depth)] + [f"_et{d}" for d in range(depth)]
    out(0, "def _factory():")
    for name in ("_n = 0", f"_s = {plan.initial_leaf}", "_o = -1", "_tn = -1", "_ck = None",
                 "_ar = None", "_p = 0", "_now = _NEVER"):
        out(1, name)
    for d in range(depth):
        out(1, f"_es{d} = 0")
        out(1, f"_et{d} = 0.0")
    decide_nonlocal = "nonlocal _s, _o, _tn, _p" + (", _ck" if explain else "")
    for leaf in plan.leaves:
        if timed.decide_act:  # decide, enter, then act: two functions per leaf
            out(1, f"def _x{leaf.index}():")
            out(2, "nonlocal _ar")
            out(2, "pass")
            _actions(out, 2, leaf, timed, bound, resume)
            out(1, f"def _d{leaf.index}():")
            out(2, decide_nonlocal)
            _decide(out, leaf, timed, explain, resume)
        else:  # act, then decide: one function per leaf
            out(1, f"def _f{leaf.index}():")
            out(2, decide_nonlocal + ", _ar")
            _actions(out, 2, leaf, timed, bound, resume)
            _decide(out, leaf, timed, explain, resume)
    if timed.decide_act:
        out(1, "_X = (" + "".join(f"_x{leaf.index}, " for leaf in plan.leaves) + ")")
        out(1, "_D = (" + "".join(f"_d{leaf.index}, " for leaf in plan.leaves) + ")")
    else:
        out(1, "_F = (" + "".join(f"_f{leaf.index}, " for leaf in plan.leaves) + ")")
    out(1, "def _step(self, now=None):")
    out(2, "nonlocal _n, _now, _p, " + ", ".join(entries))
    out(2, "if now is None:")
    out(3, "now = _n * _period")
    out(2, "elif not now >= _now:")
    out(3, "_backwards(now, _now, _n)")
    out(2, "_now = now")
    _enter(out, 2, depth, "_n")
    out(2, "_n += 1")

    def body(i: int) -> None:
        if timed.decide_act:
            out(i, "_r = _D[_s]()")
            _enter(out, i, depth, "_n - 1")
            out(i, "_X[_s]()")
        else:
            out(i, "_r = _F[_s]()")

    if resume:
        body(2)
    else:
        out(2, "try:")
        body(3)
        out(2, "except _Exception as _e:")
        out(3, "_fail_at(_e, _n)")
        out(3, "_r = None")
    out(2, "return _r")
    out(1, "def _get():")
    out(2, "return _n, _s, _o, _tn, _ck")
    out(1, "def _put(n, s, o, tn):")
    out(2, "nonlocal _n, _s, _o, _tn, _ck, _ar, _p, _now")
    out(2, "_n = n")
    out(2, "_s = s")
    out(2, "_o = o")
    out(2, "_tn = tn")
    out(2, "_ck = None")
    out(2, "_ar = None")
    out(2, "_p = 0  # the whole chain is entered at the next step")
    out(2, "_now = _NEVER")
    out(1, "def _clock():")
    out(2, f"return _ar, _now, ({''.join(f'_es{d}, ' for d in range(depth))}), "
        f"({''.join(f'_et{d}, ' for d in range(depth))})")
    out(1, "return _step, _get, _put, _clock")
    return Generated("\n".join(out.lines) + "\n", out.sites, out.site_lines)


def _enter(out: _Writer, i: int, depth: int, step: str) -> None:
    """Give the states entered since ``_p`` (chain depth) this step and its time."""
    out(i, f"if _p < {depth}:")
    for d in range(depth):
        out(i + 1, f"if _p <= {d}:")
        out(i + 2, f"_es{d} = {step}")
        out(i + 2, f"_et{d} = now")
    out(i + 1, f"_p = {depth}")


def _actions(out: _Writer, i: int, leaf: Leaf, timed: TimedPlan, bound: Mapping[str, str],
             resume: bool) -> None:
    """The leaf's actions, at indent ``i``. Each parameter is evaluated into a local just
    before its action and passed as a keyword; the values of the step are kept as tuples
    (``_ar``) for its record."""
    args: list[str] = []
    for j, call in enumerate(calls_of(timed, leaf)):
        name = bound.get(call.action)
        site = Site("action", call.action, call.owner, leaf.id)
        if not call.params:
            args.append("None")
            if name is None:
                continue
            lines = [f"{name}(_raw)"]
        else:
            values = [f"_v{j}_{m}" for m in range(len(call.params))]
            lines = [f"{v} = {src}" for v, (_, src) in zip(values, call.params, strict=True)]
            lines.append(f"_v{j} = ({''.join(v + ', ' for v in values)})")
            args.append(f"_v{j}")
            if name is not None:
                if all(_keyword_safe(n) for n, _ in call.params):
                    keywords = ", ".join(f"{n}={v}" for (n, _), v in
                                         zip(call.params, values, strict=True))
                else:  # a parameter spelt like a Python keyword (``from``)
                    keywords = "**{" + ", ".join(f"{n!r}: {v}" for (n, _), v in
                                                 zip(call.params, values, strict=True)) + "}"
                lines.append(f"{name}(_raw, {keywords})")
        if resume:
            if call.params:
                out(i, f"_v{j} = None")
            out(i, "try:")
            index = out.site(site)
            for line in lines:
                out(i + 1, line)
            out(i, "except _Exception as _e:")
            out(i + 1, f"_fail(_e, {index}, _n)")
        else:
            for line in lines:
                out.site(site)
                out(i, line)
    if timed.has_args[leaf.index]:
        out(i, "_ar = (" + "".join(f"{a}, " for a in args) + ")")


def calls_of(timed: TimedPlan, leaf: Leaf) -> tuple[Call, ...]:
    return timed.calls[leaf.index]


def _keyword_safe(name: str) -> bool:
    import keyword

    return name.isidentifier() and not keyword.iskeyword(name)


def _decide(out: _Writer, leaf: Leaf, timed: TimedPlan, explain: bool, resume: bool) -> None:
    """The leaf's transitions in order, at indent 2 of its function; every path returns."""
    if explain:
        out(2, "_k = []")
    for check, python in zip(leaf.checks, timed.checks[leaf.index], strict=True):
        site = Site("transition", check.transition, check.owner, leaf.id, check.cond)
        take = [f"_o = {check.outcome}", "_tn = _n"]
        if check.next_leaf != leaf.index:
            take.append(f"_s = {check.next_leaf}")
        if timed.keep[check.outcome] < timed.depth:
            take.append(f"_p = {timed.keep[check.outcome]}")
        if explain:
            take.append("_ck = _k")
        take.append(f"return _t{check.outcome}")
        if explain:
            if python is None:
                out.site(site)
                out(2, "_v = True")
            else:
                out(2, "try:")
                index = out.site(site)
                out(3, f"_v = _bool({python})")
                out(2, "except _Exception as _e:")
                out(3, f"_v = _fail(_e, {index}, _n)")
            out(2, f"_k.append((_t{check.outcome}, _v))")
            out(2, "if _v:")
            for line in take:
                out(3, line)
            continue
        if python is None:
            for line in take:
                out(2, line)
            return
        if resume:
            out(2, "try:")
            index = out.site(site)
            out(3, f"if {python}:")
            for line in take:
                out(4, line)
            out(2, "except _Exception as _e:")
            out(3, f"_fail(_e, {index}, _n)")
        else:
            out.site(site)
            out(2, f"if {python}:")
            for line in take:
                out(3, line)
    if explain:
        out(2, "_ck = _k")
    out(2, "return None")


def record_args(calls: tuple[Call, ...], args: tuple | None) -> tuple[dict, ...]:
    """The ``args`` of a record: one dict per action (parameter -> value, from the values the
    step kept), ``{}`` for one without parameters or whose parameters failed."""
    if args is None:
        return tuple({} for _ in calls)
    return tuple({name: value for (name, _), value in zip(call.params, values, strict=True)}
                  if values is not None else {}
                  for call, values in zip(calls, args, strict=True))
