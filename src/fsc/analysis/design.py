"""The guard analysis of a whole design: findings per transition and per state.

Every atomic state gives one chain (:mod:`fsc.analysis.guards`): its transitions, then its
ancestors'. A transition of a composite state sits in the chain of every atomic state inside
it, so it is *shadowed* only when it is shadowed in every one of them (the covering transitions
are those of all of them); it is *dead* when its guard alone is unsatisfiable. A state is
*unreachable* when every way to it goes through transitions that can never fire.

=========================  =======  ===========================================================
code                       level    finding
=========================  =======  ===========================================================
``dead-transition``        warning  the guard is never true (no input makes it true)
``shadowed-transition``    warning  whenever the guard is true an earlier transition is taken:
                                    names a minimal set of those (``related``)
``overlapping-transitions`` note    two guards of a chain can be true at once (priority takes
                                    the first); ``witness``: inputs making both true
``stuck-state``            warning  the state has transitions and none can ever be true
``unreachable-state``      warning  (with :func:`reachable_with`) only transitions that can
                                    never fire lead to the state
``opaque-condition``       note     raw target code the analysis cannot see into: it assumes
                                    the guard may be true or false
``guard-unknown``          note     the solver could not decide a query in its time limit:
                                    nothing is claimed about the transition
``guard-analysis-pending`` note     (with a time budget) states left to prove in a later pass
=========================  =======  ===========================================================
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from fsc.analysis.guards import (
    CHAIN_CACHE,
    DEAD,
    DEFAULT_TIMEOUT_MS,
    FIRES,
    SHADOWED,
    UNKNOWN,
    ChainResult,
    Guard,
    Value,
    Witness,
    analyse_chain,
)
from fsc.conditions.context import ConditionContext
from fsc.diagnostics import Severity
from fsc.lru import LruCache
from fsc.model import Machine, State, Transition

Ranges = dict[str, tuple[float | None, float | None]]


@dataclass(frozen=True)
class Finding:
    """One proved fact about a transition or a state."""

    code: str
    severity: Severity
    element: str
    """The transition (or state) id concerned."""
    state: str
    """The state that holds the transition (or the state itself)."""
    message: str
    related: tuple[str, ...] = ()
    """Covering transitions (shadowed), the other transition (overlap)."""
    witness: Witness = ()
    """Inputs that make the guards concerned true, confirmed by the reference evaluator."""


@dataclass
class DesignAnalysis:
    """The findings of a design, and what the checker and the canvas need of them."""

    findings: list[Finding] = field(default_factory=list)
    never_fires: dict[str, str] = field(default_factory=dict)
    """Transition id -> DEAD or SHADOWED: the transitions proved never to fire."""
    chains: int = 0
    solved: int = 0
    """How many chains were solved (not found in the cache)."""
    pending: int = 0
    """How many chains were left unsolved (the time budget was spent)."""

    def by_code(self, code: str) -> list[Finding]:
        return [f for f in self.findings if f.code == code]


_OVERLAP_FINDINGS: LruCache[Finding] = LruCache(16_384)
"""Overlap findings by what they say (the overlap, the ids they name)."""


def field_ranges(profile) -> Ranges:
    """Per robot field (dotted, without ``robot.``): its profile range (``min``, ``max``)."""
    ranges: Ranges = {}
    for name, f in (profile.fields.items() if profile is not None else ()):
        if f.min is not None or f.max is not None:
            ranges[name] = (f.min, f.max)
    return ranges


def chains(machine: Machine) -> Iterator[tuple[State, list[State]]]:
    """(atomic state, its chain: the state, its parent, ... outward) for every atomic state."""
    # in document order, with a stack (a recursive inner function is a reference cycle)
    outer: list[State] = []
    todo: list[tuple[State, list[State]]] = [(s, outer) for s in reversed(machine.states)]
    while todo:
        state, outer = todo.pop()
        chain = [state, *outer]
        if state.children:
            todo.extend((child, chain) for child in reversed(state.children))
        else:
            yield state, chain


def analyse_design(machine: Machine, profile=None, *, timeout_ms: int = DEFAULT_TIMEOUT_MS,
                   context: ConditionContext | None = None, overlaps: bool = True,
                   only: str | None = None,
                   replace: dict[str, tuple[str, str | None]] | None = None,
                   budget_s: float | None = None) -> DesignAnalysis:
    """Prove what the guards of ``machine`` do (see the module docstring).

    ``only``: a state id; only the chains through it are analysed (the states inside it and
    itself), as after an edit of one of its transitions. ``replace``: transition id ->
    (condition, lang) read instead of the model's, as the Code Editor asks while typing.
    ``budget_s``: once this much processor time is spent (and at least one chain was solved,
    so that calls again make progress), chains not in the cache are left for a later call
    (:attr:`DesignAnalysis.pending`) and nothing is said about their transitions: the
    designer proves a big design a slice at a time, between the user's edits."""
    # processor time, not the wall clock: a machine busy with other work does not cut the
    # slice short (a small design is still proved in one call)
    deadline = None if budget_s is None else time.process_time() + budget_s
    if context is None:
        context = ConditionContext.for_design(machine, profile)
    ranges = field_ranges(profile)
    # the context's fingerprint is hashed once here, not once per chain
    prefix = hash((context.fingerprint, tuple(sorted(ranges.items())), timeout_ms, overlaps))
    result = DesignAnalysis()
    # keyed by the transition object: a duplicated id (an error the checker reports) must not
    # mix two transitions' verdicts
    per_transition: dict[int, list[tuple[list[tuple[State, Transition]], int, ChainResult]]] = {}
    overlap_seen: set[tuple[str, str]] = set()
    holder: dict[int, tuple[State, Transition]] = {}
    undecided: set[int] = set()
    replace = replace or {}
    for leaf, chain in chains(machine):
        if only is not None and all(s.id != only for s in chain):
            continue
        members: list[tuple[State, Transition]] = []
        # the cache key: the guards' texts and scopes as plain tuples (hashed and compared
        # in C; Guard objects are made only for a chain to solve)
        texts: list[tuple[str, str | None, int]] = []
        for depth, s in enumerate(chain):
            for t in s.transitions:
                members.append((s, t))
                cond, lang = replace[t.id] if t.id in replace else (t.cond, t.lang)
                texts.append((cond, lang, depth))
        key = (prefix, tuple(texts))
        found = CHAIN_CACHE.get(key)
        result.chains += 1
        if found is None:
            if deadline is not None and result.solved and time.process_time() > deadline:
                result.pending += 1
                undecided.update(id(t) for _, t in members)
                continue
            guards = tuple(Guard(cond, lang, depth) for cond, lang, depth in texts)
            found = analyse_chain(guards, context, ranges=ranges, timeout_ms=timeout_ms,
                                  overlaps=overlaps)
            CHAIN_CACHE.put(key, found)
            result.solved += 1
        for index, (s, t) in enumerate(members):
            seen = per_transition.get(id(t))
            if seen is None:
                per_transition[id(t)] = seen = []
                holder[id(t)] = (s, t)
            seen.append((members, index, found))
        if found.stuck:
            ids = ", ".join(repr(t.id) for _, t in members)
            result.findings.append(Finding(
                "stuck-state", Severity.WARNING, leaf.id, leaf.id,
                f"state {leaf.id!r} is stuck: none of its transitions ({ids}) can ever be "
                "true", related=tuple(t.id for _, t in members)))
        for overlap in found.overlaps:
            (s1, t1), (s2, t2) = members[overlap.first], members[overlap.second]
            if (t1.id, t2.id) in overlap_seen:
                continue
            overlap_seen.add((t1.id, t2.id))
            # the same overlap of the same pair held by the same states in a chain of states
            # of the same ids says the same as at the last check: its text is made again only
            # when something it names changed
            said = (overlap, s1.id, t1.id, s2.id, t2.id, tuple(c.id for c in chain))
            finding = _OVERLAP_FINDINGS.get(said)
            if finding is None:
                finding = _overlap_finding(leaf, chain, s1, t1, s2, t2, overlap)
                _OVERLAP_FINDINGS.put(said, finding)
            result.findings.append(finding)
    for serial, seen in per_transition.items():
        if serial in undecided:
            continue  # in a chain left for later: what the others say may not hold there
        state, transition = holder[serial]
        result.findings.extend(_transition_findings(transition.id, state, seen,
                                                    result.never_fires))
    return result


