"""Generation writes only where it was aimed: no write through a planted link, every path
checked before the first file is written, no temporary file left behind."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from fsc.codegen import CodegenError, generate
from fsc.io.fsc_format import read_fsc
from fsc.platform import load_profile

STRIKER = Path(__file__).parents[2] / "examples" / "striker.fsc"


def striker():
    return read_fsc(STRIKER).machine, load_profile("soccer")


def test_a_link_planted_at_a_temporary_name_is_not_written_through(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious", encoding="utf-8")
    out = tmp_path / "out"
    out.mkdir()
    for name in ("controller.hpp", "robot.hpp", "driver.cpp"):
        (out / f"{name}.fsc-tmp").symlink_to("../victim.txt")
        (out / f".{name}.tmp").symlink_to("../victim.txt")
    machine, profile = striker()
    generate(machine, "cpp", out, design_path=STRIKER, profile=profile)
    assert victim.read_text(encoding="utf-8") == "precious"
    for name in ("controller.hpp", "robot.hpp", "driver.cpp"):
        assert not (out / name).is_symlink()
        assert (out / name).resolve().parent == out.resolve()


def test_a_linked_runtime_folder_is_refused_before_anything_is_written(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    (out / "fsc").symlink_to(elsewhere)
    machine, profile = striker()
    with pytest.raises(CodegenError, match="leads outside the output folder"):
        generate(machine, "cpp", out, design_path=STRIKER, profile=profile)
    assert sorted(os.listdir(out)) == ["fsc"]  # not one of the other files was written
    assert not any(elsewhere.iterdir())


def test_generation_leaves_no_temporary_file(tmp_path):
    machine, profile = striker()
    generate(machine, "python", tmp_path / "out", design_path=STRIKER, profile=profile)
    names = [p.name for p in (tmp_path / "out").rglob("*")]
    assert not [n for n in names if n.endswith((".tmp", ".fsc-tmp"))]
