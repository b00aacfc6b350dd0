"""What the guards of a design can do, proved with an SMT solver (z3).

A transition's priority is its position, so a later transition whose guard is implied by
earlier ones never fires. This package proves, for every state's chain of guards (its own
transitions, then its ancestors', as SPEC section 2 checks them), which transitions are
**dead** (never true), **shadowed** (a minimal set of earlier ones is always taken first),
which pairs **overlap** (with inputs that make both true), which states are **stuck** (no
transition can ever be true) and which are **unreachable** once those are taken into account.

- :mod:`.smt`: conditions as z3 terms (floats as reals, ints bounded to 64 bits, platform
  functions uninterpreted, ``state.time``/``state.steps`` at least 0);
- :mod:`.guards`: one chain, proved; results cached by the guards' texts;
- :mod:`.design`: a whole design's findings;
- :mod:`.checking`: the checker with the solver (``fsc check`` without ``--no-solver``);
- :mod:`.equivalence`: whether two conditions mean the same.

Every solver query has a time limit; a query that runs out claims nothing ("unknown").
Nothing here imports Qt.
"""

from fsc.analysis.checking import PENDING, check, solver_rules
from fsc.analysis.design import (
    DesignAnalysis,
    Finding,
    analyse_design,
    chains,
    transition_findings,
)
from fsc.analysis.equivalence import Equivalence, equivalent
from fsc.analysis.guards import (
    CHAIN_CACHE,
    DEFAULT_TIMEOUT_MS,
    ChainResult,
    Guard,
    Overlap,
    Verdict,
    analyse_chain,
)


def clear_caches() -> None:
    """Forget every proved chain and translated condition (benchmarks: a cold start)."""
    from fsc.analysis import design, smt

    CHAIN_CACHE.clear()
    design._OVERLAP_FINDINGS.clear()
    smt._TERMS.clear()


__all__ = [
    "CHAIN_CACHE", "DEFAULT_TIMEOUT_MS", "PENDING", "ChainResult", "DesignAnalysis",
    "Equivalence", "Finding", "Guard", "Overlap", "Verdict", "analyse_chain", "analyse_design",
    "chains", "check", "clear_caches", "equivalent", "solver_rules", "transition_findings",
]
