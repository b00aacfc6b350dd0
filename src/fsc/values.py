"""The value types of the condition language and of platform profiles, in one leaf module.

Types are the strings ``"bool"``, ``"int"`` and ``"float"``; a robot field of a design without
a platform is ``"dynamic"`` (its type is only known at run time). Nothing here imports the rest
of the package, so the model, the profiles and the conditions can all read it.
"""

from __future__ import annotations

BOOL, INT, FLOAT = "bool", "int", "float"
DYNAMIC = "dynamic"
"""The type of a robot field when there is no platform to say it."""
TYPES = (BOOL, INT, FLOAT)
TYPE_DEFAULTS: dict[str, bool | int | float] = {BOOL: False, INT: 0, FLOAT: 0.0}
"""The value a field or parameter of each type starts at when nothing says otherwise."""


def value_type(value: object) -> str | None:
    """``"bool"``, ``"int"`` or ``"float"`` for a literal value; None for anything else."""
    if isinstance(value, bool):
        return BOOL
    if isinstance(value, int):
        return INT
    if isinstance(value, float):
        return FLOAT
    return None


def type_of_value(value: object) -> str:
    """The type of a constant's value (anything that is not bool or int counts as float)."""
    return value_type(value) or FLOAT
