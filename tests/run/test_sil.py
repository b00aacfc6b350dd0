"""Software in the loop: the generated Python and C++ controllers, each its own process in
lockstep with the soccer simulator, play a seeded episode exactly as the engine does (the
same trace, the same goals), through the one RunSession loop (``planner=``)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fsc.app.design import open_design
from fsc.codegen.backends import BackendError
from fsc.run.sil import GeneratedController, generated_planner
from fsc.run.simulate import play

pytest.importorskip("dm_control")

REPO = Path(__file__).resolve().parents[2]
STRIKER = REPO / "examples" / "behaviour" / "striker.fsc"
"""The striker with time in state and action arguments (SPEC section 8)."""
STEPS = 150  # seed 0: the striker lines up (arguments) from step 116 and kicks
HAS_CPP = shutil.which("g++") is not None and shutil.which("make") is not None
BACKENDS = ["python", pytest.param("cpp", marks=pytest.mark.skipif(
    not HAS_CPP, reason="needs g++ and make"))]


@pytest.fixture(scope="module")
def engine_episode():
    opened = open_design(STRIKER)
    return play("soccer", opened.machine, opened.profile, steps=STEPS, seed=0, file=STRIKER,
                explain=True)[0]


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_generated_controller_plays_the_engines_episode(backend, engine_episode):
    opened = open_design(STRIKER)
    with generated_planner(backend, opened.machine, opened.profile, file=STRIKER) as planner:
        got = play("soccer", opened.machine, opened.profile, steps=STEPS, seed=0,
                   file=STRIKER, explain=True, planner=planner)[0]
        assert isinstance(planner.current, GeneratedController)
    assert len(got.records) == STEPS
    assert got.records == engine_episode.records  # checked and args included
    assert any(r.args for r in got.records)  # the simulator ran actions with arguments
    assert len({r.state for r in got.records}) > 1
    assert (got.goals_for, got.goals_against, got.first_touch) == \
        (engine_episode.goals_for, engine_episode.goals_against, engine_episode.first_touch)
    assert got.frame.robot_path == engine_episode.frame.robot_path  # the same moves


def test_a_controller_that_dies_stops_the_run_with_its_message(tmp_path):
    opened = open_design(STRIKER)
    controller = GeneratedController(
        [sys.executable, "-c", "import sys; sys.stdin.readline(); "
                               "sys.exit('error: step 0: the robot fell over')"],
        tmp_path, robot=object(), fields={}, actions={}, explain=False)
    with pytest.raises(BackendError, match="ended at step 0 .exit 1.: error: step 0: the robot "
                                           "fell over"):
        controller.step()
    controller.close()
    assert opened.machine.name  # the design itself was fine


def test_fsc_run_sim_with_a_generated_back_end_writes_the_engines_trace_and_inputs(tmp_path):
    def run(*args: str) -> list[dict]:
        trace = tmp_path / f"{len(args)}.jsonl"
        done = subprocess.run([sys.executable, "-m", "fsc.cli.main", "run", str(STRIKER),
                               "--sim", "soccer", "--steps", "40", "--seed", "1", "--trace",
                               str(trace), *args], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        return [json.loads(line) for line in trace.read_text().splitlines()]

    engine = run("--record-inputs")
    assert run("--backend", "python", "--record-inputs") == engine
    assert all(len(r["inputs"]) == 14 for r in engine)  # the soccer platform's fields
    assert len({json.dumps(r["inputs"]) for r in engine}) > 1  # the robot moved
