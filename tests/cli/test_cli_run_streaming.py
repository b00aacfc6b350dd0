"""``fsc run`` streams its trace (memory does not grow with --steps) and never writes over a
file the run reads (the design, the inputs, the platform profile, an --actions file)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli import run as run_cli
from fsc.cli.main import cli
from fsc.io.fsc_format import read_fsc_bytes
from fsc.run.session import RunSession
from fsc.run.sources import RecordedSource

DESIGN = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="M"
       platform="p.platform.toml">
  <state id="A" x="0" y="0">
    <transition id="T" event="" cond="robot.go" target="B"/>
  </state>
  <state id="B" x="200" y="0">
    <transition id="U" event="" cond="robot.go" target="A"/>
  </state>
</scxml>
"""
PROFILE = 'name = "p"\n[robot]\ngo = { type = "bool", default = true }\n'


def design(folder: Path) -> Path:
    (folder / "p.platform.toml").write_text(PROFILE, encoding="utf-8")
    path = folder / "m.fsc"
    path.write_text(DESIGN, encoding="utf-8")
    return path


def test_a_streamed_session_keeps_no_records(tmp_path):
    from fsc.platform import load_profile

    path = design(tmp_path)
    machine = read_fsc_bytes(path.read_bytes()).machine
    profile = load_profile("p.platform.toml", design_path=path)
    seen = []
    session = RunSession(machine, profile, RecordedSource("-", [], steps=5000),
                         keep_records=False, on_record=seen.append, explain=False)
    session.run()
    assert session.records == [] and session.steps_made == 5000 and len(seen) == 5000
    assert session.last_record is seen[-1]


def test_the_trace_is_written_as_the_steps_are_made(tmp_path, monkeypatch):
    path = design(tmp_path)
    trace = tmp_path / "t.jsonl"
    kept = []
    real = run_cli.run_engine

    def spy(*args, **kwargs):
        records = real(*args, **kwargs)
        kept.append(len(records))
        return records

    monkeypatch.setattr(run_cli, "run_engine", spy)
    result = CliRunner().invoke(cli, ["run", str(path), "--steps", "3000", "--trace", str(trace)])
    assert result.exit_code == 0, result.output
    lines = trace.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 3000 and json.loads(lines[-1])["step"] == 2999
    assert kept == [0]  # nothing held in memory for the whole run
    assert "3000 steps written" in result.output


@pytest.mark.parametrize("which", ["profile", "actions"])
def test_the_trace_may_not_replace_a_file_the_run_reads(tmp_path, which):
    path = design(tmp_path)
    actions = tmp_path / "acts.py"
    actions.write_text("ACTIONS = {}\n", encoding="utf-8")
    target = tmp_path / "p.platform.toml" if which == "profile" else actions
    before = target.read_bytes()
    args = ["run", str(path), "--steps", "2", "--trace", str(target)]
    if which == "actions":
        args += ["--actions", f"{actions}:ACTIONS"]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2, result.output
    assert "also an input" in result.output
    assert target.read_bytes() == before


def test_an_export_may_not_replace_the_profile(tmp_path):
    path = design(tmp_path)
    profile = tmp_path / "p.platform.toml"
    result = CliRunner().invoke(cli, ["export", str(path), "--to", "dot", str(profile)])
    assert result.exit_code == 2, result.output
    assert profile.read_text(encoding="utf-8") == PROFILE
