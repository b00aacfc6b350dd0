"""The condition language (SPEC section 4): parse, check, translate, evaluate, complete.

A condition is a small expression over the robot's fields, constants and functions. Text is
parsed by a Lark LALR grammar (``grammar.lark``) into immutable nodes with source spans
(:mod:`.nodes`), type-checked against a :class:`ConditionContext` built from the design and its
platform profile (:mod:`.analysis`), and then translated to Python or C++ (:mod:`.translate`)
or evaluated directly (:mod:`.evaluate`). :mod:`.design` applies the rules to a whole machine
for :mod:`fsc.checker`. Python's ``True``/``False`` are accepted as well as ``true``/``false``,
as are Python's ``not``/``and``/``or`` (with C's precedence: ``not a == b`` is
``(!a) == b``, which the checker warns about).
"""

from fsc.conditions.analysis import (
    ConditionAnalysis,
    ConditionIssue,
    analyse_condition,
    check_condition,
    infer_types,
)
from fsc.conditions.complete import Completion, completions
from fsc.conditions.context import BOOL, DYNAMIC, FLOAT, INT, ConditionContext, ConstantValue
from fsc.conditions.errors import ConditionError, ConditionRuntimeError, ConditionSyntaxError
from fsc.conditions.evaluate import evaluate
from fsc.conditions.nodes import Binary, Call, Expr, Literal, Name, Unary
from fsc.conditions.parser import parse_condition
from fsc.conditions.runtime import python_prelude, runtime_globals
from fsc.conditions.translate import compile_condition, to_cpp, to_ecmascript, to_python

__all__ = [
    "BOOL", "DYNAMIC", "FLOAT", "INT", "Binary", "Call", "Completion", "ConditionAnalysis",
    "ConditionContext", "ConditionError", "ConditionIssue", "ConditionRuntimeError",
    "ConditionSyntaxError", "ConstantValue", "Expr", "Literal", "Name", "Unary",
    "analyse_condition", "check_condition", "compile_condition", "completions", "evaluate",
    "infer_types", "parse_condition", "python_prelude", "runtime_globals", "to_cpp",
    "to_ecmascript", "to_python",
]
