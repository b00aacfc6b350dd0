"""Platform profiles (SPEC section 5): what one robot offers to a design, read from TOML.

A profile is a ``*.platform.toml`` file::

    name = "soccer"
    description = "A humanoid soccer robot"

    [robot]                      # typed fields; nested tables give dotted names
    ballknown = { type = "bool", description = "the ball is seen" }
    fallen = "bool"              # short form: just the type
    [robot.ball]
    distance = { type = "float", description = "metres", default = 10.0 }

    [constants]
    threshold = { type = "float", value = 0.3, description = "..." }
    kicks = 3                    # short form: the type follows the value

    [functions.angle_diff]       # abs, min and max are built in
    params = ["float", "float"]
    returns = "float"
    cpp = "fsc::angle_diff"

    [actions]
    Kick = "kick the ball"       # or { description = "...", any = "extra keys" }

    [codegen]                    # extra keys are kept for the generator (codegen dict)
    target = "cpp"               # "cpp", "python" or a folder relative to the profile
    output = "generated"

    [build]
    command = "make"
    cwd = "generated"

Errors are :class:`ProfileError` with the file, line and column: tomllib's own syntax errors
carry them, and for schema errors the line of the offending key is looked up in the text.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path

from fsc.conditions.functions import BUILTIN_FUNCTIONS, FunctionDecl
from fsc.errors import DesignLoadError
from fsc.quoting import brief
from fsc.reserved import ROBOT_ATTRIBUTES, reserved_in
from fsc.suggest import did_you_mean
from fsc.values import TYPE_DEFAULTS, TYPES, value_type

SUFFIX = ".platform.toml"
_ARTICLE = {"bool": "a", "int": "an", "float": "a"}
_TOP_KEYS = ("name", "description", "period", "robot", "constants", "functions", "actions",
             "codegen", "build")
DEFAULT_PERIOD = 0.01
"""Seconds per planner step when a profile does not say (SPEC section 8.1)."""
_RANGE_KEYS = ("min", "max", "unit")
_PUBLIC_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

# Profile strings that reach generated code or a command line are checked for what they are,
# so none can break out of the ``#include "..."``, the Makefile rule or the expression it lands in.
FILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]{0,99}\Z")
"""A file name in the output folder (``[codegen] actions_header``): no folders, no spaces,
quotes, ``$`` or line breaks."""
HEADER_PATH = re.compile(r"[A-Za-z0-9_.][A-Za-z0-9_./+-]{0,199}\Z")
"""A header a generated file includes (``[codegen] includes``), relative, as in
``#include "fsc/angles.hpp"``."""
CPP_NAME = re.compile(r"(::)?[A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)*\Z")
"""A C++ function spelling (``[functions.f] cpp``): a possibly qualified name, never code."""
JS_NAME = re.compile(r"[A-Za-z_$][A-Za-z0-9_$]*(\.[A-Za-z_$][A-Za-z0-9_$]*)*\Z")
"""An ECMAScript function spelling (``[functions.f] ecmascript``, SCXML export): a dotted
name such as ``Math.hypot``, never code."""
MAX_NESTING = 32
"""How deep a profile's tables and arrays may nest (a robot's field groups are a few deep)."""


class ProfileError(DesignLoadError):
    """A platform profile that cannot be used; names the profile file and, when known, the
    line and column (``message``, ``file``, ``line``, ``column`` as for design files)."""


@dataclass(frozen=True)
class Field:
    name: str
    """Dotted, without ``robot.``: ``ball.distance``."""
    type: str
    description: str = ""
    default: bool | int | float | None = None
    """The value before any input sets it; None: false, 0 or 0.0."""
    min: int | float | None = None
    max: int | float | None = None
    """The range of the value (XABSL's symbol ranges), when the profile says; None: open."""
    unit: str = ""
    """The unit of the value (``m``, ``rad``), when the profile says."""

    @property
    def initial(self) -> bool | int | float:
        if self.default is not None:
            return self.default
        return TYPE_DEFAULTS[self.type]


@dataclass(frozen=True)
class ConstantDecl:
    name: str
    type: str
    value: bool | int | float
    description: str = ""


