"""Push-button build: run the platform's build command and map compiler errors to the design.

:class:`Build` is the designer's API: iterate it (or :meth:`Build.lines`) to get output lines as
they come, :meth:`Build.cancel` from any thread, :meth:`Build.wait` for the final
:class:`BuildResult` with the mapped diagnostics. A timeout ends a build that hangs.

Generated C++ carries ``#line N "FILE.fsc"`` before every condition and action call, so gcc and
clang already name the ``.fsc`` line; :func:`map_compiler_output` adds the transition or state
id and turns each message into a :class:`~fsc.diagnostics.Diagnostic`. Linker errors about a
missing action implementation are mapped to the states that use the action.
"""

from __future__ import annotations

import os
import queue
import re
import signal
import subprocess
import threading
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from fsc.diagnostics import Diagnostic, Severity
from fsc.model import Machine

COMPILER_LINE = re.compile(
    r"^(?P<file>[^:\s][^:]*):(?P<line>\d+):(?:(?P<col>\d+):)?\s*"
    r"(?P<sev>fatal error|error|warning|note):\s*(?P<msg>.*)$")
UNDEFINED_ACTION = re.compile(r"undefined reference to [`'](?:[\w:]*::)?actions::(\w+)\(")

_SEVERITY = {"fatal error": Severity.ERROR, "error": Severity.ERROR,
             "warning": Severity.WARNING, "note": Severity.NOTE}


@dataclass
class BuildResult:
    status: str
    """``ok``, ``failed`` (non-zero exit), ``timeout``, ``cancelled`` or ``error`` (the command
    could not start)."""
    returncode: int | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    output: list[str] = field(default_factory=list)
    seconds: float = 0.0
    command: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def summary(self) -> str:
        errors = sum(d.is_error for d in self.diagnostics)
        what = {"ok": "build succeeded", "failed": f"build failed (exit {self.returncode})",
                "timeout": "build timed out", "cancelled": "build cancelled",
                "error": "build could not start"}[self.status]
        tail = f", {errors} error(s) in the design" if errors else ""
        return f"{what} in {self.seconds:.1f} s{tail}"


class Build:
    """One run of a build command in a folder; see the module docstring."""

    def __init__(self, command: str | list[str], cwd: str | Path, *, timeout: float | None = 600,
                 design_path: str | Path | None = None, machine: Machine | None = None,
                 env: dict[str, str] | None = None, generated: str | Path | None = None
                 ) -> None:
        """``generated``: the output folder, when the build runs elsewhere (the profile's
        build folder): ``#line`` paths are relative to it."""
        self.command = command
        self.cwd = Path(cwd)
        self.generated = Path(generated) if generated is not None else None
        self.timeout = timeout
        self.design_path = Path(design_path) if design_path is not None else None
        self.machine = machine
        self.env = env
        self.result: BuildResult | None = None
        self._process: subprocess.Popen | None = None
        self._queue: queue.Queue[str | None] = queue.Queue()
        self._output: list[str] = []
        self._cancelled = threading.Event()
        self._timed_out = False
        self._started = 0.0
        self._lock = threading.Lock()
        self._done = False

    # ---- running ---------------------------------------------------------------------------

    def start(self) -> Build:
        with self._lock:
            if self._process is not None or self.result is not None:
                return self
            if self._cancelled.is_set():  # cancelled before it started (Ctrl-C): never start
                self.result = BuildResult("cancelled", None, [], [], 0.0, self._command_text())
                self._queue.put(None)
                return self
            self._started = time.monotonic()
            try:
                self._process = subprocess.Popen(
                    self.command, shell=isinstance(self.command, str), cwd=self.cwd,
                    stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                    text=True, encoding="utf-8", errors="replace", bufsize=1,
                    start_new_session=True,  # its own process group: cancel ends make's children
                    env={**os.environ, **self.env} if self.env else None)
            except OSError as exc:
                self._output.append(f"cannot run {self._command_text()}: {exc}")
                self.result = BuildResult("error", None, [], list(self._output), 0.0,
                                          self._command_text())
                self._queue.put(self._output[-1])
                self._queue.put(None)
                return self
            threading.Thread(target=self._read, daemon=True).start()
        return self

    def _read(self) -> None:
        assert self._process is not None and self._process.stdout is not None
        for line in self._process.stdout:
            self._queue.put(line.rstrip("\n"))
        self._queue.put(None)

    def lines(self) -> Iterator[str]:
        """Output lines (stdout and stderr merged) as the command prints them."""
        self.start()
        if self._done:  # iterated to the end before: nothing more will come
            return
        drain_until = None  # once stopped: how long the reader may still drain the pipe
        while True:
            now = time.monotonic()
            if drain_until is None and self.result is None and (
                    self._cancelled.is_set() or (self.timeout is not None
                                                 and now >= self._started + self.timeout)):
                self._timed_out = not self._cancelled.is_set()
                self._kill()
                drain_until = now + 5.0  # a child that escaped the group may hold the pipe
            if drain_until is not None and now >= drain_until:
                break
            try:
                line = self._queue.get(timeout=0.1)
            except queue.Empty:
                continue
            if line is None:
                break
            self._output.append(line)
            yield line
        self._finish()

    __iter__ = lines

    def wait(self) -> BuildResult:
        """Run to the end (if not iterated already) and return the result."""
        for _ in self.lines():
            pass
        assert self.result is not None
        return self.result

    def cancel(self) -> None:
        """Stop the build (safe from another thread); the result says ``cancelled``."""
        self._cancelled.set()
        self._kill()

    def _kill(self) -> None:
        process = self._process
        if process is not None and process.poll() is None:
            try:
                os.killpg(process.pid, signal.SIGTERM)
            except (ProcessLookupError, PermissionError):
                pass

    def _finish(self) -> None:
        self._done = True
        if self.result is not None:
            return
        assert self._process is not None
        try:
            returncode = self._process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(self._process.pid, signal.SIGKILL)
            returncode = self._process.wait()
        if self._cancelled.is_set():
            status = "cancelled"
        elif self._timed_out:
            status = "timeout"
            self._output.append(f"timed out after {self.timeout:g} s")
        else:
            status = "ok" if returncode == 0 else "failed"
        diagnostics = map_compiler_output(self._output, cwd=self.cwd,
                                          design_path=self.design_path, machine=self.machine,
                                          generated=self.generated)
        self.result = BuildResult(status, returncode, diagnostics, list(self._output),
                                  time.monotonic() - self._started, self._command_text())

    def _command_text(self) -> str:
        return self.command if isinstance(self.command, str) else " ".join(self.command)


