"""The robot fields a design without a platform reads, and their types.

A platform-less design declares no fields: the Run panel and the code generator both infer
them here, from how the conditions use each one. A field used only as a truth value (an
operand of ``!``, ``&&``, ``||``, or a whole condition) is ``bool``; one used as a number
anywhere is ``float`` (integers are exact in a double up to 2**53). A number wins: in
``robot.a && robot.a > 1`` the user compares ``a`` with 1, so it is a number, the Run panel
offers a number for it, and the code generator (whose conditions are typed) refuses the
design at ``&&`` ("needs bool operands"), which says what to write: ``robot.a != 0``.
"""

from __future__ import annotations

from collections.abc import Iterable

from fsc.conditions.nodes import Binary, Expr, Name, Unary, walk
from fsc.model import Machine

__all__ = ["infer_field_types", "infer_fields"]


def infer_field_types(exprs: Iterable[Expr]) -> dict[str, str]:
    """Dotted robot field -> ``"bool"`` or ``"float"``, in first-use order."""
    fields: dict[str, str] = {}
    for expr in exprs:
        truth = {id(expr)}
        for node in walk(expr):
            if isinstance(node, Unary) and node.op == "!":
                truth.add(id(node.operand))
            elif isinstance(node, Binary) and node.op in ("&&", "||"):
                truth.update((id(node.left), id(node.right)))
            elif isinstance(node, Name) and node.is_robot and node.field:
                kind = "bool" if id(node) in truth else "float"
                if fields.get(node.field) != "float":  # a number anywhere wins
                    fields[node.field] = kind
    return fields


def infer_fields(machine: Machine) -> dict[str, str]:
    """The fields the machine's conditions read (raw-code and unparsable ones skipped)."""
    from fsc.conditions.analysis import cached_analysis

    exprs = []
    for _, transition in machine.all_transitions():
        if transition.lang:
            continue
        expr = cached_analysis(transition.cond).expr
        if expr is not None:
            exprs.append(expr)
    return infer_field_types(exprs)
