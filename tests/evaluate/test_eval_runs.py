"""``fsc eval`` on the soccer simulator: the same table on one process, two processes and a
local two-worker Dask cluster; deterministic seeds; a rerun plays nothing; a run whose worker
is killed resumes where it stopped. Short episodes (120 steps = 3 s of play) keep it quick."""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

pytest.importorskip("dm_control")

from fsc.app.design import open_design  # noqa: E402
from fsc.cli.main import cli  # noqa: E402
from fsc.evaluate.episodes import Job, design_hash, play_job  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "examples" / "striker.fsc"
BETTER = REPO / "examples" / "striker_better.fsc"
ARGS = ["--sim", "soccer", "--seeds", "0-2", "--steps", "120"]
EPISODES = 6  # 2 designs x 3 seeds


def fsc_eval(db: Path, *extra: str):
    result = CliRunner().invoke(cli, ["eval", str(PAPER), str(BETTER), *ARGS, "--db", str(db),
                                      *extra])
    assert result.exit_code == 0, result.output
    return result


def rows(db: Path) -> int:
    with sqlite3.connect(db) as connection:
        return connection.execute("SELECT COUNT(*) FROM episodes").fetchone()[0]


@pytest.fixture(scope="module")
def one_process(tmp_path_factory):
    db = tmp_path_factory.mktemp("eval") / "results.sqlite"
    return db, fsc_eval(db, "--jobs", "1").stdout


def test_the_report_names_both_designs_and_compares_them(one_process):
    _, table = one_process
    assert "3 seeds (0-2) x 1 opponent(s) (still), 120 steps per episode" in table
    assert "Striker" in table and "BetterStriker" in table
    assert "BetterStriker scores" in table and "Striker (95 % CI" in table


def test_two_processes_give_the_same_table(one_process, tmp_path):
    _, table = one_process
    assert fsc_eval(tmp_path / "two.sqlite", "--jobs", "2").stdout == table


def test_a_local_two_worker_dask_cluster_gives_the_same_table(one_process, tmp_path):
    from distributed import LocalCluster

    _, table = one_process
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        result = fsc_eval(tmp_path / "cluster.sqlite", "--cluster", cluster.scheduler_address)
    assert result.stdout == table
    assert rows(tmp_path / "cluster.sqlite") == EPISODES


def test_a_rerun_plays_nothing_and_reports_the_same(one_process):
    db, table = one_process
    result = fsc_eval(db, "--jobs", "1")
    assert f"{EPISODES} episode(s) already in {db}; playing 0" in result.stderr
    assert result.stdout == table


def test_the_same_seed_gives_the_same_outcome():
    opened = open_design(PAPER)
    job = Job(design_hash(opened.machine), 4, "baseline", 120)
    first, second = (play_job(job, opened.machine, opened.profile) for _ in range(2))
    first.seconds = second.seconds = 0.0
    assert first == second


def test_moving_a_state_keeps_the_design_hash_and_changing_a_condition_does_not():
    machine = open_design(PAPER).machine
    before = design_hash(machine)
    machine.move_state("KickState", 10, 10)
    assert design_hash(machine) == before
    machine.set_condition("CloseEnoughT", "robot.ball.distance < 0.2")
    assert design_hash(machine) != before


def _stored(db: Path) -> int:
    """Rows so far (0 while the run has not made its table yet)."""
    try:
        return rows(db)
    except sqlite3.OperationalError:
        return 0


def _workers(pid: int):
    """The pool's worker processes: the forkserver's children."""
    import psutil

    return [worker for child in psutil.Process(pid).children()
            for worker in child.children()]


def test_a_killed_worker_stops_the_run_and_the_rerun_resumes(one_process, tmp_path):
    _, table = one_process
    db = tmp_path / "killed.sqlite"
    command = [sys.executable, "-m", "fsc.cli.main", "eval", str(PAPER), str(BETTER), *ARGS,
               "--db", str(db), "--jobs", "2"]
    run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           env={**os.environ, "MUJOCO_GL": "disable"})
    try:
        deadline = time.monotonic() + 120
        while not (db.exists() and _stored(db) >= 1):
            assert run.poll() is None and time.monotonic() < deadline, run.communicate()
            time.sleep(0.05)
        workers = _workers(run.pid)
        assert workers
        workers[0].kill()
        _, err = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 1
    assert "a worker process died before its episode ended" in err
    assert "Traceback" not in err
    kept = rows(db)
    assert 1 <= kept < EPISODES
    result = fsc_eval(db, "--jobs", "2")
    assert f"{kept} episode(s) already in {db}; playing {EPISODES - kept}" in result.stderr
    assert result.stdout == table