@dataclass(frozen=True)
class ParamDecl:
    """A parameter of an action (SPEC section 8.2): typed, with an optional default, range
    and unit."""

    name: str
    type: str
    default: bool | int | float | None = None
    """The value when a design does not give the parameter; None: the design must give it."""
    min: int | float | None = None
    max: int | float | None = None
    unit: str = ""
    description: str = ""

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass(frozen=True)
class ActionDecl:
    id: str
    description: str = ""
    extra: dict = field(default_factory=dict, compare=False, hash=False)
    """Keys besides ``description`` and ``params`` (generator details such as a C++ class
    name)."""
    params: dict[str, ParamDecl] = field(default_factory=dict, compare=False, hash=False)
    """The action's parameters in declaration order (the order of a trace's ``args``)."""


@dataclass(frozen=True)
class Profile:
    name: str
    description: str = ""
    fields: dict[str, Field] = field(default_factory=dict)
    constants: dict[str, ConstantDecl] = field(default_factory=dict)
    functions: dict[str, FunctionDecl] = field(default_factory=lambda: dict(BUILTIN_FUNCTIONS))
    """The profile's own functions and the built-in ones (``FunctionDecl.builtin``)."""
    actions: dict[str, ActionDecl] = field(default_factory=dict)
    target: str = "cpp"
    """A built-in target's name or a template folder relative to the profile file (both
    resolved by :func:`fsc.codegen.load_target`)."""
    output: str = "generated"
    """Output folder as written (the generator resolves it against the design's folder)."""
    build_command: str = "make"
    build_dir: str | None = None
    """Working folder of the build as written; None: the output folder."""
    path: Path | None = None
    """The file it was read from."""
    builtin: bool = False
    codegen: dict = field(default_factory=dict, compare=False, hash=False)
    """The whole ``[codegen]`` table, extra keys included."""
    build: dict = field(default_factory=dict, compare=False, hash=False)
    period: float = DEFAULT_PERIOD
    """Seconds per planner step: ``now(k) = k * period`` when the host gives no time."""


def builtin_profile_names() -> list[str]:
    folder = resources.files("fsc.platform").joinpath("profiles")
    return sorted(p.name[: -len(SUFFIX)] for p in folder.iterdir() if p.name.endswith(SUFFIX))


def load_profile(ref: str, *, design_path: Path | str | None = None) -> Profile:
    """A built-in profile by name, or a profile file by path (relative to the design file)."""
    if ref in builtin_profile_names():
        return _builtin(ref)
    path = Path(ref)
    if not path.is_absolute() and design_path is not None:
        path = Path(design_path).parent / path
    candidates = [path] if path.name.endswith(".toml") else [path, path.with_name(path.name +
                                                                                  SUFFIX)]
    for candidate in candidates:
        if candidate.is_file():
            return read_profile(candidate)
    names = builtin_profile_names()
    if path.is_dir():
        raise ProfileError(f"{path} is a folder, not a platform profile; name the file in it "
                           f"(*{SUFFIX})")
    raise ProfileError(f"no platform '{ref}': not a built-in profile ({', '.join(names)}) and "
                       f"no file {path}{_hint(ref, names)}")


@cache
def _builtin(name: str) -> Profile:
    resource = resources.files("fsc.platform").joinpath("profiles", name + SUFFIX)
    with resources.as_file(resource) as path:
        return parse_profile(path.read_text("utf-8"), path=path, builtin=True)


def read_profile(path: Path | str) -> Profile:
    path = Path(path)
    try:
        text = path.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(f"cannot read platform profile: {exc}", file=str(path)) from None
    return parse_profile(text, path=path)


def parse_profile(text: str, *, path: Path | None = None, builtin: bool = False) -> Profile:
    """Validate and build a profile from TOML text; raises ProfileError with a line."""
    file = str(path) if path is not None else None
    data = load_toml(text, file)
    return _Reader(text, file).profile(data, path, builtin)


