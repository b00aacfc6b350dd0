"""``fsc eval`` refuses bad input with one clear line before anything is played."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.main import cli

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "examples" / "striker.fsc"


def fsc_eval(tmp_path, *args):
    return CliRunner().invoke(cli, ["eval", *[str(a) for a in args],
                                    "--db", str(tmp_path / "r.sqlite")])


@pytest.mark.parametrize(("args", "message"), [
    (["--seeds", "5-2"], "seed range '5-2' ends before it starts"),
    (["--seeds", "1,x"], "'x' is not a seed or a seed range (such as 0-99)"),
    (["--seeds", "1,1"], "name a seed twice"),
    (["--seeds", "0-3", "--episodes", "10"], "--episodes 10: --seeds 0-3 has only 4"),
    (["--opponent", "goalie"], "goalie: choose one of still, baseline"),
    (["--sim", "chess"], "no simulator named 'chess'"),
])
def test_bad_options_are_one_line_and_exit_2(tmp_path, args, message):
    result = fsc_eval(tmp_path, PAPER, *args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert result.stderr.startswith("fsc eval: error: ")
    assert not (tmp_path / "r.sqlite").exists()


def test_the_same_design_twice_is_refused(tmp_path):
    copy = tmp_path / "moved.fsc"
    copy.write_text(PAPER.read_text().replace('x="369"', 'x="400"'))
    result = fsc_eval(tmp_path, PAPER, copy, "--episodes", "1", "--steps", "5")
    assert result.exit_code == 1
    assert "are the same design (apart from layout)" in result.stderr


def test_a_design_with_errors_is_refused_with_its_diagnostics(tmp_path):
    broken = tmp_path / "broken.fsc"
    broken.write_text(PAPER.read_text().replace('target="KickState"', 'target="Nowhere"'))
    result = fsc_eval(tmp_path, broken, "--episodes", "1")
    assert result.exit_code == 1
    assert f"{broken}:" in result.stderr and "Nowhere" in result.stderr
    assert "Traceback" not in result.output
