"""What a condition may refer to: the robot's typed fields, constants and functions.

A :class:`ConditionContext` is built once per design (``for_design``) and then used for every
condition of it: the checker, the editor (on each keystroke), the translators and the evaluator
all read it. Without a platform the context is *dynamic*: any ``robot.…`` field is allowed and
its type is only known at run time.

A context is not changed once it is in use (build a new one when the design or its platform
changes): :attr:`ConditionContext.field_groups` and :attr:`ConditionContext.fingerprint` are
computed once, and the analysis cache of :mod:`fsc.conditions.analysis` is keyed by the
fingerprint.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

from fsc.conditions.functions import BUILTIN_FUNCTIONS, FunctionDecl
from fsc.errors import ModelError
from fsc.model import parse_literal
from fsc.values import BOOL, DYNAMIC, FLOAT, INT, TYPES, type_of_value

if TYPE_CHECKING:
    from fsc.model import Machine
    from fsc.platform.profile import Profile

__all__ = ["BOOL", "CLOCK_NAMES", "DYNAMIC", "FLOAT", "INT", "STATE_DESCRIPTIONS", "STATE_NAMES",
           "TYPES",
           "ConditionContext", "ConstantValue", "type_of_value"]

STATE_NAMES = {"time": FLOAT, "steps": INT, "done": BOOL, "aborted": BOOL}
"""``state.time`` (seconds since the holding state's entry step) and ``state.steps`` (steps
since then), SPEC section 8.1: valid in every condition and parameter, with or without a
platform; a profile cannot declare them. ``state.done`` / ``state.aborted``: the composite
state holding the transition has reached a target / aborted state (:mod:`fsc.ends`; the
checker refuses them elsewhere)."""
CLOCK_NAMES = ("time", "steps")
"""The state names that need a clock at run time."""
STATE_DESCRIPTIONS = {
    "time": "seconds since the state holding this transition (or action) was entered",
    "steps": "steps since the state holding this transition (or action) was entered",
    "done": "the composite state holding this transition has reached a target state",
    "aborted": "the composite state holding this transition has reached an aborted state",
}


@dataclass(frozen=True)
class ConstantValue:
    name: str
    type: str
    value: bool | int | float
    origin: str = "platform"
    """``"platform"`` or ``"design"``."""


@dataclass
class ConditionContext:
    fields: dict[str, str] | None = None
    """Robot field (dotted, without ``robot.``) -> type; None: no platform, any field allowed."""
    constants: dict[str, ConstantValue] = field(default_factory=dict)
    functions: dict[str, FunctionDecl] = field(default_factory=lambda: dict(BUILTIN_FUNCTIONS))
    profile_name: str | None = None
    field_descriptions: dict[str, str] = field(default_factory=dict)

    @property
    def dynamic(self) -> bool:
        return self.fields is None

    @classmethod
    def for_design(cls, machine: Machine | None, profile: Profile | None) -> ConditionContext:
        """The context of ``machine``'s conditions; design constants override the platform's.

        A design constant whose ``expr`` is not a literal is left out here (the checker
        reports it)."""
        constants: dict[str, ConstantValue] = {}
        functions = dict(BUILTIN_FUNCTIONS)
        fields = None
        descriptions: dict[str, str] = {}
        if profile is not None:
            fields = {name: f.type for name, f in profile.fields.items()}
            descriptions = {name: f.description for name, f in profile.fields.items()}
            for decl in profile.constants.values():
                constants[decl.name] = ConstantValue(decl.name, decl.type, decl.value,
                                                     "platform")
            functions.update(profile.functions)
        for c in (machine.constants if machine is not None else ()):
            try:
                value = parse_literal(c.expr)
            except ModelError:
                continue
            constants[c.id] = ConstantValue(c.id, type_of_value(value), value, "design")
        return cls(fields, constants, functions, profile.name if profile else None, descriptions)

    @classmethod
    def typed(cls, fields: Mapping[str, str],
              constants: Mapping[str, bool | int | float] | None = None,
              functions: Iterable[FunctionDecl] = ()) -> ConditionContext:
        """A context from plain data (tests, tools): ``{"ball.distance": "float"}``."""
        consts = {name: ConstantValue(name, type_of_value(v), v, "design")
                  for name, v in (constants or {}).items()}
        funcs = dict(BUILTIN_FUNCTIONS)
        funcs.update({f.name: f for f in functions})
        return cls(dict(fields), consts, funcs)

    def field_type(self, name: str) -> str | None:
        """Type of robot field ``name``; DYNAMIC without a platform; None when unknown."""
        if self.fields is None:
            return DYNAMIC
        return self.fields.get(name)

    @cached_property
    def fingerprint(self) -> tuple:
        """Everything that the analysis of a condition reads, as a hashable value: two
        contexts with equal fingerprints give every condition the same analysis.

        Order is kept (not sorted): suggestions pick among candidates in their order.
        Field descriptions are left out (only completion shows them)."""
        return (
            None if self.fields is None else tuple(self.fields.items()),
            tuple(self.constants.items()),
            tuple(self.functions.items()),
            self.profile_name,
        )

    @cached_property
    def field_groups(self) -> dict[str, list[str]]:
        """Dotted prefixes that group fields -> their fields (``ball`` -> ``ball.distance``...)."""
        groups: dict[str, list[str]] = {}
        for name in self.fields or ():
            parts = name.split(".")
            for i in range(1, len(parts)):
                groups.setdefault(".".join(parts[:i]), []).append(name)
        return groups
