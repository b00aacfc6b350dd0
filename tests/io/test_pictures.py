"""Pictures without a display: DOT, Mermaid, SVG (drawn from the model's positions), PNG
(that SVG rendered by Qt offscreen); and the automatic layered layout."""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from lxml import etree

from fsc.io.fsc_format import read_fsc, save_fsc
from fsc.io.pictures import SVG_NS, to_dot, to_mermaid, to_svg
from fsc.layout import HEADER, apply_layout, auto_layout
from fsc.model import Action, Machine, State, Transition
from fsc.raster import to_png
from helpers.machines import random_machine

DATA = Path(__file__).parents[1] / "data"
NS = {"svg": SVG_NS}


def sample() -> Machine:
    return Machine("Sample", [
        State("A", 100, 100, actions=[Action("Search")],
              transitions=[Transition("t1", "B", "robot.x > 1"), Transition("stay", None,
                                                                          'robot.y; "q" # z')]),
        State("B", 400, 300, 300, 240, children=[
            State("B1", 350, 260, transitions=[Transition("t2", "B2"), Transition("back", "A")]),
            State("B2", 450, 360),
        ], transitions=[Transition("t4", "C")]),
        State("C", 100, 500, transitions=[Transition("loop", "C")]),
    ])


# ---- DOT and Mermaid -----------------------------------------------------------------------


def test_dot_has_clusters_states_and_every_transition() -> None:
    dot = to_dot(sample())
    assert dot.startswith('digraph "Sample" {') and dot.rstrip().endswith("}")
    assert "subgraph cluster_B {" in dot
    assert re.search(r'^\s+A \[label="A\\nSearch"\];$', dot, re.M)
    edges = re.findall(r"^\s+(\w+) -> (\w+) \[label=\"([^\"\\]*(?:\\.[^\"\\]*)*)\"", dot, re.M)
    assert [(a, b) for a, b, _ in edges] == [
        ("A", "B__anchor"), ("A", "A"), ("B__anchor", "C"), ("B1", "B2"), ("B1", "A"),
        ("C", "C")]
    # Quotes inside a condition are escaped, not ending the label.
    assert r'stay [robot.y; \"q\" # z] (targetless)' in dot
    assert "lhead=cluster_B" in dot and "ltail=cluster_B" in dot


def test_mermaid_nests_composites_and_escapes_labels() -> None:
    text = to_mermaid(sample())
    lines = text.splitlines()
    assert lines[0] == "stateDiagram-v2" and "    [*] --> A" in lines
    block = lines[lines.index("    state B {"):lines.index("    }") + 1]
    assert "        [*] --> B1" in block and "        B1 --> B2 : t2" in block
    assert "    B1 --> A : back" in lines  # across levels: at the top
    assert any(line.startswith("    A --> A : stay [robot.y#59; \"q\" #35; z]") for line in lines)
    assert "    A : Search" in lines


# ---- SVG ------------------------------------------------------------------------------------


def test_svg_draws_each_state_at_its_position() -> None:
    svg = etree.fromstring(to_svg(sample()))
    states = svg.findall(".//svg:g[@class='state']", NS)
    assert [g.get("id") for g in states] == [f"state-{s}" for s in ("A", "B", "B1", "B2", "C")]
    for g, (x, y, w, h) in zip(states, [(100, 100, 140, 70), (400, 300, 300, 240),
                                        (350, 260, 140, 70), (450, 360, 140, 70),
                                        (100, 500, 140, 70)], strict=True):
        rect = g.find("svg:rect", NS)
        assert float(rect.get("x")) + float(rect.get("width")) / 2 == x
        assert float(rect.get("y")) + float(rect.get("height")) / 2 == y
        assert (float(rect.get("width")), float(rect.get("height"))) == (w, h)
    edges = svg.findall(".//svg:g[@class='transition']", NS)
    assert [g.find("svg:text", NS).text for g in edges][:2] == \
        ["t1 [robot.x > 1]", 'stay [robot.y; "q" # z] (targetless)']
    assert len(edges) == 6
    assert len(svg.findall(".//svg:circle[@class='initial']", NS)) == 2  # top level and B


