"""Short seeded MuJoCo soccer episodes run through the engine (needs the ``soccer`` extra)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

pytest.importorskip("dm_control")

from click.testing import CliRunner  # noqa: E402

from fsc.cli.main import cli  # noqa: E402
from fsc.io.fsc_format import read_fsc  # noqa: E402
from fsc.sim.episode import SoccerEpisode, run_episodes, summary_lines  # noqa: E402
from fsc.trace import read_trace  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
BETTER = REPO / "examples" / "striker_better.fsc"
PAPER = REPO / "examples" / "striker.fsc"


def machine(path):
    return read_fsc(path).machine


def path_length(points) -> float:
    return sum(math.dist((a.x, a.y), (b.x, b.y)) for a, b in zip(points, points[1:], strict=False))


def test_fsc_run_sim_soccer_writes_a_trace_summary_and_picture(tmp_path):
    trace = tmp_path / "trace.jsonl"
    picture = tmp_path / "episode.png"
    result = CliRunner().invoke(cli, [
        "run", str(BETTER), "--sim", "soccer", "--steps", "300", "--seed", "0",
        "--trace", str(trace), "--picture", str(picture)])
    assert result.exit_code == 0, result.output
    assert "episode seed 0: goals 0:0" in result.output
    assert "first ball touch" in result.output
    assert "steps per state: SearchBallState" in result.output
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    assert len(lines) == 300
    assert set(lines[0]) == {"step", "state", "active", "actions", "transition"}
    assert [line["step"] for line in lines] == list(range(300))
    states = {s.id for s in machine(BETTER).states}
    assert {line["state"] for line in lines} <= states
    # It gets beyond searching within 7.5 s, and every state runs its action.
    assert len({line["state"] for line in lines}) >= 3
    records = read_trace(trace)
    assert all(r.actions for r in records)
    assert picture.stat().st_size > 1000 and picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seed_same_episode_other_seed_another():
    design = machine(PAPER)
    a, b, c = (run_episodes(design, seed=s, time_limit=5.0)[0] for s in (4, 4, 5))
    assert a.steps == 200
    assert [r.to_json_dict() for r in a.records] == [r.to_json_dict() for r in b.records]
    assert a.frame.robot_path == b.frame.robot_path
    assert a.frame.ball_path == b.frame.ball_path
    assert a.frame.robot_path != c.frame.robot_path


def test_the_design_drives_the_robot_and_a_do_nothing_robot_stays():
    moved = run_episodes(machine(BETTER), seed=1, time_limit=5.0)[0]
    still = SoccerEpisode(None, seed=1, time_limit=5.0).run()
    assert path_length(moved.frame.robot_path) > 3.0
    assert path_length(still.frame.robot_path) < 0.2
    assert still.records == [] and still.state_steps == {}
    assert sum(moved.state_steps.values()) == moved.steps == 200


def test_the_baseline_opponent_plays_and_the_still_one_does_not():
    baseline = SoccerEpisode(None, seed=2, time_limit=5.0, opponent="baseline").run()
    still = SoccerEpisode(None, seed=2, time_limit=5.0, opponent="still").run()
    assert path_length(baseline.frame.opponent_path) > 3.0
    assert path_length(still.frame.opponent_path) < 0.2


@pytest.mark.parametrize("into, expected", [("away", (1, 0)), ("home", (0, 1))])
def test_a_ball_in_a_goal_counts_for_the_right_side(into, expected):
    episode = SoccerEpisode(machine(PAPER), seed=0, time_limit=2.0)
    arena = episode.task.arena
    goal = arena.away_goal if into == "away" else arena.home_goal
    centre = (goal.upper + goal.lower) / 2.0
    episode.task.ball.set_pose(episode.env.physics, [centre[0], 0.0, 0.5])
    episode.step()
    episode.step()
    assert (episode.goals_for, episode.goals_against) == expected
    line = summary_lines([episode.result()])[0]
    assert f"goals {expected[0]}:{expected[1]}" in line


def test_first_touch_is_measured():
    result = run_episodes(machine(BETTER), seed=0, time_limit=7.5)[0]
    assert result.first_touch is not None and 0.0 < result.first_touch <= 7.5
    assert "never" not in summary_lines([result])[0]


def test_unknown_opponent_is_a_clear_error():
    from fsc.errors import FscError

    with pytest.raises(FscError, match="unknown opponent 'goalie'"):
        SoccerEpisode(None, opponent="goalie")


def test_fsc_run_sim_explain_records_the_conditions_checked(tmp_path):
    trace = tmp_path / "t.jsonl"
    result = CliRunner().invoke(cli, [
        "run", str(PAPER), "--sim", "soccer", "--steps", "40", "--explain", "--trace",
        str(trace)])
    assert result.exit_code == 0, result.output
    first = json.loads(trace.read_text().splitlines()[0])
    assert first["checked"] == [["BallKnownT", False]]  # searching: the ball not in view yet


@pytest.mark.parametrize("extra", [["--inputs", "x.jsonl"], ["--actions", "robot_actions:ACTIONS"]])
def test_fsc_run_sim_refuses_options_of_the_other_modes(extra, tmp_path):
    result = CliRunner().invoke(cli, ["run", str(PAPER), "--sim", "soccer", *extra])
    assert result.exit_code == 2
    assert "--sim drives the design from the simulator" in result.output


def test_fsc_run_sim_many_episodes_numbers_the_outputs(tmp_path):
    trace = tmp_path / "t.jsonl"
    result = CliRunner().invoke(cli, [
        "run", str(PAPER), "--sim", "soccer", "--steps", "20", "--episodes", "2",
        "--seed", "7", "--trace", str(trace)])
    assert result.exit_code == 0, result.output
    assert "episode seed 7:" in result.output and "episode seed 8:" in result.output
    assert "total over 2 episode(s)" in result.output
    assert len(trace.read_text().splitlines()) == 20
    assert len((tmp_path / "t-2.jsonl").read_text().splitlines()) == 20


def test_fsc_run_sim_without_the_soccer_extra_says_how_to_install_it(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "dm_control.locomotion", None)  # as if not installed
    result = CliRunner().invoke(cli, ["run", str(PAPER), "--sim", "soccer", "--steps", "5"])
    assert result.exit_code == 2
    assert "pip install 'fsc-designer[soccer]'" in result.output


def test_fsc_run_sim_refuses_a_design_for_another_platform(tmp_path):
    other = tmp_path / "other.fsc"
    other.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                     '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" '
                     'initial="Idle" name="Other" platform="empty">\n'
                     '  <state id="Idle" x="0" y="0"/>\n</scxml>\n')
    result = CliRunner().invoke(cli, ["run", str(other), "--sim", "soccer", "--steps", "5"])
    assert result.exit_code == 2, result.output
    assert "plays designs for the soccer platform" in result.output
