"""fsc.run: one RunSession steps a design whatever drives it (recorded inputs, the manual
robot, a registered simulator), with the same trace as the engine run on its own."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.app import open_design
from fsc.cli.main import cli
from fsc.engine import Engine
from fsc.run import (
    Episode,
    ManualSource,
    RecordedSource,
    RunBlocked,
    RunSession,
    SimOption,
    Simulator,
    SimulatorError,
    SimulatorSource,
    get_simulator,
    register_simulator,
    simulator_names,
)
from fsc.run.simulate import play
from fsc.run.simulator import unregister_simulator
from fsc.trace import InputRobot, read_inputs

DATA = Path(__file__).resolve().parents[1] / "data"


def opened(name: str):
    design = open_design(DATA / name)
    assert design.ok, design.errors
    return design


def test_recorded_inputs_give_the_engines_own_trace():
    design = opened("flat.fsc")
    inputs = read_inputs(DATA / "flat.inputs.jsonl")
    alone = Engine(design.machine, profile=design.profile).run(inputs=inputs)
    session = RunSession(design.machine, design.profile,
                         RecordedSource(DATA / "flat.inputs.jsonl"), explain=False)
    assert session.run() == alone
    assert session.step().finished  # after the last line nothing is left


def test_recorded_inputs_with_more_steps_hold_the_last_values():
    design = opened("flat.fsc")
    inputs = read_inputs(DATA / "flat.inputs.jsonl")
    source = RecordedSource("flat.inputs.jsonl", inputs, steps=len(inputs) + 3)
    records = RunSession(design.machine, design.profile, source, explain=False).run()
    alone = Engine(design.machine, profile=design.profile).run(steps=len(inputs) + 3,
                                                              inputs=inputs)
    assert records == alone and len(records) == len(inputs) + 3


def test_run_stops_at_a_breakpoint_and_goes_on_from_there():
    design = opened("flat.fsc")
    session = RunSession(design.machine, design.profile, ManualSource())
    session.source.set("ballknown", True)
    session.toggle_breakpoint("Approach")
    records = session.run(steps=10)
    assert [r.transition for r in records] == ["Found"]
    assert session.active_chain == ("Approach",)


def test_a_failing_step_blocks_the_run_with_the_original_error():
    design = opened("flat.fsc")
    bad = RecordedSource("bad.jsonl", [{"ballknown": True}, {"ballknown": "yes"}])
    session = RunSession(design.machine, design.profile, bad)
    with pytest.raises(RunBlocked, match="bad.jsonl:2"):
        session.run()
    assert len(session.records) == 1 and session.error is not None


class CountingEpisode(Episode):
    """Sees the ball from step 2 on; ends after ``steps`` steps."""

    def __init__(self, profile, seed, steps, build_engine, calls) -> None:
        self.seed, self.steps, self.n = seed, steps, 0
        self.robot = InputRobot.for_profile(profile)
        self.engine = build_engine(self.robot, {a: (lambda robot, a=a: calls.append(a))
                                                for a in profile.actions})

    @property
    def done(self) -> bool:
        return self.n >= self.steps

    def step(self):
        self.robot.set("ballknown", self.n >= 2)
        record = self.engine.step_record()
        self.n += 1
        return record

    def result(self):
        return self

    @property
    def records(self):
        return []


class Counting(Simulator):
    name = "counting"
    title = "Counting simulator"
    options = (SimOption("mood", "calm", "how it plays", choices=("calm", "wild")),)
    platforms = ("soccer",)
    default_steps = 4

    def __init__(self) -> None:
        self.calls: list[str] = []
        self.made: list[dict] = []

    def make_episode(self, machine, profile, *, seed, steps, build_engine, options):
        self.made.append(dict(options, seed=seed))
        return CountingEpisode(profile, seed, steps or self.default_steps, build_engine,
                               self.calls)

    def summary(self, results):
        return [f"counted seed {r.seed}: {r.n} steps" for r in results] + ["counted all"]


@pytest.fixture
def counting():
    simulator = Counting()
    register_simulator(simulator)
    yield simulator
    unregister_simulator(simulator.name)


def test_a_registered_simulator_is_offered_and_played(counting):
    assert "counting" in simulator_names() and get_simulator("counting") is counting
    design = opened("flat.fsc")
    results = play("counting", design.machine, design.profile, episodes=2, seed=5,
                   options={"mood": "wild"})
    assert [(r.seed, r.n) for r in results] == [(5, 4), (6, 4)]
    assert counting.made == [{"mood": "wild", "seed": 5}, {"mood": "wild", "seed": 6}]
    assert counting.calls[:2] == ["SearchObject", "TurnHead"]


def test_simulator_options_are_checked(counting):
    with pytest.raises(SimulatorError, match="choose one of calm, wild"):
        SimulatorSource("counting", mood="sleepy")
    with pytest.raises(SimulatorError, match="has no option 'speed'"):
        SimulatorSource("counting", speed="3")
    with pytest.raises(SimulatorError, match="no simulator named 'nope'"):
        get_simulator("nope")


def test_fsc_run_sim_plays_any_registered_simulator(counting, tmp_path):
    result = CliRunner().invoke(cli, ["run", str(DATA / "flat.fsc"), "--sim", "counting",
                                      "--steps", "3", "--episodes", "2",
                                      "--sim-option", "mood=wild"])
    assert result.exit_code == 0, result.output
    assert "counted seed 0: 3 steps" in result.output
    assert "counted seed 1: 3 steps" in result.output and "counted all" in result.output
    bad = CliRunner().invoke(cli, ["run", str(DATA / "flat.fsc"), "--sim", "counting",
                                   "--sim-option", "mood=sleepy"])
    assert bad.exit_code == 2 and "mood=sleepy: choose one of calm, wild" in bad.output
    no_picture = CliRunner().invoke(cli, ["run", str(DATA / "flat.fsc"), "--sim", "counting",
                                          "--picture", str(tmp_path / "p.png")])
    assert no_picture.exit_code == 2 and "draws no pictures" in no_picture.output


def test_a_simulator_refuses_a_design_for_another_platform(counting, tmp_path):
    other = tmp_path / "other.fsc"
    other.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                     '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" '
                     'initial="Idle" name="Other" platform="empty">\n'
                     '  <state id="Idle" x="0" y="0"/>\n</scxml>\n')
    design = open_design(other)
    with pytest.raises(RunBlocked, match="plays designs for the soccer platform") as blocked:
        RunSession(design.machine, design.profile, SimulatorSource("counting"))
    assert isinstance(blocked.value.__cause__, SimulatorError)
