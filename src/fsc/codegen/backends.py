"""Running generated code: ``fsc run --backend python|cpp``.

:func:`run_backend` generates the design for the back end into a working folder (a temporary
one unless given), builds it (``make`` for C++), runs the program on the inputs and returns its
trace lines as dicts, the same lines the engine gives (SPEC section 7).
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from types import ModuleType

from fsc.codegen.build import Build
from fsc.codegen.environment import render_string
from fsc.codegen.generator import GenerateResult, generate
from fsc.codegen.targets import load_target
from fsc.errors import FscError
from fsc.model import Machine

BACKENDS = ("python", "cpp")


class BackendError(FscError):
    """Generating, building or running the generated program failed."""


def run_backend(name: str, machine: Machine, profile, inputs: list[dict], steps: int | None,
                design_path: str | Path | None, explain: bool = False, *,
                workdir: str | Path | None = None, timeout: float = 300,
                extra: list[str] | None = None, stderr_through: bool = False) -> list[dict]:
    """Trace lines of the generated ``name`` program for ``inputs`` (flattened dicts).
    ``extra``: more options for the program (``--link PORT``, ``--record-inputs``);
    ``stderr_through``: its messages go to this process's stderr as they come (a live link
    says where it listens) instead of into the error."""
    if workdir is None:
        with tempfile.TemporaryDirectory(prefix=f"fsc-{name}-") as tmp:
            return run_backend(name, machine, profile, inputs, steps, design_path, explain,
                               workdir=tmp, timeout=timeout, extra=extra,
                               stderr_through=stderr_through)
    workdir = Path(workdir)
    result = build_program(name, machine, profile, design_path, workdir, timeout=timeout)
    inputs_file = workdir / "inputs.jsonl"
    inputs_file.write_text("".join(json.dumps(line) + "\n" for line in inputs), encoding="utf-8")
    return run_program(result, inputs_file, steps, explain, timeout=timeout, extra=extra,
                       stderr_through=stderr_through)


def build_program(name: str, machine: Machine, profile, design_path: str | Path | None,
                  workdir: str | Path, *, timeout: float = 300) -> GenerateResult:
    """Generate the design for back end ``name`` into ``workdir`` and build it (``make`` for
    C++), refusing what ``fsc run`` never runs (raw target code, a profile's own headers)."""
    if name not in BACKENDS:
        raise BackendError(f"unknown back end {name!r}: choose one of {', '.join(BACKENDS)}")
    raw = [t for _, t in machine.all_transitions() if t.lang]
    if raw:
        # running a design must not run code taken from it: raw target code is compiled by
        # `fsc build` when asked, never run behind the user's back
        raise BackendError(f"transition {raw[0].id} holds raw {raw[0].lang} code, which fsc run "
                           "does not run: build it with `fsc build` and run the program "
                           "yourself, or write the condition in the condition language")
    includes = (getattr(profile, "codegen", None) or {}).get("includes") if profile else None
    if name == "cpp" and includes:
        # a profile's own headers are its author's C++, as raw target code is the design's
        raise BackendError(f"platform profile {profile.name!r} includes C++ headers of its own "
                           f"({', '.join(map(str, includes))}), which fsc run does not "
                           "compile: build it with `fsc build` and run the program yourself")
    workdir = Path(workdir)
    result = generate(machine, load_target(name), workdir, design_path=design_path,
                      profile=profile)
    if name == "cpp":
        build = Build("make", workdir, timeout=timeout, design_path=design_path,
                      machine=machine)
        outcome = build.wait()
        if not outcome.ok:
            details = "\n".join(d.format() for d in outcome.diagnostics if d.is_error)
            raise BackendError(f"{outcome.summary()}\n{details or chr(10).join(outcome.output)}")
    return result


def program_command(result: GenerateResult) -> list[str]:
    """How the target says to run the program it generated."""
    view = dict(result.view, python=sys.executable)
    return [render_string(result.target.folder, arg, view) for arg in result.target.run]


def run_program(result: GenerateResult, inputs_file: Path, steps: int | None, explain: bool,
                *, timeout: float = 300, extra: list[str] | None = None,
                stderr_through: bool = False) -> list[dict]:
    command = program_command(result) + ["--inputs", str(inputs_file.resolve())]
    if steps is not None:
        command += ["--steps", str(steps)]
    if explain:
        command.append("--explain")
    command += extra or []
    try:
        done = subprocess.run(command, cwd=result.outdir, stdout=subprocess.PIPE,
                              stderr=None if stderr_through else subprocess.PIPE, text=True,
                              timeout=timeout, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BackendError(f"running {' '.join(command)}: {exc}") from None
    if done.returncode != 0:
        said = done.stderr.strip() if done.stderr is not None else "its message is above"
        raise BackendError(f"the generated program failed (exit {done.returncode}): {said}")
    try:
        return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
    except json.JSONDecodeError as exc:
        raise BackendError(f"the generated program printed a line that is not JSON: {exc}") \
            from None


# ---- generated Python in this process (tests, benchmarks) ------------------------------------

def load_python_controller(result: GenerateResult) -> tuple[type, ModuleType]:
    """The controller class and the actions module of a generated Python target, imported
    under unique module names so that many designs can live in one process."""
    outdir = result.outdir
    runtime = sys.modules.get("fsc_runtime")
    if runtime is None or runtime.__file__ is None or Path(runtime.__file__).read_bytes() != \
            (outdir / "fsc_runtime.py").read_bytes():
        runtime = _load("fsc_runtime", outdir / "fsc_runtime.py")
    unique = f"fsc_generated_{abs(hash(outdir.resolve()))}"
    actions = _load(f"{unique}_actions", outdir / "actions.py")
    module = _load(f"{unique}_controller", outdir / f"{result.program}_controller.py")
    return getattr(module, result.view["machine"]["cls"]), actions


def _load(name: str, path: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise BackendError(f"cannot import {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
