"""The guards of one active chain, proved: which can never fire, which overlap.

A *chain* is what SPEC section 2 checks in one step for one atomic state: its own transitions
in priority order, then its parent's, and so on outward. For guards g1 … gn of a chain:

- **dead**: gi is unsatisfiable on its own;
- **shadowed**: gi ∧ ¬(g1 ∨ … ∨ gi−1) is unsatisfiable; the covering transitions are a minimal
  set of earlier ones (an unsat core, then shrunk one transition at a time);
- **overlap**: gi ∧ gj satisfiable for i < j, both able to fire, gj not empty (an
  unconditional last transition is an "otherwise": it overlaps by design); the model is the
  witness;
- the chain is **stuck** when it has guards and every one of them is dead.

"True" means true *without an error*: a division by zero in a guard stops the step, so it
does not fire (see :class:`fsc.analysis.smt.Term`). Raw target code (``lang="cpp"``), and a
condition with errors or that cannot be translated, is *opaque*: a free Boolean, true or false
as it likes, so nothing is claimed about it that depends on its value. Every query has a time
limit; a query that runs out, or that the solver cannot decide, is *unknown* and claims
nothing.

:func:`analyse_chain` is a pure function of the guards' texts and the context, so its results
are cached by them (:data:`CHAIN_CACHE`): after an edit only the chains whose texts changed are
solved again.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import z3

from fsc.analysis.smt import Opaque, Term, Translator, conj, implies, negation
from fsc.conditions.analysis import cached_analysis
from fsc.conditions.context import ConditionContext
from fsc.conditions.errors import ConditionError
from fsc.conditions.evaluate import evaluate
from fsc.conditions.nodes import Expr
from fsc.lru import LruCache

DEFAULT_TIMEOUT_MS = 500
"""Time limit of one solver query. Hand-written guards take well under a millisecond."""
CHAIN_BUDGET_QUERIES = 10
"""A chain's analysis may take this many query time limits in all (5 s by default): a state
with hundreds of transitions (a generated or hostile file) ends with "unknown" verdicts rather
than minutes of solving."""
MAX_OVERLAP_QUERIES = 400
"""Overlap queries per chain (pairs a model already shows need none); the rest are skipped."""

Value = bool | int | float
Witness = tuple[tuple[str, Value], ...]

FIRES, DEAD, SHADOWED, UNKNOWN = "fires", "dead", "shadowed", "unknown"


@dataclass(frozen=True)
class Guard:
    """One transition of a chain as the analysis sees it (no ids: results are cached by
    text, so renaming a transition or moving a state finds them again)."""

    cond: str
    lang: str | None = None
    scope: int = 0
    """Which state of the chain holds it: 0 the atomic state, 1 its parent, ..."""


@dataclass(frozen=True)
class Verdict:
    """What one guard of a chain can do."""

    status: str
    """FIRES (some input makes it fire), DEAD, SHADOWED or UNKNOWN."""
    cover: tuple[int, ...] = ()
    """SHADOWED: the earlier guards (indices into the chain) that together cover it."""
    reason: str = ""
    """UNKNOWN: why (the solver's reason, a time limit)."""
    opaque: str = ""
    """Why the guard itself could not be read ("raw cpp code", ...); "" when it was."""


@dataclass(frozen=True)
class Overlap:
    """Guards ``first`` < ``second`` of a chain can be true at once."""

    first: int
    second: int
    witness: Witness
    """Inputs (``robot.…``, ``state.time``...) that make both true; confirmed with the
    reference evaluator when ``confirmed``."""
    confirmed: bool
    assuming: Witness = ()
    """Values the witness needs from platform functions the solver knows nothing of."""


@dataclass(frozen=True)
class ChainResult:
    verdicts: tuple[Verdict, ...]
    overlaps: tuple[Overlap, ...]

    @cached_property
    def stuck(self) -> bool:
        """The chain has guards and none of them can ever be true."""
        return bool(self.verdicts) and all(v.status == DEAD for v in self.verdicts)


CHAIN_CACHE: LruCache[ChainResult] = LruCache(16_384)
"""Chain results, keyed by the context and the guards' texts."""

_SOLVER_LOCK = threading.Lock()
"""z3's default context is not thread safe: one analysis at a time."""


def analyse_chain(guards: Sequence[Guard], context: ConditionContext, *,
                  ranges: dict[str, tuple[float | None, float | None]] | None = None,
                  timeout_ms: int = DEFAULT_TIMEOUT_MS, overlaps: bool = True) -> ChainResult:
    """Prove what each guard of the chain can do (see the module docstring)."""
    with _SOLVER_LOCK:
        return _Chain(guards, context, ranges or {}, timeout_ms).run(overlaps)


class _Chain:
    def __init__(self, guards: Sequence[Guard], context: ConditionContext,
                 ranges: dict[str, tuple[float | None, float | None]], timeout_ms: int) -> None:
        self.guards = list(guards)
        self.context = context
        self.translator = Translator(context, ranges)
        self.solver = z3.Solver()
        self.solver.set("timeout", max(1, int(timeout_ms)))
        self.deadline = time.monotonic() + CHAIN_BUDGET_QUERIES * max(1, timeout_ms) / 1000
        self._out_of_budget = False
        self.terms: list[Term | None] = []
        self.exprs: list[Expr | None] = []
        self.opaque: list[str] = []
        self.true: list[z3.BoolRef] = []
        self.false: list[z3.BoolRef] = []
        self.when_true: list[z3.BoolRef] = []
        self._by_name: dict[str, int] = {}
        self._models: dict[tuple[int, int], z3.ModelRef] = {}

    def run(self, with_overlaps: bool) -> ChainResult:
        self._translate()
        verdicts = [self._verdict(i) for i in range(len(self.guards))]
        found: list[Overlap] = []
        if with_overlaps:
            able = [i for i, v in enumerate(verdicts) if v.status == FIRES and not v.opaque]
            queries = MAX_OVERLAP_QUERIES
            for a, i in enumerate(able):
                for j in able[a + 1:]:
                    if self.exprs[j] is None:
                        continue  # an unconditional "otherwise": overlapping is its purpose
                    if (i, j) not in self._models:
                        if queries <= 0 or self._out_of_budget:
                            continue
                        queries -= 1
                    overlap = self._overlap(i, j)
                    if overlap is not None:
                        found.append(overlap)
        return ChainResult(tuple(verdicts), tuple(found))

    # ---- building the solver ---------------------------------------------------------------

    def _translate(self) -> None:
        scopes = max((g.scope for g in self.guards), default=0)
        for i, guard in enumerate(self.guards):
            term, expr, why = self._term(guard)
            self.terms.append(term)
            self.exprs.append(expr)
            self.opaque.append(why)
            # t stands for "guard i is true (without an error)", f for "false": queries assume
            # them. Implications, not equivalences: a guard no query assumes is then left
            # alone by the solver, so one hard guard does not slow down its neighbours'.
            t, f = z3.Bool(f"true#{i}"), z3.Bool(f"false#{i}")
            self._by_name[f"false#{i}"] = i
            if term is None:  # opaque: a free Boolean, always defined
                free = z3.Bool(f"opaque#{i}")
                when_true, when_false = free, negation(free)
            elif term.defined is None:
                when_true, when_false = term.value, negation(term.value)
            else:
                when_true = conj(term.value, term.defined)
                when_false = conj(negation(term.value), term.defined)
            self.solver.add(implies(t, when_true), implies(f, when_false))
            self.true.append(t)
            self.false.append(f)
            self.when_true.append(when_true)
        for inner in range(scopes):
            for outer in range(inner + 1, scopes + 1):
                self.translator.time_order(str(inner), str(outer))
        self.solver.add(*self.translator.bounds)

    def _term(self, guard: Guard) -> tuple[Term | None, Expr | None, str]:
        if guard.lang:
            return None, None, f"raw {guard.lang} code"
        analysis = cached_analysis(guard.cond, context=self.context)
        if analysis.kind == "empty":
            return self.translator.translate(None), None, ""
        if not analysis.ok or analysis.expr is None:
            return None, None, "a condition with errors"
        try:
            term = self.translator.translate(analysis.expr, analysis.text, str(guard.scope))
        except Opaque as exc:
            return None, None, str(exc)
        return term, analysis.expr, ""

    # ---- queries ---------------------------------------------------------------------------

    def _check(self, *assumptions: z3.BoolRef) -> z3.CheckSatResult:
        if self._out_of_budget or time.monotonic() > self.deadline:
            self._out_of_budget = True
            return z3.unknown
        return self.solver.check(*assumptions)

    def _verdict(self, i: int) -> Verdict:
        """One query when the guard can fire (true with every earlier one false); a second,
        the guard alone, tells dead from shadowed when it cannot."""
        opaque = self.opaque[i]
        result = self._check(self.true[i], *self.false[:i])
        if result == z3.sat:
            self._keep_model(i)
            return Verdict(FIRES, opaque=opaque)
        core = self._core() if result == z3.unsat else []
        if not opaque:
            alone = self._check(self.true[i]) if i else result
            if alone == z3.unsat:
                return Verdict(DEAD)
        if result == z3.unknown:
            return Verdict(UNKNOWN, reason=self._reason(), opaque=opaque)
        return Verdict(SHADOWED, cover=self._minimal_cover(i, core), opaque=opaque)

    def _keep_model(self, i: int) -> None:
        """A model that makes guard i true witnesses its overlap with every later guard it
        makes true too: those pairs need no query of their own."""
        model = self.solver.model()
        for j in range(i + 1, len(self.guards)):
            if (i, j) not in self._models and z3.is_true(
                    model.eval(self.when_true[j], model_completion=True)):
                self._models[(i, j)] = model

    def _core(self) -> list[int]:
        return sorted(self._by_name[str(lit)] for lit in self.solver.unsat_core()
                      if str(lit) in self._by_name)

    def _minimal_cover(self, i: int, core: list[int]) -> tuple[int, ...]:
        """An irreducible set of earlier guards covering guard i: the unsat core, then each
        member dropped in turn (the latest first) while the rest still covers it."""
        kept = list(core)
        for j in reversed(core):
            trial = [k for k in kept if k != j]
            if self._check(self.true[i], *(self.false[k] for k in trial)) == z3.unsat:
                kept = trial
        return tuple(kept)

    def _reason(self) -> str:
        if self._out_of_budget:
            return (f"the analysis of this state ran out of time ({len(self.guards)} "
                    "transitions to check)")
        reason = self.solver.reason_unknown()
        if reason in ("timeout", "canceled"):
            return "the solver ran out of time"
        return f"the solver could not decide ({reason})"

    def _overlap(self, i: int, j: int) -> Overlap | None:
        model = self._models.get((i, j))
        if model is None:
            if self._check(self.true[i], self.true[j]) != z3.sat:
                return None  # unsat: they exclude each other; unknown: claim nothing
            model = self.solver.model()
        ti, tj = self.terms[i], self.terms[j]
        assert ti is not None and tj is not None  # opaque guards are not paired
        inputs = {**ti.inputs, **tj.inputs}
        witness = tuple((name, _value(model.eval(var, model_completion=True)))
                        for name, var in sorted(inputs.items()))
        calls = {**ti.calls, **tj.calls}
        assuming = tuple((text, _value(model.eval(app, model_completion=True)))
                         for text, app in sorted(calls.items()))
        exprs = [(e, self.guards[k].scope) for k in (i, j)
                 if (e := self.exprs[k]) is not None]
        if assuming:
            return Overlap(i, j, witness, False, assuming)
        confirmed = _confirmed_witness(exprs, witness, self.context)
        if confirmed is None:
            return Overlap(i, j, witness, False)
        return Overlap(i, j, confirmed, True)


# ---- witnesses -------------------------------------------------------------------------------


def _value(term: z3.ExprRef) -> Value:
    if z3.is_true(term):
        return True
    if z3.is_false(term):
        return False
    if z3.is_int_value(term):
        return term.as_long()
    if z3.is_rational_value(term):
        return float(Fraction(term.numerator_as_long(), term.denominator_as_long()))
    if z3.is_algebraic_value(term):
        return float(term.approx(20).as_fraction())
    raise ValueError(f"no value for {term}")


def _confirmed_witness(exprs: list[tuple[Expr, int]], witness: Witness,
                       context: ConditionContext) -> Witness | None:
    """``witness``, or a nearby one with shorter decimals, that makes every one of ``exprs``
    true in the reference evaluator (floating point, not reals); None when none does."""
    for candidate in _roundings(witness):
        if _holds(exprs, candidate, context):
            return candidate
    return None


def _roundings(witness: Witness):
    yield witness
    if not any(isinstance(v, float) for _, v in witness):
        return
    for digits in (1, 2, 3, 6, 9, 12, 15):
        yield tuple((n, _round(v, digits) if isinstance(v, float) else v) for n, v in witness)


def _round(value: float, digits: int) -> float:
    if value == 0 or not math.isfinite(value):
        return value
    return float(f"{value:.{digits}g}")


def witness_inputs(witness: Witness, scope: int = 0
                   ) -> tuple[dict[str, Value], dict[str, Value]]:
    """The robot fields (dotted, without ``robot.``) of a witness, and what ``state.time`` and
    ``state.steps`` read for a guard of chain state ``scope`` (0: the atomic state)."""
    robot: dict[str, Value] = {}
    state: dict[str, Value] = {}
    suffix = f"@{scope}" if scope else ""
    for name, value in witness:
        if name.startswith("robot."):
            robot[name.removeprefix("robot.")] = value
        elif name.startswith("state.") and name.endswith(suffix) and (scope or "@" not in name):
            state[name.removeprefix("state.").removesuffix(suffix)] = value
    return robot, state


def _holds(exprs: list[tuple[Expr, int]], witness: Witness, context: ConditionContext) -> bool:
    try:
        for expr, scope in exprs:
            robot, state = witness_inputs(witness, scope)
            if evaluate(expr, robot, context, state=state) is not True:
                return False
    except (ConditionError, ArithmeticError, TypeError):
        return False
    return True
