"""Two-a-side MuJoCo soccer (``soccer2``): one controller per player, seeded and reproducible
(needs the ``soccer`` extra). Episodes are short: a few seconds of simulated time."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

pytest.importorskip("dm_control")

from click.testing import CliRunner  # noqa: E402

from fsc.app.design import open_design  # noqa: E402
from fsc.cli.main import cli  # noqa: E402
from fsc.engine import Engine  # noqa: E402
from fsc.link.viewer import CONNECTED, RECORD  # noqa: E402
from fsc.regression import recorder_for  # noqa: E402
from fsc.run.simulate import play  # noqa: E402
from fsc.run.simulator import PlayerDesign, SimulatorError, get_simulator  # noqa: E402
from fsc.trace import InputRobot, read_trace  # noqa: E402
from helpers.link import follow_one_run  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
STRIKER = REPO / "examples" / "behaviour" / "striker.fsc"
KEEPER = REPO / "examples" / "behaviour" / "keeper.fsc"
BETTER = REPO / "examples" / "striker_better.fsc"
STEPS = 80  # 2 s: every home controller leaves its first state


def player(path: Path) -> PlayerDesign:
    opened = open_design(path)
    return PlayerDesign(opened.machine, opened.profile, str(path))


def striker():
    opened = open_design(STRIKER)
    return opened.machine, opened.profile


def team_episode(seed: int, *, opponent="baseline", on_step=None, steps=STEPS):
    machine, profile = striker()
    return play("soccer2", machine, profile, seed=seed, steps=steps, explain=True,
                file=str(STRIKER), on_step=on_step,
                options={"teammate": (player(KEEPER),), "opponent": opponent})[0]


def traces(result) -> dict[str, list[dict]]:
    return {key: [r.to_json_dict() for r in p.records] for key, p in result.players.items()}


def test_a_seeded_team_episode_is_the_same_every_time_and_another_seed_differs():
    a, b = team_episode(3), team_episode(3)
    assert a.steps == b.steps == STEPS
    assert (a.goals_for, a.goals_against) == (b.goals_for, b.goals_against)
    assert traces(a) == traces(b)
    assert [(p.x, p.y) for t in a.frame.players for p in t.path] == \
        [(p.x, p.y) for t in b.frame.players for p in t.path]
    other = team_episode(4)
    assert traces(other) != traces(a)


def test_each_player_runs_its_own_design_on_its_own_observation():
    away = (player(BETTER),)  # one design for both away players
    result = team_episode(0, opponent=away)
    assert list(result.players) == ["home1", "home2", "away1", "away2"]
    labels = {key: p.label for key, p in result.players.items()}
    assert labels == {"home1": "Striker2", "home2": "Keeper", "away1": "BetterStriker",
                      "away2": "BetterStriker"}
    striker_states = {s.id for top in striker()[0].states for s in top.walk()}
    keeper_states = {s.id for top in player(KEEPER).machine.states for s in top.walk()}
    for key, states in (("home1", striker_states), ("home2", keeper_states)):
        records = result.players[key].records
        assert len(records) == STEPS
        assert {r.state for r in records} <= states
        assert all(r.checked is not None for r in records)  # explain mode for every player
    assert result.records == result.players["home1"].records
    # the two away players see the pitch from different places: their traces part
    assert [r.state for r in result.players["away1"].records] != \
        [r.state for r in result.players["away2"].records]


def test_each_players_trace_is_what_its_design_does_on_the_inputs_it_saw():
    seen: dict[str, list[dict]] = {}
    recorders = {}

    def on_step(episode):
        for p in episode.players:
            if p.design is None:
                continue
            if p.key not in recorders:
                recorders[p.key] = recorder_for(p.design.machine, p.design.profile)
            recorders[p.key].capture(p.robot)  # the fields its conditions read this step

    result = team_episode(1, opponent=(player(BETTER), player(STRIKER)), on_step=on_step)
    designs = {"home1": player(STRIKER), "home2": player(KEEPER), "away1": player(BETTER),
               "away2": player(STRIKER)}
    for key, design in designs.items():
        seen[key] = recorders[key].lines
        assert len(seen[key]) == STEPS
        engine = Engine(design.machine, profile=design.profile, explain=True,
                        robot=InputRobot.for_profile(design.profile))
        replayed = engine.run(inputs=seen[key])
        assert [r.to_json_dict() for r in replayed] == \
            [r.to_json_dict() for r in result.players[key].records], key


def test_fsc_run_writes_one_trace_per_controller_and_a_picture_of_every_player(tmp_path):
    out = tmp_path / "traces"
    picture = tmp_path / "team.png"
    result = CliRunner().invoke(cli, [
        "run", str(STRIKER), "--sim", "soccer2", "--steps", "40", "--seed", "2",
        "--sim-option", f"teammate={KEEPER}", "--sim-option", "opponent=still",
        "--trace-dir", str(out), "--trace", str(tmp_path / "main.jsonl"),
        "--picture", str(picture)])
    assert result.exit_code == 0, result.output
    assert "episode seed 2: goals 0:0" in result.output
    assert "\n  home1 Striker2: " in result.output  # its steps per state
    assert "\n  home2 Keeper: " in result.output
    assert sorted(p.name for p in out.iterdir()) == ["home1.jsonl", "home2.jsonl"]
    home1 = (out / "home1.jsonl").read_text()
    assert home1 == (tmp_path / "main.jsonl").read_text()  # --trace is FILE's player
    keeper = [json.loads(line) for line in (out / "home2.jsonl").read_text().splitlines()]
    assert [line["step"] for line in keeper] == list(range(40))
    keeper_states = {s.id for top in player(KEEPER).machine.states for s in top.walk()}
    assert {line["state"] for line in keeper} <= keeper_states
    assert read_trace(out / "home1.jsonl")[0].state in {s.id for s in striker()[0].states}
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_options_say_clearly_what_they_take(tmp_path):
    runner = CliRunner()
    three = ",".join([str(BETTER)] * 3)
    result = runner.invoke(cli, ["run", str(STRIKER), "--sim", "soccer2", "--steps", "5",
                                 "--sim-option", f"opponent={three}"])
    assert result.exit_code == 2
    assert "opponent: 3 designs for 2 players" in result.output
    result = runner.invoke(cli, ["run", str(STRIKER), "--sim", "soccer", "--steps", "5",
                                 "--trace-dir", str(tmp_path / "t")])
    assert result.exit_code == 2
    assert "--trace-dir: the soccer simulator plays one design: use --trace" in result.output
    broken = tmp_path / "broken.fsc"
    broken.write_text(STRIKER.read_text().replace('cond="', 'cond="robot.nosuch && ', 1))
    result = runner.invoke(cli, ["run", str(STRIKER), "--sim", "soccer2", "--steps", "5",
                                 "--sim-option", f"teammate={broken}"])
    assert result.exit_code == 1
    assert f"{broken}:" in result.output and "nosuch" in result.output
    assert "Traceback" not in result.output
    with pytest.raises(SimulatorError, match="opened by the front end"):
        machine, profile = striker()
        play("soccer2", machine, profile, steps=5, options={"opponent": str(BETTER)})


def test_soccer2_is_in_the_registry_with_its_players():
    sim = get_simulator("soccer2")
    assert sim.players == ("home1", "home2", "away1", "away2")
    assert sim.draws == "pitch"
    assert sim.option_values({"opponent": "a.fsc,b.fsc"})["opponent"] == "a.fsc,b.fsc"
    assert sim.option_values({})["teammate"] == "same"
    with pytest.raises(SimulatorError, match="plays one design"):
        get_simulator("soccer").player_traces(None)


def test_with_link_every_controller_publishes_on_its_own_port(tmp_path):
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    out = tmp_path / "traces"
    run = subprocess.Popen(
        [sys.executable, "-m", "fsc.cli.main", "run", str(STRIKER), "--sim", "soccer2",
         "--steps", "30", "--sim-option", f"teammate={KEEPER}", "--link", str(port),
         "--link-wait", "1", "--trace-dir", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1", "MUJOCO_GL": "disable"})
    with ThreadPoolExecutor(2) as pool:  # one viewer per controller, at once
        home1, home2 = pool.map(lambda p: follow_one_run(p, 240), (port, port + 1))
    _, err = run.communicate(timeout=240)
    assert run.returncode == 0, err
    assert f"home2 publishing on 127.0.0.1:{port + 1}" in err
    for events, key, machine in ((home1, "home1", "Striker2"), (home2, "home2", "Keeper")):
        assert events[0].kind == CONNECTED and events[0].data["machine"] == machine
        got = [{k: v for k, v in e.data.items() if k != "@time"}
               for e in events if e.kind == RECORD]
        written = [json.loads(line) for line in (out / f"{key}.jsonl").read_text().splitlines()]
        assert got == written, key


def test_recorded_inputs_of_every_player_replay_to_its_trace(tmp_path):
    out = tmp_path / "traces"
    result = CliRunner().invoke(cli, [
        "run", str(STRIKER), "--sim", "soccer2", "--steps", "30", "--seed", "5",
        "--sim-option", f"teammate={KEEPER}", "--sim-option", f"opponent={BETTER}",
        "--record-inputs", "--trace-dir", str(out)])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == [
        "away1.jsonl", "away2.jsonl", "home1.jsonl", "home2.jsonl"]
    for key, path in (("home1", STRIKER), ("home2", KEEPER), ("away2", BETTER)):
        lines = [json.loads(line) for line in (out / f"{key}.jsonl").read_text().splitlines()]
        assert all("inputs" in line for line in lines), key
        design = player(path)
        engine = Engine(design.machine, profile=design.profile,
                        robot=InputRobot.for_profile(design.profile))
        replayed = engine.run(inputs=[line["inputs"] for line in lines])
        assert [r.to_json_dict() for r in replayed] == \
            [{k: v for k, v in line.items() if k != "inputs"} for line in lines], key


def test_home_and_away_spell_the_same_run_as_file_and_sim_options(tmp_path):
    runner = CliRunner()
    short = tmp_path / "short"
    long = tmp_path / "long"
    result = runner.invoke(cli, ["run", "--home", f"{STRIKER},{KEEPER}", "--away", str(BETTER),
                                 "--steps", "20", "--seed", "6", "--trace-dir", str(short)])
    assert result.exit_code == 0, result.output
    assert "\n  away2 BetterStriker: " in result.output
    result = runner.invoke(cli, ["run", str(STRIKER), "--sim", "soccer2", "--sim-option",
                                 f"teammate={KEEPER}", "--sim-option", f"opponent={BETTER}",
                                 "--steps", "20", "--seed", "6", "--trace-dir", str(long)])
    assert result.exit_code == 0, result.output
    names = ["away1.jsonl", "away2.jsonl", "home1.jsonl", "home2.jsonl"]
    assert sorted(p.name for p in short.iterdir()) == names
    for name in names:
        assert (short / name).read_bytes() == (long / name).read_bytes(), name
    refusals = [
        (["run", str(STRIKER), "--home", str(KEEPER)], "either as FILE or with --home"),
        (["run", "--home", f"{STRIKER},{KEEPER},{BETTER}"], "one or two design files"),
        (["run", "--home", str(STRIKER), "--sim", "soccer"], "--home plays --sim soccer2"),
        (["run", str(STRIKER), "--away", "baseline"], "--away goes with --home"),
        (["run", "--home", f"{STRIKER},{KEEPER}", "--sim-option", "teammate=still"],
         "--home names the teammate"),
        (["run"], "Missing argument 'FILE' (or --home A.fsc,B.fsc)"),
    ]
    for args, message in refusals:
        result = runner.invoke(cli, args)
        assert result.exit_code == 2, (args, result.output)
        assert message in result.output, (args, result.output)
