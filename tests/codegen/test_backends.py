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
