"""Whether two conditions mean the same: proved by the solver, or a counterexample.

Used by tools that compare designs (a guard rewritten from ``a > 1 && b`` to ``b && 1 < a`` is
the same guard). Floats are read as reals, as in the rest of :mod:`fsc.analysis`.
"""

from __future__ import annotations

from dataclasses import dataclass

import z3

from fsc.analysis.guards import _SOLVER_LOCK, DEFAULT_TIMEOUT_MS, Witness, _value
from fsc.analysis.smt import Opaque, Translator
from fsc.conditions.analysis import cached_analysis
from fsc.conditions.context import ConditionContext


@dataclass(frozen=True)
class Equivalence:
    proved: bool | None
    """True: equal for every input; False: ``witness`` tells them apart; None: not known (a
    condition with errors, raw code, or the solver ran out of time)."""
    witness: Witness = ()
    reason: str = ""


def equivalent(a: str, b: str, context: ConditionContext | None = None, *,
               timeout_ms: int = DEFAULT_TIMEOUT_MS) -> Equivalence:
    """Do conditions ``a`` and ``b`` have the same value for every input where both evaluate
    without an error? (An empty condition is ``true``.)"""
    context = context or ConditionContext()
    parsed = []
    for text in (a, b):
        analysis = cached_analysis(text, context=context)
        if analysis.kind == "raw" or not analysis.ok:
            return Equivalence(None, reason=f"{text!r} is not a checked condition")
        parsed.append(analysis)
    with _SOLVER_LOCK:
        translator = Translator(context)
        try:
            ta, tb = (translator.translate(x.expr, x.text) for x in parsed)
        except Opaque as exc:
            return Equivalence(None, reason=str(exc))
        solver = z3.Solver()
        solver.set("timeout", max(1, int(timeout_ms)))
        defined = [d for d in (ta.defined, tb.defined) if d is not None]
        solver.add(*translator.bounds, *defined, ta.value != tb.value)
        result = solver.check()
        if result == z3.unsat:
            return Equivalence(True)
        if result == z3.unknown:
            return Equivalence(None, reason=f"the solver could not decide "
                               f"({solver.reason_unknown()})")
        model = solver.model()
        inputs = {**ta.inputs, **tb.inputs}
        return Equivalence(False, tuple(
            (name, _value(model.eval(var, model_completion=True)))
            for name, var in sorted(inputs.items())))
