"""The saved test: a SPEC section 7 trace that carries the inputs of every step.

A test file is JSON Lines. Its first line says what it was recorded on::

    {"fsc-test": {"version": 1, "design": "Striker", "sha256": "…", "platform": "soccer",
                  "source": "soccer seed 3"}}

and every further line is one step's trace record with the robot inputs of that step (the
fields that changed since the step before; a field keeps its value, as in INPUTS.jsonl)::

    {"step": 0, "state": "SearchBallState", "active": ["SearchBallState"],
     "actions": ["SearchObject"], "transition": null, "inputs": {"ballknown": false}}

Replaying the inputs must give the same records (:mod:`fsc.regression.replay`). A trace
without the header is accepted when its lines carry ``inputs``; one without inputs cannot be
replayed and is refused with that reason. Tests live by convention next to their design, in a
folder named after it: ``striker.fsc`` -> ``striker.tests/*.jsonl``.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fsc.errors import FscError
from fsc.model import Machine
from fsc.trace import StepRecord, TraceError, flatten_input

FORMAT_VERSION = 1
HEADER_KEY = "fsc-test"
TESTS_SUFFIX = ".tests"
COMPARED = ("state", "active", "actions", "args", "transition")
"""The parts of a step record a replay must reproduce (``args`` when either side has them)."""


class TestFileError(TraceError):
    """A test file that cannot be read (names the file and line)."""

    __test__ = False  # not a pytest test class


@dataclass
class RecordedStep:
    record: dict[str, Any]
    """The step's trace record as written (``step``, ``state``, ... ``checked``)."""
    inputs: dict[str, Any]
    """The robot fields given before this step (flattened dotted names; ``@time`` kept)."""


@dataclass
class RecordedTest:
    __test__ = False  # not a pytest test class

    path: Path
    steps: list[RecordedStep]
    design: str | None = None
    """The name of the design it was recorded on (None: a trace without the header)."""
    sha256: str | None = None
    platform: str | None = None
    source: str | None = None
    has_inputs: bool = True

    @property
    def name(self) -> str:
        return self.path.stem

    def input_lines(self) -> list[dict[str, Any]]:
        return [s.inputs for s in self.steps]


def design_sha256(machine: Machine) -> str:
    """The SHA-256 of the design as the writer writes it (the same for an unsaved design in
    the designer and its file)."""
    from fsc.io.fsc_format import write_fsc

    return hashlib.sha256(write_fsc(machine)).hexdigest()


def folder_of_tests(design: str | Path) -> Path:
    """``striker.fsc`` -> ``striker.tests`` beside it."""
    path = Path(design)
    return path.with_name(path.stem + TESTS_SUFFIX)


def find_tests(design: str | Path) -> list[Path]:
    """The test files of a design by convention (``NAME.tests/*.jsonl``), sorted by name."""
    folder = folder_of_tests(design)
    return sorted(folder.glob("*.jsonl")) if folder.is_dir() else []


