"""Recording a saved test the way the Run panel does: a RunSession over recorded inputs."""

from __future__ import annotations

from pathlib import Path

from fsc.app.design import open_design
from fsc.regression import write_test
from fsc.run.session import RunSession
from fsc.run.sources import RecordedSource
from fsc.trace import read_inputs

DATA = Path(__file__).resolve().parents[1] / "data"
LINEBOT = DATA / "linebot.fsc"
LINEBOT_INPUTS = DATA / "linebot.inputs.jsonl"


def record(design: Path, inputs: Path, out: Path) -> Path:
    """Run ``design`` on ``inputs`` and save the run as a test in ``out``."""
    opened = open_design(design)
    lines = read_inputs(inputs)
    session = RunSession(opened.machine, opened.profile, RecordedSource(inputs, lines),
                         file=str(design), explain=False)
    records = session.run()
    out.parent.mkdir(parents=True, exist_ok=True)
    write_test(out, opened.machine, records, lines, source=f"inputs {inputs.name}")
    return out


def copy_design(tmp_path: Path, text: str | None = None) -> Path:
    """The line follower (or ``text``) with its profile, in ``tmp_path``."""
    (tmp_path / "linebot.platform.toml").write_text(
        (DATA / "linebot.platform.toml").read_text())
    design = tmp_path / "linebot.fsc"
    design.write_text(text if text is not None else LINEBOT.read_text())
    return design
