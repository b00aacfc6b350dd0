"""The machine flattened into what a step needs: SPEC section 2 decided once, at load.

For every leaf (atomic state) the plan holds the chain of states active with it, the actions
that run while it is active (outermost state first), and the transitions it checks (its own,
then its parent's, and so on outward), each with the leaf that becomes active when it is taken.
An *outcome* is one (leaf, transition taken or none) pair; the trace line of a step is a
function of its outcome and the step number alone, so the compiled step only has to remember
which outcome happened.

Nothing here evaluates a condition: conditions arrive as Python source already re-emitted by
the condition translator (see :mod:`fsc.engine.conditions`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from fsc.engine.errors import EngineLoadError
from fsc.model import Machine, State, is_full_id, is_identifier


@dataclass(frozen=True)
class Check:
    """One transition as seen from one leaf."""

    transition: str
    owner: str
    """The state that holds the transition (the leaf or an ancestor)."""
    cond: str
    """The condition as written (for messages)."""
    python: str | None
    """The condition as checked Python source; None: empty, always true."""
    outcome: int
    next_leaf: int


@dataclass(frozen=True)
class Leaf:
    index: int
    id: str
    chain: tuple[str, ...]
    actions: tuple[tuple[str, str], ...]
    """(state id, action id) in run order: outermost state first, each in its order."""
    checks: tuple[Check, ...]
    none_outcome: int
    """The outcome of a step that takes no transition."""

    @property
    def action_ids(self) -> tuple[str, ...]:
        return tuple(a for _, a in self.actions)


@dataclass(frozen=True)
class Outcome:
    leaf: int
    transition: str | None
    next_leaf: int


@dataclass(frozen=True)
class Plan:
    leaves: tuple[Leaf, ...]
    outcomes: tuple[Outcome, ...]
    initial_leaf: int
    entries: Mapping[str, int] = field(default_factory=dict)
    """State id (every state, composite ones included) -> the leaf active once it is entered:
    the state itself, or its initial descendant."""


def _where(element, file: str | None, attribute: str | None = None) -> dict:
    source = getattr(element, "source", None)
    if source is None:
        return {"file": file}
    line, column = source.of(attribute) if attribute else (source.line, source.column)
    return {"file": file, "line": line, "column": column}


def initial_leaf(state: State) -> State:
    """The leaf entered when ``state`` is entered: its initial child, recursively."""
    while (child := state.initial_child) is not None:  # None exactly when a leaf
        state = child
    return state


def validate_structure(machine: Machine, file: str | None = None) -> None:
    """Refuse, with a located message, what the engine cannot run."""
    if not machine.states:
        raise EngineLoadError("the design has no states", file=file)
    if machine.initial_state is None:
        raise EngineLoadError(f"the initial state {machine.initial!r} does not exist",
                              **_where(machine, file, "initial"))
    seen_states = _unique_ids(machine.all_states(), "state", file)
    _unique_ids((t for _, t in machine.all_transitions()), "transition", file)
    for state in machine.all_states():
        if state.src is not None:
            raise EngineLoadError(
                f"state {state.id}: it reuses {state.src!r}, which is not resolved here: open "
                "the design with fsc.app.open_design (or fsc.includes.resolve_includes) first",
                element=state.id, **_where(state, file, "src"))
        if state.initial is not None and all(c.id != state.initial for c in state.children):
            raise EngineLoadError(
                f"state {state.id}: initial child {state.initial!r} is not one of its children",
                element=state.id, **_where(state, file, "initial"))
        for action in state.actions:
            if not is_identifier(action.id):
                raise EngineLoadError(f"state {state.id}: action id {action.id!r} is not an "
                                      "identifier", element=state.id, **_where(action, file))
    for _, transition in machine.all_transitions():
        if transition.target is not None and transition.target not in seen_states:
            raise EngineLoadError(
                f"transition {transition.id}: target {transition.target!r} does not exist",
                element=transition.id, **_where(transition, file, "target"))


def _unique_ids(elements, kind: str, file: str | None) -> set[str]:
    """The ids of ``elements``; raises at the first invalid or repeated one."""
    seen: set[str] = set()
    for element in elements:
        if not is_full_id(element.id):  # dotted: the full id of an included element
            raise EngineLoadError(f"{kind} id {element.id!r} is not an identifier",
                                  element=element.id, **_where(element, file, "id"))
        if element.id in seen:
            raise EngineLoadError(f"two {kind}s have the id {element.id!r}",
                                  element=element.id, **_where(element, file, "id"))
        seen.add(element.id)
    return seen


def build_plan(machine: Machine, conditions: dict[str, str | None]) -> Plan:
    """Flatten a validated machine; ``conditions`` maps transition id -> Python source."""
    by_id: dict[str, State] = {}
    chains: dict[str, list[State]] = {}

    def visit(states: list[State], above: list[State]) -> None:
        for state in states:
            by_id[state.id] = state
            chains[state.id] = above + [state]
            visit(state.children, chains[state.id])

    visit(machine.states, [])
    leaf_states = [s for s in machine.all_states() if not s.children]
    index = {s.id: i for i, s in enumerate(leaf_states)}
    leaves: list[Leaf] = []
    outcomes: list[Outcome] = []
    for i, leaf in enumerate(leaf_states):
        chain = chains[leaf.id]
        checks: list[Check] = []
        for owner in reversed(chain):
            if checks and checks[-1].python is None:
                break  # an unconditional transition: nothing after it is ever checked
            for t in owner.transitions:
                # Targetless: the configuration stays; a target: enter it, down to a leaf
                # (re-entering the source or an ancestor lands on its initial leaf again).
                nxt = i if t.target is None else index[initial_leaf(by_id[t.target]).id]
                checks.append(Check(t.id, owner.id, t.cond, conditions[t.id],
                                    len(outcomes), nxt))
                outcomes.append(Outcome(i, t.id, nxt))
                if conditions[t.id] is None:
                    break
        none = len(outcomes)
        outcomes.append(Outcome(i, None, i))
        leaves.append(Leaf(
            index=i,
            id=leaf.id,
            chain=tuple(s.id for s in chain),
            actions=tuple((s.id, a.id) for s in chain for a in s.actions),
            checks=tuple(checks),
            none_outcome=none,
        ))
    entries = MappingProxyType({state_id: index[initial_leaf(state).id]
                                for state_id, state in by_id.items()})
    start = machine.initial_state
    assert start is not None, "validate_structure refuses a design without states"
    return Plan(tuple(leaves), tuple(outcomes), index[initial_leaf(start).id], entries)
