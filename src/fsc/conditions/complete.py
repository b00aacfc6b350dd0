"""Completion candidates for the designer's condition editor (called on every keystroke).

At a cursor, the word being typed is the run of name characters and dots before it. After
``robot.`` the candidates are the platform's robot fields (``robot.ba`` offers
``ball.distance``, ``ballknown``, ...); elsewhere, constants, functions, ``robot`` and the
keywords. :class:`Completion` says which text it replaces (``start``..cursor).
"""

from __future__ import annotations

from dataclasses import dataclass

from fsc.conditions.context import STATE_DESCRIPTIONS, STATE_NAMES, ConditionContext

_KEYWORDS = ("true", "false", "and", "or", "not")
_WORD = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")


@dataclass(frozen=True)
class Completion:
    label: str
    """The text to insert (for a robot field, the part after ``robot.``)."""
    kind: str
    """``"field"``, ``"constant"``, ``"function"``, ``"robot"`` or ``"keyword"``."""
    detail: str = ""
    """Type, value or signature, and a description, for the completion popup."""
    start: int = 0
    """Offset in the text where the replaced prefix begins; it ends at the cursor."""


def completions(text: str, cursor: int | None = None,
                context: ConditionContext | None = None) -> list[Completion]:
    """Candidates at ``cursor`` (default: end of text) matching the prefix being typed."""
    context = context or ConditionContext()
    cursor = len(text) if cursor is None else max(0, min(cursor, len(text)))
    begin = cursor
    while begin > 0 and text[begin - 1] in _WORD:
        begin -= 1
    word = text[begin:cursor]
    if word[:1].isdigit():
        return []
    if word.startswith("robot."):
        return _fields(word[len("robot."):], begin + len("robot."), context)
    if word.startswith("state."):
        prefix = word[len("state."):]
        return [Completion(name, "field", f"{t}: {STATE_DESCRIPTIONS[name]}",
                           begin + len("state."))
                for name, t in STATE_NAMES.items() if name.startswith(prefix)]
    if "." in word:
        return []
    found: list[Completion] = []
    for c in sorted(context.constants.values(), key=lambda c: c.name):
        if c.name.startswith(word):
            found.append(Completion(c.name, "constant", f"{c.type} = {_show(c.value)} "
                                    f"({c.origin})", begin))
    for f in sorted(context.functions.values(), key=lambda f: f.name):
        if f.name.startswith(word):
            detail = f.signature + (f": {f.description}" if f.description else "")
            found.append(Completion(f.name, "function", detail, begin))
    if "robot".startswith(word):
        found.append(Completion("robot", "robot", "the robot's fields: robot.…", begin))
    if word and "state".startswith(word):
        found.append(Completion("state", "robot", "the state's clock: state.time, state.steps",
                                begin))
    found += [Completion(k, "keyword", "", begin) for k in _KEYWORDS if word and
              k.startswith(word)]
    return found


def _fields(prefix: str, start: int, context: ConditionContext) -> list[Completion]:
    if context.fields is None:
        return []
    out = []
    for name in sorted(context.fields):
        if name.startswith(prefix):
            description = context.field_descriptions.get(name, "")
            detail = context.fields[name] + (f": {description}" if description else "")
            out.append(Completion(name, "field", detail, start))
    return out


def _show(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)
