"""A real git repository set up as docs/diff.md says: textconv, merge driver, attributes."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from designs import BASE

needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")

FSC = f"{sys.executable} -m fsc.cli.main"


def git(repo: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    env = {**os.environ, "HOME": str(repo.parent), "GIT_CONFIG_NOSYSTEM": "1",
           "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
           "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org"}
    done = subprocess.run(["git", *args], cwd=repo, env=env, capture_output=True, text=True,
                          check=False, timeout=120)
    if check and done.returncode != 0:
        raise AssertionError(f"git {' '.join(args)}: {done.stdout}{done.stderr}")
    return done


def make_repo(tmp_path: Path) -> Path:
    """A repository with striker.fsc (BASE) committed on main."""
    repo = tmp_path / "team"
    repo.mkdir()
    git(repo, "init", "-q", "-b", "main")
    git(repo, "config", "diff.fsc.textconv", f"{FSC} diff --textconv")
    git(repo, "config", "merge.fsc.name", "FSC designs")
    git(repo, "config", "merge.fsc.driver", f"{FSC} merge %O %A %B -o %A --path %P")
    (repo / ".gitattributes").write_text("*.fsc diff=fsc merge=fsc\n")
    (repo / "striker.fsc").write_text(BASE)
    git(repo, "add", ".")
    git(repo, "commit", "-q", "-m", "striker")
    return repo
