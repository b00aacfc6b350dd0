"""Conditions for the engine: checked by the condition translator, then Python source.

Every condition goes through :func:`fsc.conditions.analyse_condition` (parse + type check)
and :func:`fsc.conditions.to_python` (re-emitted from the syntax tree); only that output is
ever compiled. A raw-code condition (``lang="cpp"``) cannot run here and is refused at load,
as is any condition with an error; both with the file, line and column of the condition.
"""

from __future__ import annotations

import ast
from typing import TYPE_CHECKING, Any

from fsc.engine.errors import EngineLoadError
from fsc.model import Machine, Transition
from fsc.quoting import brief

if TYPE_CHECKING:
    from fsc.conditions.analysis import ConditionAnalysis


def _position(transition: Transition, offset: int | None) -> dict[str, Any]:
    source = transition.source
    if source is None:
        return {}
    if offset is None:
        line, column = source.of("cond")
    else:
        line, column = source.locate("cond", offset)
    return {"line": line, "column": column}


def translate_conditions(machine: Machine, context, file: str | None = None
                         ) -> dict[str, str | None]:
    """Transition id -> Python expression source (None: empty condition, always true)."""
    from fsc.conditions.analysis import analyse_condition
    from fsc.conditions.translate import to_python
    from fsc.ends import leaf_indices, uses_ends

    translated: dict[str, str | None] = {}
    # One analysis and one translation per distinct text: the context is the same for all.
    analysed: dict[str, ConditionAnalysis] = {}
    python: dict[str, str] = {}
    leaf_index: dict[str, int] | None = None
    for state, t in machine.all_transitions():
        if t.lang:
            raise EngineLoadError(
                f"transition {t.id} (state {state.id}): its condition is raw {t.lang} code, "
                f"which only the {t.lang} generator can use; the Python engine cannot run it. "
                "Write it in the condition language to run this design here",
                file=file, element=t.id, **_position(t, None))
        analysis = analysed.get(t.cond)
        if analysis is None:
            analysis = analysed[t.cond] = analyse_condition(t.cond, lang=None, context=context)
        errors = analysis.errors
        if errors:
            first = errors[0]
            raise EngineLoadError(
                f"transition {t.id} (state {state.id}): condition {brief(t.cond.strip())}: "
                f"{first.message}", file=file, element=t.id, **_position(t, first.start))
        if analysis.kind == "raw":
            raise EngineLoadError(
                f"transition {t.id} (state {state.id}): condition {brief(t.cond.strip())} is not "
                "in the condition language and cannot run on the Python engine",
                file=file, element=t.id, **_position(t, None))
        if analysis.kind == "empty" or analysis.expr is None:
            translated[t.id] = None
            continue
        if uses_ends(analysis.expr):  # it depends on the holding state: not shared
            if leaf_index is None:
                leaf_index = leaf_indices(machine)
            # (state.time/steps as the plain spelling: the timed step translates those again)
            names = {"time": "state.time", "steps": "state.steps",
                     **end_names(state, leaf_index)}
            own = to_python(analysis.expr, context, state_names=names)
            _require_expression(own, t)
            translated[t.id] = own
            continue
        source = python.get(t.cond)
        if source is None:
            source = python[t.cond] = to_python(analysis.expr, context)
            _require_expression(source, t)
        translated[t.id] = source
    return translated


def end_names(state, leaf_index: dict[str, int]) -> dict[str, str]:
    """``state.done`` / ``state.aborted`` of ``state``'s transitions as a test of the active
    leaf (the step's ``_s``): constant in a leaf, nothing kept for it (:mod:`fsc.ends`)."""
    from fsc.ends import ends_below, python_names

    return python_names(ends_below(state), leaf_index, "_s")


def _require_expression(source: str, t: Transition) -> None:
    """Defence in depth: the translator's output must be one plain expression."""
    try:
        tree = ast.parse(source, mode="eval")
    except SyntaxError as exc:  # a translator bug, not a design error
        raise AssertionError(f"condition of {t.id} translated to invalid Python: {exc}") from exc
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_"):
            raise AssertionError(f"condition of {t.id} translated to {source!r}")
    if "\n" in source:
        raise AssertionError(f"condition of {t.id} translated to several lines: {source!r}")
