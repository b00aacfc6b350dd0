"""Compile a :class:`~fsc.engine.plan.Plan` into one Python step function.

The whole machine becomes Python source, compiled once in memory, so that a step costs what a
hand-written ``if``/``elif`` step function costs instead of a walk over objects:

* the state is a small int held in a closure cell (``_s``), next to the step counter (``_n``);
  a step that takes a transition also notes which (``_o``, an outcome of the plan) and when
  (``_tn``), so a step that takes none writes nothing but the counter, and the trace line of
  the last step is rebuilt on demand from these four;
* with few leaves, ``_step`` is one ``if`` chain over the leaf; with more, a tuple of per-leaf
  functions indexed by the leaf (one call instead of an O(n) chain);
* actions and transition ids are module globals of the compiled code (``_a3``, ``_t7``), so no
  design text is ever part of the source: the only design-derived source is the conditions,
  which the condition translator has parsed, checked and re-emitted;
* each action call and each condition sits in its own ``try``: free on 3.11+ when nothing
  raises, and on failure ``_fail`` knows exactly which action or transition it was;
* explain mode is a different generated function (it records every condition evaluated), so
  the fast one never tests a flag.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from fsc.engine.plan import Leaf, Plan

CHAIN_LIMIT = 8
"""Up to this many leaves the step is one ``if`` chain; beyond, a dispatch table (measured
in bench/engine.py: the chain wins while it is short, the table's one call wins after)."""


@dataclass(frozen=True)
class Site:
    """Where a failure can happen: one action call or one condition, as seen from a leaf."""

    kind: str  # "action" | "transition"
    element: str
    owner: str
    leaf: str
    detail: str = ""


class _Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def __call__(self, indent: int, line: str) -> None:
        self.lines.append("    " * indent + line)


def generate(plan: Plan, bound: Mapping[str, str], *, explain: bool,
             chain_limit: int = CHAIN_LIMIT) -> tuple[str, list[Site]]:
    """Source defining ``_factory() -> (_step, _get, _put)`` and the failure sites.

    ``_step(self)`` is installed as the ``step`` method of the engine's own class (a method
    call is the cheapest call Python has); it ignores ``self`` and keeps its state in cells.

    ``bound`` maps each action id that has a callable to its global name (``_a0``...);
    unbound actions are recorded in the trace and not called. It returns the id of
    the transition taken (None when none); ``_get()`` returns ``(_n, _s, _o, _tn, checked)``,
    ``_put(n, s, o, tn)`` restores a position (reset, switching explain on or off).
    """
    out = _Writer()
    sites: list[Site] = []
    dispatch = len(plan.leaves) > chain_limit
    cells = "_n, _s, _o, _tn, _ck" if explain else "_n, _s, _o, _tn"
    out(0, "def _factory():")
    out(1, "_n = 0")
    out(1, f"_s = {plan.initial_leaf}")
    out(1, "_o = -1")
    out(1, "_tn = -1")
    out(1, "_ck = None")
    if dispatch:
        for leaf in plan.leaves:
            out(1, f"def _f{leaf.index}():")
            out(2, "nonlocal _s, _o, _tn" + (", _ck" if explain else ""))
            _leaf_body(out, 2, leaf, bound, sites, explain)
        out(1, "_table = (" + "".join(f"_f{leaf.index}, " for leaf in plan.leaves) + ")")
        out(1, "def _step(self):")
        out(2, "nonlocal _n")
        out(2, "_n += 1")
        out(2, "return _table[_s]()")
    else:
        out(1, "def _step(self):")
        out(2, f"nonlocal {cells}")
        out(2, "_n += 1")
        if len(plan.leaves) > 1:
            out(2, "_c = _s")
        for leaf in plan.leaves[:-1]:
            out(2, f"if _c == {leaf.index}:")
            _leaf_body(out, 3, leaf, bound, sites, explain)
        _leaf_body(out, 2, plan.leaves[-1], bound, sites, explain)
    out(1, "def _get():")
    out(2, "return _n, _s, _o, _tn, _ck")
    out(1, "def _put(n, s, o, tn):")
    out(2, f"nonlocal {cells}")
    out(2, "_n = n")
    out(2, "_s = s")
    out(2, "_o = o")
    out(2, "_tn = tn")
    out(1, "return _step, _get, _put")
    return "\n".join(out.lines) + "\n", sites


def _leaf_body(out: _Writer, i: int, leaf: Leaf, bound: Mapping[str, str], sites: list[Site],
               explain: bool) -> None:
    """Run the leaf's actions, check its transitions in order; every path ends in return."""
    for owner, action in leaf.actions:
        name = bound.get(action)
        if name is None:
            continue  # no callable: recorded in the trace only
        site = len(sites)
        sites.append(Site("action", action, owner, leaf.id))
        out(i, "try:")
        out(i + 1, f"{name}(_raw)")
        out(i, "except _Exception as _e:")
        out(i + 1, f"_fail(_e, {site}, _n)")
    if explain:
        out(i, "_k = []")
    for check in leaf.checks:
        site = len(sites)
        sites.append(Site("transition", check.transition, check.owner, leaf.id, check.cond))
        take = [f"_o = {check.outcome}", "_tn = _n"]
        if check.next_leaf != leaf.index:
            take.append(f"_s = {check.next_leaf}")
        if explain:
            take.append("_ck = _k")
        take.append(f"return _t{check.outcome}")
        if explain:
            if check.python is None:
                out(i, "_v = True")
            else:
                out(i, "try:")
                out(i + 1, f"_v = _bool({check.python})")
                out(i, "except _Exception as _e:")
                out(i + 1, f"_v = _fail(_e, {site}, _n)")
            out(i, f"_k.append((_t{check.outcome}, _v))")
            out(i, "if _v:")
            for line in take:
                out(i + 1, line)
        elif check.python is None:
            for line in take:
                out(i, line)
            return  # unconditional: nothing after it can run
        else:
            out(i, "try:")
            out(i + 1, f"if {check.python}:")
            for line in take:
                out(i + 2, line)
            out(i, "except _Exception as _e:")
            out(i + 1, f"_fail(_e, {site}, _n)")
    if explain:
        out(i, "_ck = _k")
    out(i, "return None")