# ---- mapping compiler output back to the design ----------------------------------------------

def _element_lines(machine: Machine | None) -> list[tuple[int, int, str, str]]:
    """(line, rank, kind, id) for every element with a source line; transitions rank before
    the state holding them when they share a line."""
    if machine is None:
        return []
    rows = []
    for state in machine.all_states():
        if state.source is not None:
            rows.append((state.source.line, 2, "state", state.id))
        for action in state.actions:
            if action.source is not None:
                rows.append((action.source.line, 1, "state", state.id))
        for t in state.transitions:
            if t.source is not None:
                rows.append((t.source.line, 0, "transition", t.id))
                for line, _ in t.source.attributes.values():
                    rows.append((line, 0, "transition", t.id))
    return sorted(set(rows))


def element_at(machine: Machine | None, line: int) -> tuple[str, str] | None:
    """(kind, id) of the element a ``.fsc`` line belongs to: the last one starting there or
    before."""
    best = None
    for row_line, _rank, kind, ident in _element_lines(machine):
        if row_line > line:
            break
        if best is None or row_line > best[0]:
            best = (row_line, kind, ident)
    return (best[1], best[2]) if best else None


def map_compiler_output(lines: Iterable[str], *, cwd: str | Path,
                        design_path: str | Path | None = None, machine: Machine | None = None,
                        generated: str | Path | None = None) -> list[Diagnostic]:
    """gcc/clang diagnostics as Diagnostics; those in the design name the element concerned.
    Relative file names are looked up in ``cwd``, then in ``generated``."""
    cwd = Path(cwd)
    bases = [cwd] + ([Path(generated)] if generated is not None else [])
    design = Path(design_path).resolve() if design_path is not None else None
    out: list[Diagnostic] = []
    for line in lines:
        match = COMPILER_LINE.match(line)
        if match is None:
            undefined = UNDEFINED_ACTION.search(line)
            if undefined:
                out.extend(_missing_action(undefined.group(1), design, machine))
            continue
        file = match["file"]
        candidates = [(base / file).resolve() for base in bases]
        path = next((c for c in candidates if c == design or c.exists()), candidates[0])
        severity = _SEVERITY[match["sev"]]
        column = int(match["col"]) if match["col"] else None
        number = int(match["line"])
        if design is not None and path == design:
            found = element_at(machine, number)
            message = match["msg"]
            element = None
            if found is not None:
                kind, element = found
                message = f"in {kind} {element}: {message}"
            out.append(Diagnostic(severity, message, str(design_path), number, column,
                                  element, "compiler"))
        else:
            out.append(Diagnostic(severity, match["msg"], str(path), number, column, None,
                                  "compiler"))
    return out


def _missing_action(action: str, design: Path | None, machine: Machine | None
                    ) -> list[Diagnostic]:
    message = (f"action {action} has no implementation: add it to actions.cpp (fsc created "
               "that file once and leaves it to you)")
    users = []
    if machine is not None:
        for state in machine.all_states():
            for a in state.actions:
                if a.id == action:
                    line = a.source.line if a.source is not None else None
                    users.append(Diagnostic(Severity.ERROR, f"in state {state.id}: {message}",
                                            str(design) if design else None, line, None,
                                            state.id, "missing-action"))
    return users or [Diagnostic(Severity.ERROR, message, code="missing-action")]