def load_toml(text: str, file: str | None) -> dict:
    """TOML text as a dict, nested at most :data:`MAX_NESTING` deep; ProfileError at the
    line of a syntax error, or for nesting deeper than that (also what Python's own parser
    cannot take)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _toml_error(exc, file) from None
    except RecursionError:
        data = None
    if data is None or _depth(data) > MAX_NESTING:
        raise ProfileError(f"tables or arrays nested more than {MAX_NESTING} deep",
                           file=file)
    return data


def _depth(value, limit: int = MAX_NESTING + 1) -> int:
    """How deep tables and arrays nest in ``value`` (counting stops past ``limit``)."""
    deepest, level = 0, [value]
    for depth in range(1, limit + 1):
        level = [child for item in level if isinstance(item, dict | list)
                 for child in (item.values() if isinstance(item, dict) else item)]
        if not level:
            return deepest
        deepest = depth
    return deepest


def _toml_error(exc: tomllib.TOMLDecodeError, file: str | None) -> ProfileError:
    message = str(exc)
    match = re.search(r"\s*\(at line (\d+), column (\d+)\)\s*$", message)
    if match:
        return ProfileError(f"invalid TOML: {message[:match.start()]}", file=file,
                            line=int(match.group(1)), column=int(match.group(2)))
    match = re.search(r"\s*\(at end of document\)\s*$", message)
    if match:
        return ProfileError(f"invalid TOML: {message[:match.start()]} at the end of the file",
                            file=file)
    return ProfileError(f"invalid TOML: {message}", file=file)


class _KeyLines:
    """Finds the line that defines a key path (tomllib reports no positions for values)."""

    _HEADER = re.compile(r"\s*\[\[?\s*([^\]]*?)\s*\]\]?\s*(#.*)?$")
    _KEY = re.compile(r"\s*((?:[A-Za-z0-9_\-]+|\"[^\"]*\"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_\-]+|"
                      r"\"[^\"]*\"|'[^']*'))*)\s*=")
    _INLINE_KEY = re.compile(r"[{,]\s*([A-Za-z0-9_\-]+|\"[^\"]*\")\s*=")

    def __init__(self, text: str) -> None:
        self.lines: dict[tuple[str, ...], tuple[int, int]] = {}
        table: tuple[str, ...] = ()
        for number, line in enumerate(text.splitlines(), 1):
            header = self._HEADER.match(line)
            if header:
                table = self._split(header.group(1))
                self.lines.setdefault(table, (number, line.index("[") + 1))
                continue
            key = self._KEY.match(line)
            if key:
                path = table + self._split(key.group(1))
                self.lines.setdefault(path, (number, key.start(1) + 1))
                for inner in self._INLINE_KEY.finditer(line, key.end()):
                    self.lines.setdefault(path + self._split(inner.group(1)),
                                          (number, inner.start(1) + 1))

    @staticmethod
    def _split(dotted: str) -> tuple[str, ...]:
        parts = re.findall(r"\"[^\"]*\"|'[^']*'|[^.\s]+", dotted)
        return tuple(p.strip("\"'") for p in parts)

    def find(self, path: tuple[str, ...]) -> tuple[int | None, int | None]:
        for n in range(len(path), 0, -1):
            if path[:n] in self.lines:
                return self.lines[path[:n]]
        return None, None


class _Reader:
    def __init__(self, text: str, file: str | None) -> None:
        self.keys = _KeyLines(text)
        self.file = file

    def fail(self, path: tuple[str, ...], message: str) -> ProfileError:
        line, column = self.keys.find(path)
        where = ".".join(path)
        return ProfileError(f"{where}: {message}" if where else message, file=self.file,
                            line=line, column=column)

    def table(self, data, path: tuple[str, ...]) -> dict:
        if not isinstance(data, dict):
            raise self.fail(path, f"must be a table, not {_kind(data)}")
        return data

    def string(self, data, path: tuple[str, ...]) -> str:
        if not isinstance(data, str):
            raise self.fail(path, f"must be a string, not {_kind(data)}")
        return data

    def matching(self, data, pattern: re.Pattern[str], path: tuple[str, ...], what: str
                 ) -> str:
        """A string that is a ``what`` (a file name, a C++ name): anything else is refused,
        since it would land in generated code or a command as it is."""
        text = self.string(data, path)
        if not pattern.match(text) or "/../" in f"/{text}/":
            raise self.fail(path, f"{brief(text)} is not {what}")
        return text

    def folder(self, data, path: tuple[str, ...]) -> str:
        """A folder as written (resolved later, against the design's folder)."""
        text = self.string(data, path)
        if not text.strip() or any(ord(c) < 32 or ord(c) == 127 for c in text):
            raise self.fail(path, f"{brief(text)} is not a folder name")
        return text

    def type_name(self, data, path: tuple[str, ...]) -> str:
        if data not in TYPES:
            raise self.fail(path, f"unknown type {data!r}: use bool, int or float"
                            f"{_hint(str(data), TYPES)}")
        return data

    def name(self, key: str, path: tuple[str, ...], what: str, pattern=_PUBLIC_NAME) -> None:
        if not pattern.match(key):
            raise self.fail(path, f"{what} {key!r} is not a valid name (letters, digits and "
                            "'_', starting with a letter)")
        language = reserved_in(key)
        if language is not None:
            raise self.fail(path, f"{what} {key!r} is a reserved word in {language}, so "
                            "generated code could not name it: choose another name")

    def value(self, value, type_: str, path: tuple[str, ...]):
        ok = {"bool": isinstance(value, bool),
              "int": isinstance(value, int) and not isinstance(value, bool),
              "float": isinstance(value, int | float) and not isinstance(value, bool)}[type_]
        if not ok:
            raise self.fail(path, f"value {value!r} is not {_ARTICLE[type_]} {type_}")
        if type_ == "int" and not -(2**63) <= value < 2**63:
            raise self.fail(path, f"value {value} does not fit a 64-bit int")
        if type_ == "float":
            value = float(value)
            if value != value or value in (float("inf"), float("-inf")):
                raise self.fail(path, "value must be a finite number")
        return value

    def unknown_keys(self, table: dict, allowed, path: tuple[str, ...]) -> None:
        for key in table:
            if key not in allowed:
                raise self.fail(path + (key,), f"unknown key (expected one of "
                                f"{', '.join(allowed)}){_hint(key, allowed)}")

    # ---- sections ----------------------------------------------------------------------

    def profile(self, data: dict, path: Path | None, builtin: bool) -> Profile:
        self.unknown_keys(data, _TOP_KEYS, ())
        if "name" not in data:
            raise ProfileError("a platform profile needs a name (name = \"...\")",
                               file=self.file, line=1)
        name = self.string(data["name"], ("name",))
        description = self.string(data.get("description", ""), ("description",))
        period = self.value(data.get("period", DEFAULT_PERIOD), "float", ("period",))
        if not period > 0:
            raise self.fail(("period",), "the period is a number of seconds greater than 0")
        fields: dict[str, Field] = {}
        self.fields(self.table(data.get("robot", {}), ("robot",)), ("robot",), fields)
        constants = self.constants(self.table(data.get("constants", {}), ("constants",)))
        functions = dict(BUILTIN_FUNCTIONS)
        functions.update(self.functions(self.table(data.get("functions", {}), ("functions",))))
        actions = self.actions(self.table(data.get("actions", {}), ("actions",)))
        codegen = self.table(data.get("codegen", {}), ("codegen",))
        target = self.folder(codegen.get("target", "cpp"), ("codegen", "target"))
        output = self.folder(codegen.get("output", "generated"), ("codegen", "output"))
        self.codegen_strings(codegen)
        build = self.table(data.get("build", {}), ("build",))
        self.unknown_keys(build, ("command", "cwd"), ("build",))
        command = self.string(build.get("command", "make"), ("build", "command"))
        if any(ord(c) < 32 and c != "\t" for c in command):
            raise self.fail(("build", "command"), "the build command must be one line")
        cwd = build.get("cwd")
        if cwd is not None:
            self.folder(cwd, ("build", "cwd"))
        for const in constants:
            if const in functions:
                raise self.fail(("constants", const), f"constant {const!r} has the name of a "
                                "function")
        if "state" in constants or "state" in functions:
            raise self.fail(("constants" if "state" in constants else "functions", "state"),
                            "'state' is the language's own (state.time, state.steps): a "
                            "profile cannot declare it")
        return Profile(name, description, fields, constants, functions, actions, target,
                       output, command, cwd, path, builtin, dict(codegen), dict(build),
                       period)

    def codegen_strings(self, codegen: dict) -> None:
        """The ``[codegen]`` keys the built-in targets write into code and the Makefile."""
        if "actions_header" in codegen:
            self.matching(codegen["actions_header"], FILE_NAME, ("codegen", "actions_header"),
                          "a file name (letters, digits, '_', '.', '-', '+'; no folders)")
        includes = codegen.get("includes", [])
        if not isinstance(includes, list):
            raise self.fail(("codegen", "includes"), "must be a list of header names")
        for header in includes:
            self.matching(header, HEADER_PATH, ("codegen", "includes"),
                          "a header name (letters, digits, '_', '.', '-', '+', '/')")

    def fields(self, table: dict, path: tuple[str, ...], out: dict[str, Field]) -> None:
        if len(path) > MAX_NESTING:
            raise self.fail(path, f"field groups nested more than {MAX_NESTING} deep")
        for key, spec in table.items():
            here = path + (key,)
            self.name(key, here, "field")
            if len(here) == 2 and key in ROBOT_ATTRIBUTES:
                raise self.fail(here, f"field {key!r} cannot be a robot field: the robot "
                                "object uses the name itself; choose another")
            dotted = ".".join(here[1:])
            if isinstance(spec, str):
                out[dotted] = Field(dotted, self.type_name(spec, here))
            elif isinstance(spec, dict) and "type" in spec:
                self.unknown_keys(spec, ("type", "description", "default") + _RANGE_KEYS, here)
                type_ = self.type_name(spec["type"], here + ("type",))
                default = spec.get("default")
                if default is not None:
                    default = self.value(default, type_, here + ("default",))
                low, high, unit = self.range(spec, type_, here)
                out[dotted] = Field(dotted, type_,
                                    self.string(spec.get("description", ""),
                                                here + ("description",)), default,
                                    low, high, unit)
            elif isinstance(spec, dict):
                if not spec:
                    raise self.fail(here, "empty group of fields")
                self.fields(spec, here, out)
            else:
                raise self.fail(here, f"a field is a type (\"bool\", \"int\", \"float\") or a "
                                f"table with a type, not {_kind(spec)}")

    def constants(self, table: dict) -> dict[str, ConstantDecl]:
        out = {}
        for key, spec in table.items():
            here = ("constants", key)
            self.name(key, here, "constant")
            if isinstance(spec, dict):
                self.unknown_keys(spec, ("type", "value", "description"), here)
                if "value" not in spec:
                    raise self.fail(here, "a constant needs a value")
                type_ = (self.type_name(spec["type"], here + ("type",)) if "type" in spec
                         else value_type(spec["value"]))
                if type_ is None:
                    raise self.fail(here + ("value",), "value must be a number or a bool")
                value = self.value(spec["value"], type_, here + ("value",))
                description = self.string(spec.get("description", ""), here + ("description",))
            else:
                type_ = value_type(spec)
                if type_ is None:
                    raise self.fail(here, f"a constant is a number, a bool or a table with "
                                    f"type and value, not {_kind(spec)}")
                value, description = self.value(spec, type_, here), ""
            out[key] = ConstantDecl(key, type_, value, description)
        return out

    def functions(self, table: dict) -> dict[str, FunctionDecl]:
        out = {}
        for key, spec in table.items():
            here = ("functions", key)
            self.name(key, here, "function")
            if key in BUILTIN_FUNCTIONS:
                raise self.fail(here, f"'{key}' is a built-in function; choose another name")
            spec = self.table(spec, here)
            params = spec.get("params", [])
            if not isinstance(params, list):
                raise self.fail(here + ("params",), "params must be a list of types")
            types = tuple(self.type_name(p, here + ("params",)) for p in params)
            if "returns" not in spec:
                raise self.fail(here, "a function needs a return type (returns = \"...\")")
            returns = self.type_name(spec["returns"], here + ("returns",))
            description = self.string(spec.get("description", ""), here + ("description",))
            cpp = self.matching(spec.get("cpp", key), CPP_NAME, here + ("cpp",),
                                "a C++ function name (such as fsc::angle_diff): a profile "
                                "names the function, it does not hold code")
            ecmascript = spec.get("ecmascript", "")
            if ecmascript != "":
                ecmascript = self.matching(ecmascript, JS_NAME, here + ("ecmascript",),
                                           "an ECMAScript function name (such as Math.hypot)")
            extra = {k: v for k, v in spec.items()
                     if k not in ("params", "returns", "description", "cpp", "ecmascript")}
            out[key] = FunctionDecl(key, types, returns, description, cpp=cpp,
                                    python=f"_fsc_fn_{key}", ecmascript=ecmascript,
                                    extra=extra)
        return out

    def actions(self, table: dict) -> dict[str, ActionDecl]:
        out = {}
        for key, spec in table.items():
            here = ("actions", key)
            self.name(key, here, "action", _IDENTIFIER)
            if isinstance(spec, str):
                out[key] = ActionDecl(key, spec)
            elif isinstance(spec, dict):
                description = self.string(spec.get("description", ""), here + ("description",))
                extra = {k: v for k, v in spec.items() if k not in ("description", "params")}
                params = self.params(self.table(spec.get("params", {}), here + ("params",)),
                                     here + ("params",))
                out[key] = ActionDecl(key, description, extra, params)
            else:
                raise self.fail(here, f"an action is a description or a table, not "
                                f"{_kind(spec)}")
        return out


    def params(self, table: dict, path: tuple[str, ...]) -> dict[str, ParamDecl]:
        """An action's parameters: ``name = "float"`` or ``name = { type = "float",
        default = 0.5, min = 0, max = 1, unit = "m/s", description = "..." }``."""
        out = {}
        for key, spec in table.items():
            here = path + (key,)
            self.name(key, here, "parameter")
            if isinstance(spec, str):
                out[key] = ParamDecl(key, self.type_name(spec, here))
                continue
            spec = self.table(spec, here)
            self.unknown_keys(spec, ("type", "default", "description") + _RANGE_KEYS, here)
            if "type" not in spec:
                raise self.fail(here, "a parameter needs a type (type = \"float\")")
            type_ = self.type_name(spec["type"], here + ("type",))
            default = spec.get("default")
            if default is not None:
                default = self.value(default, type_, here + ("default",))
            low, high, unit = self.range(spec, type_, here)
            for bound, limit in (("min", low), ("max", high)):
                if default is not None and limit is not None and \
                        (default < limit if bound == "min" else default > limit):
                    raise self.fail(here + ("default",), f"default {default!r} is outside "
                                    f"the range ({bound} = {limit!r})")
            out[key] = ParamDecl(key, type_, default, low, high, unit,
                                 self.string(spec.get("description", ""),
                                             here + ("description",)))
        return out

    def range(self, spec: dict, type_: str, path: tuple[str, ...]
              ) -> tuple[int | float | None, int | float | None, str]:
        """``min``, ``max`` (numbers, min <= max; only for int and float) and ``unit``."""
        bounds: list[int | float | None] = []
        for key in ("min", "max"):
            value = spec.get(key)
            if value is not None:
                if type_ == "bool":
                    raise self.fail(path + (key,), "a bool has no range")
                value = self.value(value, type_, path + (key,))
            bounds.append(value)
        low, high = bounds
        if low is not None and high is not None and low > high:
            raise self.fail(path + ("max",), f"max {high!r} is below min {low!r}")
        unit = self.string(spec.get("unit", ""), path + ("unit",))
        if any(ord(c) < 32 for c in unit):
            raise self.fail(path + ("unit",), "a unit is one line of text")
        return low, high, unit


def _hint(word: str, candidates) -> str:
    return did_you_mean(word, candidates)


def _kind(value) -> str:
    return {bool: "a bool", int: "an integer", float: "a number", str: "a string",
            list: "a list", dict: "a table"}.get(type(value), type(value).__name__)
