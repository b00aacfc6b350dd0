"""Compile a :class:`~fsc.engine.plan.Plan` into one Python step function.

The whole machine becomes Python source, compiled once in memory, so that a step costs what a
hand-written ``if``/``elif`` step function costs instead of a walk over objects:

* the state is a small int held in a closure cell (``_s``), and that is all a step keeps: no
  step counter and no record. A step returns the id of the transition it took (None: none),
  so whoever numbers steps and builds records (:meth:`fsc.engine.Engine.step_record`,
  ``run``, listeners) does it outside, from the leaf before the step and what it returned, as
  a hand-written ``step()`` function's caller would;
* with few leaves, ``_step`` is one ``if`` chain over the leaf; with more, a tuple of per-leaf
  functions indexed by the leaf (one call instead of an O(n) chain);
* actions and transition ids are module globals of the compiled code (``_a3``, ``_t7``), so no
  design text is ever part of the source: the only design-derived source is the conditions,
  which the condition translator has parsed, checked and re-emitted;
* failures: one ``try`` around the whole step, and the failing line says which action or
  condition it was (``Generated.site_lines``); with ``on_error="log"`` (and in explain mode)
  each action and condition has its own ``try`` instead, so the step can go on after it;
* explain mode is a different generated function (it records every condition evaluated in
  ``_ck``), so the fast one never tests a flag.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from fsc.engine.plan import Leaf, Plan

CHAIN_LIMIT = 8
"""Up to this many leaves the step is one ``if`` chain; beyond, a dispatch table. Measured
on bench/engine.py's synthetic machines: the chain is faster up to about 8 leaves (it saves a
call), the table from about 12 on (the chain's comparisons grow with the leaves)."""

CHUNK = 32
"""Leaf functions (or chunks) per nested chunk in table mode (keeps compiling linear in the
states)."""


@dataclass(frozen=True)
class Site:
    """Where a failure can happen: one action call or one condition, as seen from a leaf."""

    kind: str  # "action" | "transition"
    element: str
    owner: str
    leaf: str
    detail: str = ""


@dataclass
class Generated:
    source: str
    sites: list[Site]
    site_lines: dict[int, int]
    """Source line (1-based) -> site, for failures caught by a whole-step ``try``."""


class _Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []
        self.sites: list[Site] = []
        self.site_lines: dict[int, int] = {}

    def __call__(self, indent: int, line: str) -> None:
        self.lines.append("    " * indent + line)

    def site(self, site: Site) -> int:
        """Register a site; the next line written is the one that can raise for it."""
        self.sites.append(site)
        self.site_lines[len(self.lines) + 1] = len(self.sites) - 1
        return len(self.sites) - 1


def generate(plan: Plan, bound: Mapping[str, str], *, explain: bool, resume: bool,
             chain_limit: int = CHAIN_LIMIT) -> Generated:
    """Source defining ``_factory() -> (_step, _get, _put)``, with its failure sites.

    ``_step(self)`` is installed as the ``step`` method of the engine's own class (a method
    call is the cheapest call Python has); it ignores ``self`` and keeps its state in cells.
    It returns the id of the transition taken (None when none); ``_get()`` returns
    ``(_s, checked)`` (the active leaf, and in explain mode the conditions of the last step),
    ``_put(s)`` makes leaf ``s`` active (reset, resume, switching explain on or off) and
    forgets ``checked``.

    ``bound`` maps each action id that has a callable to its global name (``_a0``...);
    unbound actions are recorded in the trace and not called.

    ``resume``: each action and condition gets its own ``try``, so that after ``_fail``
    (which logs) the step goes on with the next one. Otherwise one ``try`` guards the whole
    step and ``_fail_at`` finds the site from the failing line; explain mode always resumes
    (a failed condition is recorded as None).
    """
    resume = resume or explain
    out = _Writer()
    dispatch = len(plan.leaves) > chain_limit
    cells = "_s, _ck" if explain else "_s"
    out(0, "def _factory():")
    out(1, f"_s = {plan.initial_leaf}")
    out(1, "_ck = None")
    if dispatch:
        # Leaf functions in a tree of chunks: CPython's compiler copies the names of the
        # enclosing scope for every nested function, so 1,000 siblings would cost O(n^2) to
        # compile; a tree with at most CHUNK names a level keeps it linear (80,000 states in
        # one level of 2,500 chunks took 78 s to compile).
        groups = iter(range(len(plan.leaves)))

        def group(indent: int, leaves: Sequence[Leaf]) -> str:
            name = f"_g{next(groups)}"
            out(indent, f"def {name}():")
            if len(leaves) <= CHUNK:
                for leaf in leaves:
                    out(indent + 1, f"def _f{leaf.index}():")
                    out(indent + 2, f"nonlocal {cells}")
                    _guarded(out, indent + 2, resume, lambda i, leaf=leaf: _leaf_body(
                        out, i, leaf, bound, explain, resume))
                out(indent + 1, "return (" + "".join(f"_f{leaf.index}, " for leaf in leaves)
                    + ")")
                return name
            size = CHUNK
            while size * CHUNK < len(leaves):
                size *= CHUNK
            parts = [group(indent + 1, leaves[i:i + size])
                     for i in range(0, len(leaves), size)]
            out(indent + 1, "return (" + "".join(f"*{p}(), " for p in parts) + ")")
            return name

        out(1, f"_table = {group(1, plan.leaves)}()")
        out(1, "def _step(self):")
        out(2, "return _table[_s]()")
    else:
        out(1, "def _step(self):")
        out(2, f"nonlocal {cells}")

        def chain(i: int) -> None:
            for leaf in plan.leaves[:-1]:
                out(i, f"if _s == {leaf.index}:")
                _leaf_body(out, i + 1, leaf, bound, explain, resume)
            _leaf_body(out, i, plan.leaves[-1], bound, explain, resume)

        _guarded(out, 2, resume, chain)
    out(1, "def _get():")
    out(2, "return _s, _ck")
    out(1, "def _put(s):")
    out(2, "nonlocal _s, _ck")
    out(2, "_s = s")
    out(2, "_ck = None  # the conditions of a step made elsewhere are not known here")
    out(1, "return _step, _get, _put")
    return Generated("\n".join(out.lines) + "\n", out.sites, out.site_lines)


def _guarded(out: _Writer, i: int, resume: bool, body) -> None:
    """``body`` inside one ``try`` for the whole step, unless every site has its own."""
    if resume:
        body(i)
        return
    out(i, "try:")
    body(i + 1)
    out(i, "except _Exception as _e:")
    out(i + 1, "_fail_at(_e, None)")


def _leaf_body(out: _Writer, i: int, leaf: Leaf, bound: Mapping[str, str], explain: bool,
               resume: bool) -> None:
    """Run the leaf's actions, check its transitions in order; every path ends in return."""
    for owner, action in leaf.actions:
        name = bound.get(action)
        if name is None:
            continue  # no callable: recorded in the trace only
        if resume:
            out(i, "try:")
            site = out.site(Site("action", action, owner, leaf.id))
            out(i + 1, f"{name}(_raw)")
            out(i, "except _Exception as _e:")
            out(i + 1, f"_fail(_e, {site}, None)")
        else:
            out.site(Site("action", action, owner, leaf.id))
            out(i, f"{name}(_raw)")
    if explain:
        out(i, "_k = []")
    for check in leaf.checks:
        site_info = Site("transition", check.transition, check.owner, leaf.id, check.cond)
        take = []
        if check.next_leaf != leaf.index:
            take.append(f"_s = {check.next_leaf}")
        if explain:
            take.append("_ck = _k")
        take.append(f"return _t{check.outcome}")
        if explain:
            if check.python is None:
                out.site(site_info)
                out(i, "_v = True")
            else:
                out(i, "try:")
                site = out.site(site_info)
                out(i + 1, f"_v = _bool({check.python})")
                out(i, "except _Exception as _e:")
                out(i + 1, f"_v = _fail(_e, {site}, None)")
            out(i, f"_k.append((_t{check.outcome}, _v))")
            out(i, "if _v:")
            for line in take:
                out(i + 1, line)
            continue
        if check.python is None:
            for line in take:
                out(i, line)
            return  # unconditional: nothing after it can run
        if resume:
            out(i, "try:")
            site = out.site(site_info)
            out(i + 1, f"if {check.python}:")
            for line in take:
                out(i + 2, line)
            out(i, "except _Exception as _e:")
            out(i + 1, f"_fail(_e, {site}, None)")
        else:
            out.site(site_info)
            out(i, f"if {check.python}:")
            for line in take:
                out(i + 1, line)
    if explain:
        out(i, "_ck = _k")
    out(i, "return None")
