"""``state.done`` / ``state.aborted`` through every back end: designs whose composites and
includes read the ends below them run on seeded random inputs through the engine, the
generated Python program, the generated C++ program and Qt SCXML running the exported document
(the names flattened to a disjunction of ``In()``); all give the same trace (``checked`` too,
but on Qt SCXML), and the inputs take every transition."""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

from fsc.app.design import open_design
from fsc.codegen.backends import run_backend
from fsc.engine import Engine
from fsc.io.scxml import export_scxml

pytest.importorskip("PySide6.QtScxml")
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (after the skip: needs PySide6-Addons)

sys.path.insert(0, str(Path(__file__).parents[1] / "codegen"))
from cpp_bundle import build_bundle, run_bundle  # noqa: E402

DATA = Path(__file__).parents[1] / "data" / "ends"
DESIGNS = ("fetch", "play")
SEEDS = (0, 1, 2)
FIELDS = ("go", "seen", "lost", "up", "again")
STEPS = 80


def inputs(seed: int) -> list[dict]:
    rng = random.Random(seed)
    return [{f: rng.random() < 0.3 for f in FIELDS} for _ in range(STEPS)]


def opened(name: str):
    design = open_design(DATA / f"{name}.fsc")
    assert design.ok, design.diagnostics
    return design


def engine_trace(design, lines: list[dict]) -> list[dict]:
    engine = Engine(design.machine, profile=design.profile, explain=True)
    return [_plain(r.to_json_dict()) for r in engine.run(inputs=lines)]


def _plain(line: dict) -> dict:
    return {k: line[k] for k in ("step", "state", "active", "actions", "transition", "checked")
            if k in line}


def qt_trace(design, lines: list[dict]) -> list[dict]:
    robot = dict.fromkeys(FIELDS, False)
    run = QtScxmlRun(export_scxml(design.machine, design.profile))
    try:
        out = []
        for line in lines:
            robot.update(line)
            out.append(_plain(run.step(robot)))
        return out
    finally:
        run.close()


def without_checked(trace: list[dict]) -> list[dict]:
    return [{k: v for k, v in line.items() if k != "checked"} for line in trace]


@pytest.mark.parametrize("name", DESIGNS)
def test_engine_generated_python_and_qt_scxml_agree(name):
    design = opened(name)
    taken: set[str] = set()
    for seed in SEEDS:
        lines = inputs(seed)
        expected = engine_trace(design, lines)
        taken |= {line["transition"] for line in expected if line["transition"]}
        python = run_backend("python", design.machine, design.profile, lines, None,
                             DATA / f"{name}.fsc", explain=True)
        assert [_plain(line) for line in python] == expected, f"seed {seed}"
        assert qt_trace(design, lines) == without_checked(expected), f"seed {seed}"
    every = {t.id for _, t in design.machine.all_transitions()}
    assert taken == every


def test_generated_cpp_agrees(tmp_path):
    designs = [opened(name) for name in DESIGNS]
    binary, namespaces = build_bundle(
        [(d.machine, d.profile, DATA / f"{n}.fsc") for d, n in zip(designs, DESIGNS, strict=True)],
        tmp_path)
    for design, ns in zip(designs, namespaces, strict=True):
        for seed in SEEDS:
            lines = inputs(seed)
            got = [_plain(line) for line in run_bundle(binary, ns, lines, STEPS)]
            assert got == engine_trace(design, lines), f"{ns} seed {seed}"


def test_a_design_that_does_not_read_them_is_generated_as_before(tmp_path):
    """Zero cost: the C++ conditions get the active leaf only when a design reads an end."""
    from fsc.codegen import generate

    plain = open_design(DATA / "kick.fsc")  # marked, but reads no end
    result = generate(plain.machine, "cpp", tmp_path / "plain", profile=plain.profile)
    assert "fsc_leaf" not in (tmp_path / "plain" / "controller.hpp").read_text()
    assert result.view["clock_arg"] == ""
    reader = opened("fetch")
    result = generate(reader.machine, "cpp", tmp_path / "reader", profile=reader.profile)
    assert "fsc_leaf == 1 || fsc_leaf == 2" in (tmp_path / "reader" /
                                                "controller.hpp").read_text()