def transition_findings(machine: Machine, profile, transition_id: str, cond: str,
                        lang: str | None = None, *, timeout_ms: int = DEFAULT_TIMEOUT_MS,
                        context: ConditionContext | None = None,
                        budget_s: float | None = None) -> list[Finding]:
    """What the analysis would say about ``transition_id`` with condition ``cond``: only the
    chains through its state are solved again (the rest of the design is not looked at).
    Its own findings, and the findings of other transitions that name it. ``budget_s``: as
    for :func:`analyse_design` (a composite state has a chain per state inside it)."""
    found = machine.find_transition(transition_id)
    if found is None:
        return []
    holder, _ = found
    analysis = analyse_design(machine, profile, timeout_ms=timeout_ms, context=context,
                              only=holder.id, replace={transition_id: (cond, lang)},
                              budget_s=budget_s)
    return [f for f in analysis.findings
            if f.element == transition_id or transition_id in f.related]


def _transition_findings(transition_id: str, state: State,
                         seen: list[tuple[list[tuple[State, Transition]], int, ChainResult]],
                         never_fires: dict[str, str]) -> Iterator[Finding]:
    """The findings of one transition over every chain it is in."""
    verdicts = [found.verdicts[index] for _, index, found in seen]
    first = verdicts[0]
    if all(v.status == FIRES for v in verdicts) and not first.opaque.startswith("raw "):
        return  # the common case: nothing to say
    where = f"transition {transition_id!r} of state {state.id!r}"
    if first.opaque.startswith("raw "):
        yield Finding("opaque-condition", Severity.NOTE, transition_id, state.id,
                      f"{where} is {first.opaque}: the guard analysis cannot see into it and "
                      "assumes it may be true or false")
    if any(v.status == DEAD for v in verdicts):
        never_fires[transition_id] = DEAD
        yield Finding("dead-transition", Severity.WARNING, transition_id, state.id,
                      f"{where} can never fire: its condition is never true")
        return
    if all(v.status == SHADOWED for v in verdicts):
        never_fires[transition_id] = SHADOWED
        cover: list[str] = []
        unconditional = False
        for (members, _, _), v in zip(seen, verdicts, strict=True):
            for k in v.cover:
                t = members[k][1]
                if t.id not in cover:
                    cover.append(t.id)
                    unconditional = not t.lang and not t.cond.strip()
        names = ", ".join(repr(c) for c in cover)
        inside = f" in every state inside {state.id!r}" if len(seen) > 1 else ""
        if not cover:
            why = "the earlier transitions together are always true"
        elif len(cover) == 1 and unconditional:
            why = f"the earlier transition {names} has no condition and is always taken first"
        elif len(cover) == 1:
            why = f"whenever it is true, the earlier transition {names} is taken first{inside}"
        else:
            why = (f"whenever it is true, one of the earlier transitions {names} is taken "
                   f"first{inside}")
        yield Finding("shadowed-transition", Severity.WARNING, transition_id, state.id,
                      f"{where} can never fire: {why}", related=tuple(cover))
        return
    unknown = next((v for v in verdicts if v.status == UNKNOWN), None)
    if unknown is not None:
        yield Finding("guard-unknown", Severity.NOTE, transition_id, state.id,
                      f"{where}: {unknown.reason}; nothing is claimed about whether it can fire")


