"""``fsc run --backend python|cpp``: the generated programs run on the same inputs as the engine
and print the same trace; errors are clear."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.run import command as run_command
from fsc.codegen.backends import BackendError, run_backend
from fsc.io.fsc_format import read_fsc
from fsc.model import Machine, State, Transition

REPO = Path(__file__).parents[2]
INPUTS = [
    {"ballknown": False},
    {"ballknown": True},
    {"ball": {"distance": 2.0}},
    {"ball.distance": 0.1},
    {},
    {"ballknown": False},
]


NESTED_INPUTS = [  # no platform: every field the conditions read is given on the first line
    {"whistle": False, "restart": False, "stumbled": False, "ballknown": True,
     "ball": {"distance": 1.0}},
    {"ballknown": False}, {"ballknown": True}, {"ball.distance": 0.2}, {"whistle": True},
    {"whistle": False}, {"restart": True},
]


def write_inputs(path: Path, lines: list[dict]) -> Path:
    path.write_text("".join(json.dumps(line) + "\n" for line in lines), encoding="utf-8")
    return path


def run(*args: str):
    return CliRunner().invoke(run_command, list(args), catch_exceptions=False)


@pytest.mark.parametrize(("design", "inputs"), [
    ("examples/striker.fsc", INPUTS), ("examples/striker_better.fsc", INPUTS),
    ("tests/data/nested.fsc", NESTED_INPUTS)])
def test_fsc_run_backends_print_the_engine_trace(design, inputs, tmp_path):
    inputs_file = write_inputs(tmp_path / "inputs.jsonl", inputs)
    args = [str(REPO / design), "--inputs", str(inputs_file), "--steps", "9", "--explain"]
    engine = run(*args)
    assert engine.exit_code == 0, engine.output
    for backend in ("python", "cpp"):
        other = run(*args, "--backend", backend)
        assert other.exit_code == 0, other.output
        assert [json.loads(x) for x in other.stdout.splitlines()] == \
            [json.loads(x) for x in engine.stdout.splitlines()], backend


def test_generated_programs_refuse_unknown_fields_and_bad_types(tmp_path):
    machine = read_fsc(REPO / "examples" / "striker.fsc").machine
    from fsc.platform import load_profile

    profile = load_profile("soccer")
    for backend in ("python", "cpp"):
        with pytest.raises(BackendError, match="no robot field 'balknown'"):
            run_backend(backend, machine, profile, [{"balknown": True}], 1, None,
                        workdir=tmp_path / backend)
        with pytest.raises(BackendError, match="ballknown"):  # same folder: no rebuild
            run_backend(backend, machine, profile, [{"ballknown": 3}], 1, None,
                        workdir=tmp_path / backend)


def test_python_backend_reports_a_failing_condition_with_step_and_transition(tmp_path):
    machine = Machine(name="Div", states=[State("A", transitions=[
        Transition("ModT", "A", "robot.n % robot.d == 0")])])
    with pytest.raises(BackendError, match=r"step 1: state A: transition ModT"):
        run_backend("python", machine, None, [{"n": 4, "d": 2}, {"d": 0}], 2, None,
                    workdir=tmp_path)


def test_unknown_backend():
    with pytest.raises(BackendError, match="unknown back end"):
        run_backend("java", Machine(), None, [], 1, None)


FUNCTIONS_PROFILE = """
name = "withfunctions"
[robot]
x = { type = "float" }
n = { type = "int" }
[functions]
clamp = { params = ["float", "float", "float"], returns = "float", description = "x into [lo, hi]" }
odd = { params = ["int"], returns = "bool" }
[actions]
Work = "do something"
"""


def test_platform_functions_are_declared_stubbed_and_called(tmp_path):
    """The profile's own functions: declared in the actions header, stubs in the user-owned
    actions files; once the user implements them, all back ends agree."""
    import subprocess

    from fsc.codegen import generate
    from fsc.codegen.backends import load_python_controller
    from fsc.engine import Engine
    from fsc.platform.profile import parse_profile

    profile = parse_profile(FUNCTIONS_PROFILE)
    machine = Machine(name="Fn", states=[
        State("A", transitions=[Transition("Up", "B", "clamp(robot.x, 0.0, 1.0) >= 1.0")]),
        State("B", transitions=[Transition("Down", "A", "odd(robot.n) && robot.x < 2")]),
    ])
    inputs = [{"x": 0.5, "n": 1}, {"x": 3.0}, {"x": 1.5}, {"n": 2}, {"n": 3}]
    clamp = (lambda x, lo, hi: max(lo, min(hi, x)))  # noqa: E731

    def odd(n):
        return n % 2 == 1

    expected = [r.to_json_dict() for r in Engine(
        machine, profile=profile, functions={"clamp": clamp, "odd": odd}).run(6, inputs)]

    py = generate(machine, "python", tmp_path / "py", profile=profile)
    stubs = (py.outdir / "actions.py").read_text()
    assert "def clamp(a0, a1, a2):" in stubs and "NotImplementedError" in stubs
    (py.outdir / "actions.py").write_text(
        "def Work(robot):\n    pass\n\n\ndef clamp(x, lo, hi):\n    return max(lo, min(hi, x))\n"
        "\n\ndef odd(n):\n    return n % 2 == 1\n")
    controller_class, actions = load_python_controller(py)
    assert controller_class(actions).run(inputs, 6) == expected

    cpp = generate(machine, "cpp", tmp_path / "cpp", profile=profile)
    header = (cpp.outdir / "actions.hpp").read_text()
    assert "double clamp(double a0, double a1, double a2);" in header
    assert "bool odd(std::int64_t a0);" in header
    (cpp.outdir / "actions.cpp").write_text(
        '#include <algorithm>\n#include "actions.hpp"\nnamespace fn_fsc {\n'
        "namespace actions { void Work(Robot&) {} }\n"
        "double clamp(double x, double lo, double hi) { return std::max(lo, std::min(hi, x)); }\n"
        "bool odd(std::int64_t n) { return n % 2 == 1; }\n}\n")
    assert subprocess.run(["make", "-s"], cwd=cpp.outdir).returncode == 0
    inputs_file = tmp_path / "in.jsonl"
    inputs_file.write_text("".join(json.dumps(line) + "\n" for line in inputs))
    run = subprocess.run([str(cpp.outdir / "fn"), "--inputs", str(inputs_file), "--steps", "6"],
                         capture_output=True, text=True, check=True)
    assert [json.loads(line) for line in run.stdout.splitlines()] == expected


def test_profile_defaults_hold_before_any_input(tmp_path):
    """striker_better reads ball.lastseen, whose soccer default is large: before an input sets
    it, every back end must use that default (the ball counts as lost)."""
    inputs_file = write_inputs(tmp_path / "in.jsonl", [{"ballknown": True}, {}, {}])
    design = str(REPO / "examples" / "striker_better.fsc")
    traces = {}
    for backend in ("engine", "python", "cpp"):
        result = run(design, "--inputs", str(inputs_file), "--backend", backend)
        assert result.exit_code == 0, result.output
        traces[backend] = [json.loads(x) for x in result.stdout.splitlines()]
    assert traces["python"] == traces["engine"] == traces["cpp"]
    assert traces["engine"][1]["transition"] == "ApproachLostT"


def test_fsc_run_never_runs_raw_code_from_a_design(tmp_path):
    machine = Machine(name="Raw", states=[State("A", transitions=[
        Transition("RawT", "A", "system(\"rm -rf /\") == 0", lang="cpp")])])
    for backend in ("cpp", "python"):
        with pytest.raises(BackendError, match="RawT holds raw cpp code, which fsc run does "
                                               "not run"):
            run_backend(backend, machine, None, [{}], 1, None, workdir=tmp_path)
    assert not any(tmp_path.iterdir())  # refused before generating anything