def read_test(path: str | Path) -> RecordedTest:
    """Read a test file; TestFileError names the line that is wrong."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
        raise TestFileError(f"{path}: cannot read: {reason or exc}") from None
    test = RecordedTest(path, [])
    has_inputs = True
    for lineno, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except json.JSONDecodeError as exc:
            raise TestFileError(f"{path}:{lineno}:{exc.colno}: not JSON: {exc.msg}") from None
        if not isinstance(data, dict):
            raise TestFileError(f"{path}:{lineno}: expected a JSON object")
        if HEADER_KEY in data:
            _read_header(test, data[HEADER_KEY], path, lineno)
            continue
        try:
            StepRecord.from_json_dict(data)  # the same checks as any trace line
            raw_inputs = data.get("inputs")
            if raw_inputs is None:
                has_inputs = False
                inputs: dict[str, Any] = {}
            elif not isinstance(raw_inputs, dict):
                raise ValueError("'inputs' must be an object of robot field values")
            else:
                time = raw_inputs.get("@time")
                inputs = flatten_input({k: v for k, v in raw_inputs.items() if k != "@time"})
                if time is not None:
                    inputs["@time"] = time
        except ValueError as exc:
            raise TestFileError(f"{path}:{lineno}: {exc}") from None
        record = {k: v for k, v in data.items() if k != "inputs"}
        test.steps.append(RecordedStep(record, inputs))
    test.has_inputs = has_inputs and bool(test.steps)
    return test


def _read_header(test: RecordedTest, header: Any, path: Path, lineno: int) -> None:
    if not isinstance(header, dict) or not isinstance(header.get("version"), int):
        raise TestFileError(f"{path}:{lineno}: '{HEADER_KEY}' must be an object with a "
                            "'version' number")
    if header["version"] > FORMAT_VERSION:
        raise TestFileError(f"{path}:{lineno}: test format version {header['version']} is "
                            f"newer than this fsc reads ({FORMAT_VERSION}): update fsc")
    for key in ("design", "sha256", "platform", "source"):
        value = header.get(key)
        if value is not None and not isinstance(value, str):
            raise TestFileError(f"{path}:{lineno}: '{key}' must be a string")
        setattr(test, key, value)


def saved_test_lines(machine: Machine, records: Sequence[StepRecord],
               inputs: Sequence[Mapping[str, Any]], *, source: str | None = None) -> list[str]:
    """The lines of a test file: the header, then each record with its step's inputs."""
    header = {"version": FORMAT_VERSION, "design": machine.name,
              "sha256": design_sha256(machine), "platform": machine.platform,
              "source": source}
    lines = [json.dumps({HEADER_KEY: header})]
    for i, record in enumerate(records):
        line = record.to_json_dict()
        line.pop("checked", None)  # what was checked is the replay's to say, not to compare
        line["inputs"] = dict(inputs[i]) if i < len(inputs) else {}
        lines.append(json.dumps(line, separators=(", ", ": ")))
    return lines


def write_test(path: str | Path, machine: Machine, records: Sequence[StepRecord],
               inputs: Sequence[Mapping[str, Any]], *, source: str | None = None) -> None:
    """Save a test atomically (the folder must exist)."""
    from fsc.io.atomic import atomic_write

    text = "\n".join(saved_test_lines(machine, records, inputs, source=source)) + "\n"
    atomic_write(path, text.encode("utf-8"))


@dataclass
class InputRecorder:
    """Reads the robot after every step and keeps, per step, the fields that changed: what a
    test needs to replay a run whose inputs came from a simulator or from the user's hands.

    ``fields`` are the dotted names to read (the profile's, or the ones the conditions read).
    """

    fields: Iterable[str]
    lines: list[dict[str, Any]] = field(default_factory=list)
    _last: dict[str, Any] = field(default_factory=dict)

    def capture(self, robot: Any) -> None:
        values = {}
        for name in self.fields:
            level = robot
            try:
                for part in name.split("."):
                    level = getattr(level, part)
            except AttributeError:  # not given yet: the replay leaves it unset too
                continue
            if isinstance(level, bool | int | float):
                values[name] = level
        changed = {k: v for k, v in values.items() if self._last.get(k, _UNSET) != v
                   or type(self._last.get(k)) is not type(v)}
        self._last.update(values)
        self.lines.append(changed)


_UNSET = object()


def recorder_for(machine: Machine, profile: Any) -> InputRecorder:
    """An InputRecorder of the profile's fields (or, without a platform, of the fields the
    design's conditions read)."""
    if profile is not None:
        return InputRecorder(list(profile.fields))
    from fsc.conditions.fields import infer_fields

    return InputRecorder(list(infer_fields(machine)))


class TestRefused(FscError):
    """A test that cannot be replayed on this design (another design, another version, no
    inputs): the message says why."""

    __test__ = False  # not a pytest test class
