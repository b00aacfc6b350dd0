"""The CABSL round trip: CABSL -> .fsc (fsc import) -> CABSL (the cabsl target) -> .fsc gives
an equal design on every CABSL test file, "equal" as tests/helpers/design_key.py defines it
(the model modulo layout: same states, markings, includes, actions and arguments, transitions
in the same order with tree-equal conditions; positions, sizes, colours and notes left out).
The options written back compile (g++ -fsyntax-only against MiniCabsl.h, cabsl_check.py)."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest
from cabsl_check import syntax_check  # tests/codegen is on the path (rootdir import mode)

from fsc.app.codegen import generate, prepare
from fsc.app.design import open_design
from fsc.io.cabsl import import_cabsl, write_import
from fsc.io.fsc_format import read_fsc
from helpers.design_key import design_key

CABSL = Path(__file__).parents[1] / "data" / "import" / "cabsl"
SOURCES = [*sorted((CABSL / "constructs").glob("*.cpp")), CABSL / "keeper", CABSL / "striker"]
def round_trip(source: Path, tmp_path: Path):
    first = import_cabsl(source)
    written = write_import(first, tmp_path / "first")
    again = tmp_path / source.stem  # the folder names the second import's profile
    again.mkdir()
    options = {}
    for design in written[1:]:
        result = generate(prepare(design, "cabsl", tmp_path / "generated" / design.stem))
        [path] = result.files
        shutil.copy(path, again / path.name)
        options[path.stem] = path.read_text(encoding="utf-8")
    second = import_cabsl(again)
    return first, second, written, options


@pytest.mark.parametrize("source", SOURCES, ids=lambda s: s.name)
def test_cabsl_to_fsc_to_cabsl_to_fsc_gives_an_equal_design(source, tmp_path):
    first, second, _, _ = round_trip(source, tmp_path)
    assert sorted(second.designs) == sorted(first.designs)
    for name, design in first.designs.items():
        again = second.designs[name]
        # the profile is named after the folder imported: the same one, written twice
        assert design_key(dataclasses.replace(design, platform=None)) == \
            design_key(dataclasses.replace(again, platform=None)), name


@pytest.mark.skipif(shutil.which("g++") is None, reason="needs g++")
@pytest.mark.parametrize("source", SOURCES, ids=lambda s: s.name)
def test_the_options_written_back_compile(source, tmp_path):
    _, _, written, options = round_trip(source, tmp_path)
    if any(t.lang for m in (read_fsc(p).machine for p in written[1:])
           for _, t in m.all_transitions()):
        pytest.skip("raw C++ reads the file's own declarations, not declared here")
    profile = open_design(written[1]).profile
    compiled = syntax_check(options, profile, tmp_path / "check")
    assert compiled.returncode == 0, compiled.stderr


def test_equal_leaves_out_layout_and_notes_but_not_behaviour(tmp_path):
    first = import_cabsl(CABSL / "keeper").designs["Keeper"]
    moved = dataclasses.replace(first, notes=[])
    for state in moved.states:
        state.x, state.y, state.color = state.x + 50, state.y - 20, "#ff0000"
    assert design_key(moved) == design_key(first)
    key = design_key(first)
    guard = first.state("guardGoal")
    guard.end = "target"
    assert design_key(first) != key
    guard.end = None
    guard.transitions[0].cond = guard.transitions[0].cond.replace("&&", "and")
    assert design_key(first) == key  # spelling only
    guard.transitions[0].cond += " && theBall.seen"
    assert design_key(first) != key
