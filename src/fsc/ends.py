"""Target and aborted states, and the two names that read them: ``state.done``, ``state.aborted``.

A state may be marked as an end of the design it belongs to (``fsc:end="target"`` or
``"aborted"``, :attr:`fsc.model.State.end`), as CABSL's ``target_state`` / ``aborted_state``
and XABSL's ``target state`` are. A transition of a composite state S (an include is one once
resolved) reads them as two read-only booleans:

* ``state.done``: the first marked state on the active chain below S is marked ``target``;
* ``state.aborted``: it is marked ``aborted``.

"First marked" makes an end nested in an include behave as CABSL's ``action_done`` does: the
state directly inside S decides when it is marked (a target state that itself calls an option
is a target whatever that option is doing); an unmarked composite passes the question on to
its active child, so a design marked deep inside plain composites is read through them.

Both are a function of S and of the active leaf alone, so no back end keeps anything at run
time for them: each spells them as "the active leaf is one of these" (the engine and the
generated code: a membership test of the leaf index; SCXML: a disjunction of ``In()`` over the
first marked states). A design that does not read them is generated exactly as before.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from fsc.model import END_ABORTED, END_TARGET, Machine, State

END_NAMES: Mapping[str, str] = {"done": END_TARGET, "aborted": END_ABORTED}
"""``state.NAME`` -> the marking it asks about."""


def uses_ends(expr) -> bool:
    """True when a condition tree reads ``state.done`` or ``state.aborted``."""
    from fsc.conditions.nodes import Name, walk

    return expr is not None and any(
        isinstance(n, Name) and len(n.parts) == 2 and n.parts[0] == "state"
        and n.parts[1] in END_NAMES for n in walk(expr))


@dataclass(frozen=True)
class Ends:
    """For one composite state: the first marked states below it and the leaves they cover."""

    marked: Mapping[str, tuple[str, ...]]
    """Marking -> the first marked states below the state, document order (SCXML's ``In``)."""
    leaves: Mapping[str, tuple[str, ...]]
    """Marking -> the leaves below the state whose first marked state has that marking."""


def ends_below(state: State) -> Ends:
    """The first marked states below ``state`` and the leaves for which each name is true."""
    marked: dict[str, list[str]] = {END_TARGET: [], END_ABORTED: []}
    leaves: dict[str, list[str]] = {END_TARGET: [], END_ABORTED: []}

    def visit(s: State, end: str | None) -> None:
        if end is None and s.end is not None:
            end = s.end
            marked[end].append(s.id)
        if not s.children:
            if end is not None:
                leaves[end].append(s.id)
            return
        for child in s.children:
            visit(child, end)

    for child in state.children:
        visit(child, None)
    return Ends({k: tuple(v) for k, v in marked.items()},
                {k: tuple(v) for k, v in leaves.items()})


def end_leaves(machine: Machine, owners: Iterable[str]) -> dict[str, Ends]:
    """:func:`ends_below` of each state id in ``owners`` (the states whose transitions read
    ``state.done`` / ``state.aborted``)."""
    wanted = set(owners)
    return {s.id: ends_below(s) for s in machine.all_states() if s.id in wanted}


def readers(machine: Machine, analyse) -> dict[str, State]:
    """Transition id -> the state holding it, for each transition whose condition reads
    ``state.done`` / ``state.aborted``; ``analyse(cond)`` gives the condition's tree (or
    None)."""
    found: dict[str, State] = {}
    for state, t in machine.all_transitions():
        if not t.lang and uses_ends(analyse(t.cond)):
            found[t.id] = state
    return found


def leaf_indices(machine: Machine) -> dict[str, int]:
    """Leaf id -> its index as every back end numbers the leaves: the atomic states in
    document order."""
    return {s.id: i for i, s in enumerate(s for s in machine.all_states() if not s.children)}


def python_names(ends: Ends, leaf_index: Mapping[str, int], leaf: str) -> dict[str, str]:
    """``state.done`` / ``state.aborted`` as Python over the variable ``leaf`` holding the
    active leaf's index (``False`` when no leaf below the state can make it true)."""
    return {name: _membership(ends.leaves[end], leaf_index, leaf, "False", " or ")
            for name, end in END_NAMES.items()}


def cpp_names(ends: Ends, leaf_index: Mapping[str, int], leaf: str) -> dict[str, str]:
    """The same in C++ (``leaf == 3 || leaf == 5``; ``false`` when none can)."""
    return {name: _membership(ends.leaves[end], leaf_index, leaf, "false", " || ")
            for name, end in END_NAMES.items()}


def _membership(leaves: tuple[str, ...], leaf_index: Mapping[str, int], leaf: str,
                never: str, join: str) -> str:
    indices = sorted(leaf_index[s] for s in leaves)
    if not indices:
        return never
    return join.join(f"{leaf} == {i}" for i in indices)


def ecmascript_names(ends: Ends) -> dict[str, str]:
    """The same for an SCXML data model: ``In('M1') || In('M2')`` over the first marked
    states (``false`` when there are none)."""
    def any_in(states: tuple[str, ...]) -> str:
        return " || ".join(f"In('{s}')" for s in states) if states else "false"

    return {name: any_in(ends.marked[end]) for name, end in END_NAMES.items()}
