"""``fsc diff`` wired into a real git repository (textconv and external diff), as docs/diff.md
says."""

from __future__ import annotations

import pytest
from designs import BASE, edit
from gitrepo import FSC, git, make_repo, needs_git

pytestmark = needs_git


@pytest.fixture
def repo(tmp_path):
    return make_repo(tmp_path)


def test_git_diff_shows_behaviour_lines_through_textconv(repo):
    (repo / "striker.fsc").write_text(edit("robot.ball.distance &lt; threshold",
                                           "robot.ball.distance &lt; 0.5"))
    out = git(repo, "diff").stdout
    assert "-  2. CloseT -> Kick when robot.ball.distance < threshold" in out
    assert "+  2. CloseT -> Kick when robot.ball.distance < 0.5" in out
    assert "<transition" not in out


def test_git_diff_with_fsc_diff_as_the_external_driver(repo):
    git(repo, "config", "diff.fsc.command", f"{FSC} diff")
    (repo / "striker.fsc").write_text(BASE.replace('"GoTo"', '"Approach"'))
    done = git(repo, "diff")
    assert done.stdout.splitlines() == ["diff --fsc a/striker.fsc b/striker.fsc",
                                        "state GoTo renamed to Approach"]