def _overlap_finding(leaf: State, chain: list[State], s1: State, t1: Transition, s2: State,
                     t2: Transition, overlap) -> Finding:
    # an outer state's clock is named after the state: "state.time@A" ("state.time of A")
    renamed = {f"{n}@{depth}": f"{n}@{s.id}" for depth, s in enumerate(chain)
               for n in ("state.time", "state.steps") if depth}
    witness = tuple((renamed.get(n, n), v) for n, v in overlap.witness)
    shown = ", ".join(f"{n.replace('@', ' of ')} = {_show(v)}" for n, v in witness)
    when = f" when {shown}" if shown else " always"
    if overlap.assuming:
        when += " (assuming " + ", ".join(f"{n} = {_show(v)}" for n, v in overlap.assuming) + ")"
    elif not overlap.confirmed:
        when += " (over the reals: not confirmed in floating point)"
    inside = f" (in state {leaf.id!r})" if s2 is not leaf or s1 is not leaf else ""
    return Finding(
        "overlapping-transitions", Severity.NOTE, t2.id, s2.id,
        f"transitions {t1.id!r} and {t2.id!r}{inside} are both true{when}: "
        f"{t1.id!r} is taken, by priority", related=(t1.id,),
        witness=witness if overlap.confirmed else ())


def _show(value: Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def reachable_with(never_fires: dict[str, str]) -> Callable[[Transition], bool]:
    """A predicate for :func:`fsc.checker.reachable_states`: the transition may fire."""
    return lambda t: t.id not in never_fires