def test_svg_is_deterministic_and_lays_out_designs_without_positions() -> None:
    assert to_svg(sample()) == to_svg(sample())
    machine = sample()
    for s in machine.all_states():
        s.x = s.y = 0
    svg = etree.fromstring(to_svg(machine))
    centres = set()
    for g in svg.findall(".//svg:g[@class='state']", NS):
        r = g.find("svg:rect", NS)
        centres.add((r.get("x"), r.get("y")))
    assert len(centres) == 5


# ---- PNG ------------------------------------------------------------------------------------


def test_png_renders_the_svg_offscreen() -> None:
    from PySide6.QtGui import QImage

    data = to_png(sample())
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    image = QImage.fromData(data, "PNG")
    svg = etree.fromstring(to_svg(sample()))
    assert (image.width(), image.height()) == (int(float(svg.get("width"))),
                                               int(float(svg.get("height"))))
    # The view box starts 60 units left of and above A's box: A's fill is at its centre
    # offset, a corner of the picture is white background.
    x0, y0 = (float(v) for v in svg.get("viewBox").split()[:2])
    fill = image.pixelColor(int(100 - x0 + 40), int(100 - y0 + 25))
    assert (fill.red(), fill.green(), fill.blue()) == (0xDF, 0xEA, 0xF7)
    corner = image.pixelColor(2, 2)
    assert (corner.red(), corner.green(), corner.blue()) == (255, 255, 255)
    # Something dark was drawn (text, borders, arrows).
    dark = sum(1 for x in range(0, image.width(), 3) for y in range(0, image.height(), 3)
               if image.pixelColor(x, y).lightness() < 100)
    assert dark > 50
    assert len(to_png(sample(), scale=2.0)) > len(data)


# ---- layout ---------------------------------------------------------------------------------


def _overlap(a, b) -> bool:
    return abs(a.x - b.x) * 2 < a.w + b.w and abs(a.y - b.y) * 2 < a.h + b.h


def _inside(child, parent) -> bool:
    return (parent.x - parent.w / 2 <= child.x - child.w / 2 and
            child.x + child.w / 2 <= parent.x + parent.w / 2 and
            parent.y - parent.h / 2 + HEADER <= child.y - child.h / 2 and
            child.y + child.h / 2 <= parent.y + parent.h / 2)


def test_layout_is_layered_along_the_transitions() -> None:
    chain = Machine("chain", [State(n, transitions=[Transition(f"t{n}", m)])
                              for n, m in zip("ABCD", "BCDA", strict=True)])
    boxes = auto_layout(chain)
    ys = [boxes[n].y for n in "ABCD"]
    assert ys == sorted(ys) and len(set(ys)) == 4  # one layer per state, in order


def test_layout_nests_children_inside_their_parents_without_overlaps() -> None:
    for seed in range(25):
        machine = random_machine(random.Random(seed), n_states=9)
        boxes = auto_layout(machine)
        assert set(boxes) == machine.state_ids()
        for state in machine.all_states():
            siblings = state.children
            for i, a in enumerate(siblings):
                assert _inside(boxes[a.id], boxes[state.id]), (seed, a.id, state.id)
                for b in siblings[i + 1:]:
                    assert not _overlap(boxes[a.id], boxes[b.id]), (seed, a.id, b.id)
        tops = machine.states
        for i, a in enumerate(tops):
            for b in tops[i + 1:]:
                assert not _overlap(boxes[a.id], boxes[b.id]), (seed, a.id, b.id)
        assert auto_layout(machine) == boxes  # deterministic


def test_apply_layout_writes_positions_and_composite_sizes() -> None:
    machine = sample()
    boxes = auto_layout(machine)
    apply_layout(machine, boxes)
    b = machine.state("B")
    assert (b.x, b.y, b.w, b.h) == tuple(boxes["B"])
    a = machine.state("A")
    assert (a.x, a.y) == boxes["A"][:2] and a.w is None


# ---- the command line -----------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["dot", "mermaid", "svg", "png", "scxml"])
def test_fsc_export_writes_each_format(tmp_path: Path, fmt: str) -> None:
    from fsc.cli.main import cli

    out = tmp_path / f"nested.{fmt}"
    result = CliRunner().invoke(cli, ["export", str(DATA / "nested.fsc"), "--to", fmt,
                                      str(out)])
    assert result.exit_code == 0, result.output
    data = out.read_bytes()
    assert {"dot": b"digraph", "mermaid": b"stateDiagram-v2", "svg": b"<svg",
            "png": b"\x89PNG", "scxml": b"<scxml"}[fmt] in data[:300]


