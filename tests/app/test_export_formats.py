"""fsc export reads its formats from one table: a new format is one row there."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from fsc.app.export import EXPORT_FORMATS, ExportFormat, format_of
from fsc.cli.main import cli

FLAT = Path(__file__).resolve().parents[1] / "data" / "flat.fsc"


def test_the_suffix_names_the_format():
    assert [format_of(f"x{s}") for s in (".scxml", ".GV", ".mmd", ".png", ".txt")] == [
        "scxml", "dot", "mermaid", "png", None]


def test_a_new_format_is_one_row(tmp_path, monkeypatch):
    def outline(opened, scale):
        return "\n".join(s.id for s in opened.machine.all_states()).encode() + b"\n"

    row = ExportFormat("outline", (".outline",), outline, title="state outline")
    monkeypatch.setitem(EXPORT_FORMATS, "outline", row)
    out = tmp_path / "flat.outline"
    result = CliRunner().invoke(cli, ["export", str(FLAT), str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_text() == "Search\nApproach\nKick\n"
    to_stdout = CliRunner().invoke(cli, ["export", str(FLAT), "--to", "outline", "-"])
    assert to_stdout.exit_code == 0 and to_stdout.stdout == "Search\nApproach\nKick\n"
