"""Software in the loop: the generated controller, as its own process, plays a simulator.

``fsc run DESIGN --sim soccer --backend cpp|python`` generates and builds the design once
(:func:`generated_planner`), then each episode starts the program and steps it in lockstep
with the simulated world: per step one inputs line in (the robot's field values, as the
episode filled them) and one SPEC section 7 record out, over a pipe, flushed per line. The
simulator then executes the actions the record names, with their arguments (SPEC 8.2), on
its own robot: the very commands the engine's bound actions give. So the episode runs the code
a team ships, not a stand-in, through the same :class:`~fsc.run.session.RunSession` loop and
:class:`~fsc.run.simulator.Simulator` interface as the engine (the ``planner=`` hook): there
is no second stepping loop.

The one difference from the engine: an action runs after the program's step instead of inside
it, so an action that writes a robot field a condition of the same step reads would be seen a
step later (the soccer actions only command the motors).
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from fsc.codegen.backends import BACKENDS, BackendError, build_program, program_command
from fsc.trace import TIME_KEY, StepRecord

STEP_TIMEOUT = 30.0
"""Seconds a program may take for one step before the run stops (a program that hangs)."""


class GeneratedController:
    """One run of the generated program, with the planner protocol of
    :class:`fsc.run.session.RunSession` (``step``, ``last_record``, ``active_state``,
    ``active_chain``, ``steps_done``, ``robot``)."""

    def __init__(self, command: list[str], cwd: Path, *, robot, fields: Mapping[str, str],
                 actions: Mapping[str, Callable] | None, explain: bool) -> None:
        self.robot = robot
        self.actions = actions or {}
        self.fields = dict(fields)
        self.last_record: StepRecord | None = None
        self.steps_done = 0
        self.timed = None  # the program keeps its own clock: RecordedSource gives no time
        args = [*command, "--flush"] + (["--explain"] if explain else [])
        self._process = subprocess.Popen(args, cwd=cwd, stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                         bufsize=0)
        assert self._process.stdout is not None and self._process.stdin is not None
        self._out = self._process.stdout.fileno()
        self._in = self._process.stdin
        self._pending = bytearray()
        self._initial: tuple[str, tuple[str, ...]] | None = None

    # ---- the planner protocol -----------------------------------------------------------

    @property
    def active_state(self) -> str:
        record = self.last_record
        return record.state if record is not None else ""

    @property
    def active_chain(self) -> tuple[str, ...]:
        record = self.last_record
        return record.active if record is not None else ()

    def step(self, now: float | None = None) -> str | None:
        """One step of the program on the robot's values now; the simulator's actions named
        by its record are run with their arguments. Returns the transition taken."""
        line = self._inputs()
        if now is not None:
            line[TIME_KEY] = now
        try:
            self._in.write((json.dumps(line) + "\n").encode("utf-8"))
            self._in.flush()
        except OSError:
            self._failed("stopped reading its inputs")
        text = self._read_line()
        try:
            record = StepRecord.from_json_dict(json.loads(text))
        except ValueError as exc:
            raise BackendError(f"the generated controller printed a bad record: {exc}") \
                from None
        for index, action in enumerate(record.actions):
            run = self.actions.get(action)
            if run is not None:
                run(self.robot, **(record.args[index] if record.args else {}))
        self.last_record = record
        self.steps_done += 1
        return record.transition

    def step_record(self, now: float | None = None) -> StepRecord:
        self.step(now)
        assert self.last_record is not None
        return self.last_record

    def resume(self, state_id: str, step: int = 0) -> None:
        raise BackendError("a generated controller cannot be put in another state: reset the "
                           "run to start it again")

    def close(self) -> None:
        if self._process.poll() is None:
            try:
                self._in.close()
            except OSError:
                pass
            try:
                self._process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        for stream in (self._process.stdout, self._process.stderr):
            if stream is not None:
                stream.close()

    # ---- the pipe ------------------------------------------------------------------------

    def _inputs(self) -> dict[str, Any]:
        """The robot's field values as an inputs line, each of its declared type."""
        line: dict[str, Any] = {}
        for name, kind in self.fields.items():
            value: Any = self.robot
            try:
                for part in name.split("."):
                    value = getattr(value, part)
            except AttributeError:
                continue  # no value yet: the program keeps its own
            line[name] = bool(value) if kind == "bool" else int(value) if kind == "int" \
                else float(value)
        return line

    def _read_line(self) -> bytes:
        while (end := self._pending.find(b"\n")) < 0:
            ready, _, _ = select.select([self._out], [], [], STEP_TIMEOUT)
            if not ready:
                self._process.kill()
                self._failed(f"gave no record within {STEP_TIMEOUT:g} s")
            chunk = os.read(self._out, 1 << 16)
            if not chunk:
                self._failed("ended")
            self._pending += chunk
        line = bytes(self._pending[:end])
        del self._pending[:end + 1]
        return line

    def _failed(self, what: str) -> None:
        self._process.wait()
        said = self._process.stderr.read().decode("utf-8", "replace").strip() \
            if self._process.stderr is not None else ""
        raise BackendError(f"the generated controller {what} at step {self.steps_done} "
                           f"(exit {self._process.returncode}){': ' + said if said else ''}")


class GeneratedPlanner:
    """A ``planner=`` for :class:`fsc.run.session.RunSession` (and so for
    :func:`fsc.run.simulate.play`): the design generated for back end ``backend`` and built
    once into ``workdir``; each call starts the program for a new run (an episode). Close it
    when done: it ends the program still running."""

    def __init__(self, backend: str, machine, profile, *, file: str | Path | None,
                 workdir: str | Path) -> None:
        from fsc.conditions.fields import infer_fields

        self.backend = backend
        self.result = build_program(backend, machine, profile, file, workdir)
        self.command = [sys.executable if arg == "python" else arg
                        for arg in program_command(self.result)]
        self.fields = ({name: f.type for name, f in profile.fields.items()}
                       if profile is not None else dict(infer_fields(machine)))
        self.current: GeneratedController | None = None

    def __call__(self, machine, *, profile=None, actions=None, robot=None, explain=False,
                 on_error="raise", file=None) -> GeneratedController:
        self.close()  # one program per run: the last one's episode is over
        self.current = GeneratedController(self.command, self.result.outdir, robot=robot,
                                           fields=self.fields, actions=actions,
                                           explain=explain)
        return self.current

    def close(self) -> None:
        if self.current is not None:
            self.current.close()
            self.current = None


@contextlib.contextmanager
def generated_planner(backend: str, machine, profile, *,
                      file: str | Path | None) -> Iterator[GeneratedPlanner]:
    """``with generated_planner("cpp", machine, profile, file=...) as planner:``: the design
    generated and built into a temporary folder, removed with the programs at the end."""
    if backend not in BACKENDS:
        raise BackendError(f"unknown back end {backend!r}: choose one of {', '.join(BACKENDS)}")
    with tempfile.TemporaryDirectory(prefix=f"fsc-sil-{backend}-") as tmp:
        planner = GeneratedPlanner(backend, machine, profile, file=file, workdir=tmp)
        try:
            yield planner
        finally:
            planner.close()
