"""SPEC section 7 trace lines and run inputs, as JSON Lines.

A *trace* is one JSON object per planner step::

    {"step": 0, "state": "SearchBallState", "active": ["SearchBallState"],
     "actions": ["SearchObject"], "transition": "BallKnownT"}

plus ``"checked": [["BallKnownT", false], ...]`` in explain mode and, when an action of the
step has parameters (SPEC section 8.2), ``"args"`` after ``"actions"``: one object per action,
parameter -> value (``{}`` for an action without). :class:`StepRecord` is the one
in-memory form; every back end (engine, generated Python, generated C++, SCXML) writes and
compares these lines.

*Inputs* are one JSON object per step with robot field values, either with dotted names
(``{"ball.distance": 0.4}``) or nested objects (``{"ball": {"distance": 0.4}}``). A field keeps
its last value when a line omits it: :class:`InputRobot` holds the values, so applying line
after line to one robot gives exactly that rule. A line may give the step's time in seconds as
``"@time"`` (SPEC section 8.1); a time earlier than the line before's is an error at its line.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any, NamedTuple

from fsc.errors import FscError
from fsc.quoting import brief
from fsc.reserved import ROBOT_ATTRIBUTES
from fsc.values import TYPE_DEFAULTS


class TraceError(FscError):
    """A trace or inputs file that cannot be read: names the file and line."""


class UnsetFieldError(AttributeError):
    """A condition read a robot field that has no value yet.

    An AttributeError, so code that probes with ``getattr(robot, name, default)`` still works.
    """

    def __init__(self, field: str) -> None:
        super().__init__(f"robot field {field!r} has no value (no input gave it yet)")
        self.field = field


class StepRecord(NamedTuple):
    """What happened in one planner step (SPEC section 7).

    A named tuple: immutable and four times cheaper to build than a frozen dataclass, which
    matters to listeners and explain mode, which get one record per step.
    """

    step: int
    state: str
    """The active leaf during the step."""
    active: tuple[str, ...]
    """The whole active chain during the step, outermost first."""
    actions: tuple[str, ...]
    """The actions run (or, without a platform, recorded) in the step, in order."""
    transition: str | None
    """The transition taken at the end of the step; None when none was."""
    checked: tuple[tuple[str, bool | None], ...] | None = None
    """Explain mode only: every condition evaluated in the step, in order, with its value
    (None: evaluating it failed and the error was logged)."""
    args: tuple[dict[str, bool | int | float], ...] | None = None
    """Parallel to ``actions`` when an action of the step has parameters: parameter -> value
    (``{}`` for an action without); None when none has."""
    inputs: Mapping[str, bool | int | float] | None = None
    """When asked for (``--record-inputs``): the robot's field values the step saw, dotted
    name -> value (SPEC section 9's ``"inputs"``, the last key of the line); None otherwise."""

    def to_json_dict(self) -> dict[str, Any]:
        line: dict[str, Any] = {
            "step": self.step,
            "state": self.state,
            "active": list(self.active),
            "actions": list(self.actions),
        }
        if self.args is not None:
            line["args"] = [dict(a) for a in self.args]
        line["transition"] = self.transition
        if self.checked is not None:
            line["checked"] = [[tid, value] for tid, value in self.checked]
        if self.inputs is not None:
            line["inputs"] = dict(self.inputs)
        return line

    def to_json(self) -> str:
        return json.dumps(self.to_json_dict(), separators=(", ", ": "))

    @classmethod
    def from_json_dict(cls, data: Mapping[str, Any]) -> StepRecord:
        """The record of one trace line; raises ValueError naming what is wrong."""
        try:
            step, state = data["step"], data["state"]
            active, actions = data["active"], data["actions"]
            transition = data["transition"]
        except KeyError as exc:
            raise ValueError(f"trace line has no {exc.args[0]!r}") from None
        if not isinstance(step, int) or isinstance(step, bool):
            raise ValueError(f"'step' must be an integer, not {step!r}")
        if not isinstance(state, str):
            raise ValueError(f"'state' must be a string, not {state!r}")
        if not _strings(active) or not _strings(actions):
            raise ValueError("'active' and 'actions' must be lists of strings")
        if transition is not None and not isinstance(transition, str):
            raise ValueError(f"'transition' must be a string or null, not {transition!r}")
        checked = data.get("checked")
        if checked is not None:
            if not isinstance(checked, list) or not all(
                isinstance(c, list) and len(c) == 2 and isinstance(c[0], str)
                and (c[1] is None or isinstance(c[1], bool)) for c in checked
            ):
                raise ValueError("'checked' must be a list of [transition id, true|false]")
            checked = tuple((c[0], c[1]) for c in checked)
        args = data.get("args")
        if args is not None:
            if not isinstance(args, list) or len(args) != len(actions) or not all(
                isinstance(a, dict) and all(isinstance(k, str) and _is_value(v)
                                            for k, v in a.items()) for a in args
            ):
                raise ValueError("'args' must be a list of objects (parameter -> number or "
                                 "true/false), one per action")
            args = tuple(dict(a) for a in args)
        inputs = data.get("inputs")
        if inputs is not None:
            if not isinstance(inputs, dict) or not all(
                    isinstance(k, str) and _is_value(v) for k, v in inputs.items()):
                raise ValueError("'inputs' must be an object of field name -> number or "
                                 "true/false")
            inputs = dict(inputs)
        return cls(step, state, tuple(active), tuple(actions), transition, checked, args,
                   inputs)


def _is_value(value: Any) -> bool:
    return isinstance(value, bool | int | float)


def _strings(value: Any) -> bool:
    return isinstance(value, list) and all(isinstance(v, str) for v in value)


# ---- trace files --------------------------------------------------------------------------


def write_trace(records: Iterable[StepRecord], out: str | Path | IO[str]) -> None:
    """Write records as JSON Lines to a path or an open text stream."""
    if isinstance(out, str | Path):
        import io

        from fsc.io.atomic import atomic_open

        # atomically, never through a link planted at the name
        with atomic_open(out) as handle:
            stream = io.TextIOWrapper(handle, encoding="utf-8", newline="\n")
            write_trace(records, stream)
            stream.detach()
        return
    for record in records:
        out.write(record.to_json() + "\n")


def read_trace(path: str | Path) -> list[StepRecord]:
    """Read a trace file; a malformed line raises TraceError with ``FILE:LINE``."""
    records = []
    for lineno, data in _json_lines(path):
        try:
            records.append(StepRecord.from_json_dict(data))
        except ValueError as exc:
            raise TraceError(f"{path}:{lineno}: {exc}") from None
    return records


def _json_lines(path: str | Path) -> Iterator[tuple[int, dict[str, Any]]]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise TraceError(f"{path}: cannot read: {exc}") from None
    for lineno, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except json.JSONDecodeError as exc:
            raise TraceError(f"{path}:{lineno}:{exc.colno}: not JSON: {exc.msg}") from None
        except RecursionError:  # Python's JSON reader gives up near 1,000 levels
            raise TraceError(f"{path}:{lineno}: objects or arrays nested too deeply "
                             f"(at most {MAX_INPUT_NESTING})") from None
        if not isinstance(data, dict):
            raise TraceError(f"{path}:{lineno}: expected a JSON object, got {brief(data)}")
        yield lineno, data


# ---- inputs ---------------------------------------------------------------------------------


MAX_INPUT_NESTING = 32
"""How deep an inputs line may nest field groups (``{"a": {"b": ...}}``)."""


def flatten_input(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"ball": {"distance": 1}, "ball.x": 2}`` -> ``{"ball.distance": 1, "ball.x": 2}``.

    Raises ValueError for values that are not numbers or booleans, and for names that are not
    dotted identifiers (they could never be read by a condition).
    """
    flat: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        parts = name.split(".")
        if not all(part.isidentifier() and not part.startswith("_") for part in parts):
            raise ValueError(f"{brief(name)} is not a robot field name")
        if parts[0] in ROBOT_ATTRIBUTES:
            raise ValueError(f"{name!r} cannot be a robot field: the robot object uses the "
                             f"name {parts[0]!r} itself")
        if len(parts) > MAX_INPUT_NESTING:
            raise ValueError(f"{brief(name)} is nested more than {MAX_INPUT_NESTING} deep")
        if isinstance(value, dict):
            flat.update(flatten_input(value, name + "."))
        elif isinstance(value, bool | int | float):
            flat[name] = value
        else:
            raise ValueError(f"field {brief(name)}: {brief(value)} is not a number or "
                             "true/false")
    return flat


TIME_KEY = "@time"
"""The key of an inputs line that gives the step's time in seconds (SPEC section 8.1)."""


def read_inputs(path: str | Path) -> list[dict[str, Any]]:
    """Read an inputs file: one flattened dict (dotted names) per step, in order; ``"@time"``
    is kept as it is (a number, never earlier than the line before's)."""
    lines = []
    last_time = None
    for lineno, data in _json_lines(path):
        try:
            time = data.get(TIME_KEY)
            if TIME_KEY in data:
                time = input_time(time, last_time)
                data = {k: v for k, v in data.items() if k != TIME_KEY}
            line = flatten_input(data)
        except ValueError as exc:
            raise TraceError(f"{path}:{lineno}: {exc}") from None
        if time is not None:
            line[TIME_KEY] = last_time = time
        lines.append(line)
    return lines


def input_time(value: Any, last: float | None) -> float:
    """The ``"@time"`` of an inputs line as a float; ValueError when it is not a finite
    number or earlier than ``last``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or value != value \
            or value in (float("inf"), float("-inf")):
        raise ValueError(f"'{TIME_KEY}' must be a number of seconds, not {brief(value)}")
    if last is not None and value < last:
        raise ValueError(f"'{TIME_KEY}' goes backwards: {value!r} after {last!r}")
    return float(value)


_TYPES: dict[str, tuple[type, ...]] = {"bool": (bool,), "int": (int,), "float": (int, float)}


class _Fields:
    """One level of an :class:`InputRobot`: attributes are fields or nested levels."""

    def __init__(self, path: str) -> None:
        object.__setattr__(self, "_path", path)

    def __getattr__(self, name: str) -> Any:
        # Only called when the attribute is missing: normal reads cost nothing extra.
        if name.startswith("__"):
            raise AttributeError(name)
        raise UnsetFieldError(self._path + name)

    def __repr__(self) -> str:
        items = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k[0] != "_")
        return f"{type(self).__name__}({items})"


class InputRobot(_Fields):
    """The abstract robot of ``fsc run``: plain attributes, nested objects for dotted names.

    With a profile's field types (``{"ball.distance": "float"}``), every field starts at its
    value in ``initial`` or else at the type's default (false, 0, 0.0), and unknown names and
    wrong types are refused. Without, any dotted name is accepted and reading a field never
    set raises :class:`UnsetFieldError`.
    """

    def __init__(self, fields: Mapping[str, str] | None = None,
                 initial: Mapping[str, Any] | None = None) -> None:
        super().__init__("")
        object.__setattr__(self, "_types", dict(fields) if fields is not None else None)
        initial = initial or {}
        for name, type_ in (fields or {}).items():
            self.set(name, initial.get(name, TYPE_DEFAULTS.get(type_, 0)))

    @classmethod
    def for_profile(cls, profile: Any | None) -> InputRobot:
        """The robot of a platform profile (``fsc.platform.Profile``): its typed fields at
        their initial values; None gives the untyped robot."""
        if profile is None:
            return cls()
        fields = profile.fields.values()
        return cls({f.name: f.type for f in fields}, {f.name: f.initial for f in fields})

    def set(self, name: str, value: Any) -> None:
        """Set a dotted field, creating the nested levels it needs."""
        if name.partition(".")[0] in ROBOT_ATTRIBUTES:  # would hide this very method
            raise ValueError(f"{brief(name)} cannot be a robot field: the robot object uses "
                             f"the name {name.partition('.')[0]!r} itself")
        types = self._types
        if types is not None:
            if name not in types:
                raise ValueError(f"the platform declares no robot field {brief(name)}")
            allowed = _TYPES.get(types[name], (bool, int, float))
            if not isinstance(value, allowed) or (
                isinstance(value, bool) and types[name] != "bool"
            ):
                raise ValueError(f"field {name!r} is {types[name]}, not {brief(value)}")
            if types[name] == "float" and isinstance(value, int):
                value = float(value)  # an int is accepted for a float field; floats stay
        *parents, leaf = name.split(".")
        level: _Fields = self
        path = ""
        for part in parents:
            path += part + "."
            child = level.__dict__.get(part)
            if not isinstance(child, _Fields):
                if child is not None:
                    raise ValueError(f"{path[:-1]!r} is a field, it cannot hold {name!r}")
                child = _Fields(path)
                object.__setattr__(level, part, child)
            level = child
        if isinstance(level.__dict__.get(leaf), _Fields):
            raise ValueError(f"{name!r} holds fields, it cannot be given a value")
        object.__setattr__(level, leaf, value)

    def apply(self, line: Mapping[str, Any]) -> None:
        """Apply one flattened input line; fields it omits keep their values (``"@time"``
        is the step's time, not a field)."""
        for name, value in line.items():
            if name != TIME_KEY:
                self.set(name, value)
