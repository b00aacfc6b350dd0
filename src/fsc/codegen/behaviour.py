"""SPEC section 8 for the code generators: time in state, action parameters, step order.

The view model asks here what a design needs beyond the paper's step, so that a design that
uses none of it is generated exactly as before and pays nothing for it:

* ``clock``: whether any condition or parameter reads ``state.time`` or ``state.steps``. Only
  then does the generated step count steps, know the time (the host's, else ``k * period``)
  and note, when a transition is taken, from which depth of the active chain states are
  entered; those states get their entry step and time when they are entered (SPEC 8.1);
* ``state_names(target, depth)``: how a translated expression reads the clock of the state
  at ``depth`` of the chain (the state that holds the transition or the action);
* each action call's parameters (the profile's declared order, defaults filled in, an int
  coerced for a float), translated for the target;
* ``keep``: per taken transition, the depth from which the next chain is entered.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from fsc.codegen.targets import CodegenError
from fsc.diagnostics import error
from fsc.model import DECIDE_ACT, Machine, Param, State
from fsc.platform.profile import ParamDecl

DEFAULT_PERIOD = 0.01
"""Seconds per step of a design without a platform (SPEC section 8.1)."""


def state_names(language: str, depth: int) -> dict[str, str]:
    """``state.time`` / ``state.steps`` of the state at ``depth`` in generated code."""
    if language == "cpp":
        return {"time": f"fsc_clock.now - fsc_clock.entry_time[{depth}]",
                "steps": f"fsc_clock.step - fsc_clock.entry_step[{depth}]"}
    return {"time": f"clock_now - entry_time_{depth}", "steps": f"k - entry_step_{depth}"}


@dataclass
class Behaviour:
    order: str
    clock: bool
    period: float
    depth: int
    """The longest active chain."""
    params: dict[tuple[str, int], list[dict]] = field(default_factory=dict)
    """(state id, action index) -> its arguments: ``name``, ``type``, ``code``."""
    param_exprs: list = field(default_factory=list)
    """Every parameter's tree (field types of a design without a platform)."""
    ends: bool = False
    """A condition reads ``state.done`` / ``state.aborted`` (:mod:`fsc.ends`): only then do
    generated C++ conditions get the active leaf."""


def depths(machine: Machine) -> dict[str, int]:
    """State id -> its depth in the tree (0: top level)."""
    out: dict[str, int] = {}

    def visit(states: list[State], depth: int) -> None:
        for state in states:
            out[state.id] = depth
            visit(state.children, depth + 1)

    visit(machine.states, 0)
    return out


def analyse(machine: Machine, profile, context) -> Behaviour:
    """What the design needs (see the module docstring); raises CodegenError for a parameter
    that the checker reports as an error."""
    from fsc.conditions.analysis import analyse_expression, cached_analysis
    from fsc.conditions.translate import uses_state
    from fsc.ends import uses_ends

    depth_of = depths(machine)
    clock = any(not t.lang and uses_state(cached_analysis(t.cond, context=context).expr)
                for _, t in machine.all_transitions())
    period = float(profile.period) if profile is not None and \
        getattr(profile, "period", None) is not None else DEFAULT_PERIOD
    behaviour = Behaviour(machine.step_order, clock, period,
                          max(depth_of.values(), default=0) + 1)
    for state in machine.all_states():
        for index, action in enumerate(state.actions):
            given = {p.name: p for p in action.params}
            decl = profile.actions.get(action.id) if profile is not None else None
            order: list[tuple[str, Param | None, ParamDecl | None]]
            if decl is None:
                order = [(p.name, p, None) for p in action.params]
            else:
                unknown = [p for p in action.params if p.name not in decl.params]
                if unknown:
                    raise _problem(f"state {state.id}: action {action.id} has no parameter "
                                   f"{unknown[0].name!r}", state.id)
                order = [(name, given.get(name), pd) for name, pd in decl.params.items()]
            args = behaviour.params.setdefault((state.id, index), [])
            for name, param, pd in order:
                kind = pd.type if pd is not None else None
                if param is None:
                    if pd is None or pd.default is None:
                        raise _problem(f"state {state.id}: action {action.id} needs parameter "
                                       f"{name!r}", state.id)
                    args.append({"name": name, "type": kind, "literal": pd.default})
                    continue
                analysis = analyse_expression(param.expr, context=context, expected=kind,
                                              what=f"parameter {name} of {action.id}")
                if analysis.expr is None or analysis.errors:
                    first = analysis.errors[0].message if analysis.errors else "no expression"
                    raise _problem(f"state {state.id}: action {action.id}, parameter {name}: "
                                   f"{first}", state.id)
                behaviour.param_exprs.append(analysis.expr)
                clock = clock or uses_state(analysis.expr)
                args.append({"name": name, "type": kind or analysis.type,
                             "expr": analysis.expr, "depth": depth_of[state.id]})
    behaviour.clock = clock
    behaviour.ends = any(not t.lang and uses_ends(cached_analysis(t.cond, context=context).expr)
                         for _, t in machine.all_transitions())
    return behaviour


def end_names(language: str, state: State, leaf_index: dict[str, int]) -> dict[str, str]:
    """``state.done`` / ``state.aborted`` of ``state``'s transitions in generated code: a
    test of the active leaf (Python's ``leaf``, the C++ condition's ``fsc_leaf``)."""
    from fsc.ends import cpp_names, ends_below, python_names

    if language == "cpp":
        return cpp_names(ends_below(state), leaf_index, "fsc_leaf")
    return python_names(ends_below(state), leaf_index, "leaf")


def translate_params(behaviour: Behaviour, context, language: str) -> None:
    """Fill each argument's ``code`` in ``language`` (after the context knows every field)."""
    from fsc.conditions import ConditionError
    from fsc.conditions.translate import to_cpp, to_python

    translate = to_cpp if language == "cpp" else to_python
    for (state_id, _), args in behaviour.params.items():
        for arg in args:
            if "literal" in arg:
                arg["code"] = _literal(arg["literal"], arg["type"], language)
                continue
            try:
                code = translate(arg["expr"], context, condition=False,
                                 state_names=state_names(language, arg["depth"]))
            except ConditionError as exc:
                raise _problem(f"state {state_id}: parameter {arg['name']}: {exc.message}",
                               state_id) from None
            if arg["type"] == "float":
                code = f"static_cast<double>({code})" if language == "cpp" else f"float({code})"
            arg["code"] = code


def _literal(value, kind: str | None, language: str) -> str:
    if kind == "float":
        value = float(value)
    if isinstance(value, bool):
        return ("true" if value else "false") if language == "cpp" else repr(value)
    if isinstance(value, float):
        text = repr(value)
        return text if any(c in text for c in ".en") or language != "cpp" else text + ".0"
    return repr(int(value))


def keep(old_chain: list[str], new_chain: list[str], target: str | None) -> int | None:
    """The depth from which a transition enters states (None: targetless, nothing entered):
    the chains' common states above the target keep their entry; the target itself is
    entered again (a self loop, an ancestor target)."""
    if target is None:
        return None
    common = 0
    while common < min(len(old_chain), len(new_chain)) and \
            old_chain[common] == new_chain[common]:
        common += 1
    return min(common, new_chain.index(target))


def is_decide_act(behaviour: Behaviour) -> bool:
    return behaviour.order == DECIDE_ACT


def _problem(message: str, element: str) -> CodegenError:
    return CodegenError(message, [error(message, element=element)])
