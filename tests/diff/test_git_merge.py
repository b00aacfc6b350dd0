"""``fsc merge`` as git's merge driver in a real repository: a clean merge is written, a
conflicting or invalid one is refused and the work tree keeps a valid design."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from designs import edit
from gitrepo import git, make_repo, needs_git

pytestmark = needs_git


@pytest.fixture
def repo(tmp_path):
    return make_repo(tmp_path)


def _branches(repo: Path, ours: str, theirs: str) -> None:
    git(repo, "checkout", "-q", "-b", "theirs")
    (repo / "striker.fsc").write_text(theirs)
    git(repo, "commit", "-q", "-am", "theirs")
    git(repo, "checkout", "-q", "main")
    (repo / "striker.fsc").write_text(ours)
    git(repo, "commit", "-q", "-am", "ours")


def test_merge_of_changes_to_different_states_is_clean_and_valid(repo):
    ours = edit('<action id="Kick"/>', '<action id="Kick"/>\n    <action id="Wait"/>')
    theirs = edit("robot.ball.distance &lt; threshold", "robot.ball.distance &lt; 0.5")
    _branches(repo, ours, theirs)
    done = git(repo, "merge", "-q", "theirs", "-m", "merge", check=False)
    assert done.returncode == 0, done.stderr
    merged = (repo / "striker.fsc").read_text()
    assert '<action id="Wait"/>' in merged and "robot.ball.distance &lt; 0.5" in merged
    check = subprocess.run([sys.executable, "-m", "fsc.cli.main", "check",
                            str(repo / "striker.fsc")], capture_output=True, text=True)
    assert check.returncode == 0, check.stderr


def test_a_merge_clean_as_text_but_invalid_as_a_design_is_refused(repo):
    # ours removes Kick (and the transition into it); theirs adds another transition into
    # Kick elsewhere: the lines merge, the design would have a transition into nothing
    ours = edit("""  <state id="Kick" x="500" y="100">
    <transition id="DoneT" event="" cond="!robot.ballknown" target="Search"/>
    <action id="Kick"/>
  </state>
""", "")
    ours = edit('    <transition id="CloseT" event="" cond="robot.ball.distance &lt; threshold" '
                'target="Kick"/>\n', "", ours)
    theirs = edit('<transition id="SeenT" event="" cond="robot.ballknown" target="GoTo"/>',
                  '<transition id="SeenT" event="" cond="robot.ballknown" target="GoTo"/>\n'
                  '    <transition id="ShootT" event="" cond="robot.ball.distance &lt; 0.1" '
                  'target="Kick"/>')
    _branches(repo, ours, theirs)
    done = git(repo, "merge", "theirs", "-m", "merge", check=False)
    assert done.returncode != 0
    assert "the merged design would not pass fsc check; nothing written" in done.stdout + \
        done.stderr
    assert "ShootT" in done.stdout + done.stderr
    # the work tree keeps our valid design, not a broken one
    assert (repo / "striker.fsc").read_text() == ours


def test_a_conflicting_merge_is_refused_and_says_what_each_side_changed(repo):
    ours = edit("robot.ball.distance &lt; threshold", "robot.ball.distance &lt; 0.4")
    theirs = edit("robot.ball.distance &lt; threshold", "robot.ball.distance &lt; 0.6")
    _branches(repo, ours, theirs)
    done = git(repo, "merge", "theirs", "-m", "merge", check=False)
    text = done.stdout + done.stderr
    assert done.returncode != 0
    assert "both sides changed the same part" in text
    assert "transition CloseT: condition robot.ball.distance < threshold -> " \
           "robot.ball.distance < 0.6" in text
    assert "<<<<<<<" not in (repo / "striker.fsc").read_text()