def test_fsc_export_refuses_scxml_that_cannot_run(tmp_path: Path) -> None:
    from fsc.cli.main import cli

    out = tmp_path / "edge.scxml"
    result = CliRunner().invoke(cli, ["export", str(DATA / "edge_cases.fsc"), "--to", "scxml",
                                      str(out)])
    assert result.exit_code == 1
    # Its raw C++ condition cannot run in ECMAScript: refused, with the transition named.
    assert "error: cannot export to SCXML" in result.output and "raw cpp" in result.output
    assert not out.exists()


def test_fsc_import_writes_a_design_and_reports(tmp_path: Path) -> None:
    from fsc.cli.main import cli

    src = tmp_path / "in.scxml"
    src.write_bytes(b"""<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">
  <state id="A"><transition event="go" target="B"/></state>
  <state id="B"/>
</scxml>""")
    result = CliRunner().invoke(cli, ["import", str(src), "-o", str(tmp_path / "out.fsc")])
    assert result.exit_code == 0, result.output
    assert f"{src}:2:" in result.output and "event trigger 'go'" in result.output
    machine = read_fsc(tmp_path / "out.fsc").machine
    assert [s.id for s in machine.states] == ["A", "B"]
    assert machine.states[0].transitions[0].target == "B"
    assert machine.state("A").y != machine.state("B").y  # laid out
    bad = tmp_path / "bad.scxml"
    bad.write_bytes(b"<assertions/>")
    result = CliRunner().invoke(cli, ["import", str(bad)])
    assert result.exit_code == 2 and "not an SCXML document" in result.output


def test_export_then_import_on_the_command_line_is_lossless(tmp_path: Path) -> None:
    from fsc.cli.main import cli

    machine = read_fsc(DATA / "nested.fsc").machine
    save_fsc(machine, tmp_path / "a.fsc")
    runner = CliRunner()
    assert runner.invoke(cli, ["export", str(tmp_path / "a.fsc"), "--to", "scxml",
                               str(tmp_path / "a.scxml")]).exit_code == 0
    assert runner.invoke(cli, ["import", str(tmp_path / "a.scxml"), "-o",
                               str(tmp_path / "b.fsc")]).exit_code == 0
    assert (tmp_path / "b.fsc").read_bytes() == (tmp_path / "a.fsc").read_bytes()


def test_fsc_export_refuses_scxml_for_a_design_with_errors(tmp_path: Path) -> None:
    from fsc.cli.main import cli

    machine = Machine("broken", [State("A", 0, 0, transitions=[Transition("t", "Missing")])])
    save_fsc(machine, tmp_path / "broken.fsc")
    out = tmp_path / "broken.scxml"
    result = CliRunner().invoke(cli, ["export", str(tmp_path / "broken.fsc"), "--to", "scxml",
                                      str(out)])
    assert result.exit_code == 1 and "not exported" in result.output
    assert "Missing" in result.output and not out.exists()
    # A picture of the broken design is still drawn.
    result = CliRunner().invoke(cli, ["export", str(tmp_path / "broken.fsc"), "--to", "svg",
                                      str(tmp_path / "broken.svg")])
    assert result.exit_code == 0 and (tmp_path / "broken.svg").exists()


def test_a_long_cycle_lays_out_without_running_out_of_stack():
    """A 1,500-state cycle lays out (the layout library once recursed as deep as a component
    is long and raised RecursionError)."""
    import sys

    n = 1500
    machine = Machine(states=[State(f"S{i}", transitions=[Transition(f"T{i}", f"S{(i + 1) % n}")])
                              for i in range(n)])
    limit = sys.getrecursionlimit()
    boxes = auto_layout(machine)
    assert set(boxes) == {f"S{i}" for i in range(n)}
    assert len({(b.x, b.y) for b in boxes.values()}) == n  # no two states on one spot
    assert sys.getrecursionlimit() == limit  # the limit is given back
