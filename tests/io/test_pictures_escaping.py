"""Every text in every export format is quoted or escaped: an id, a name or a condition from
someone's file can never become a statement, a directive or markup of its own."""

from __future__ import annotations

import pydot
import pytest
from lxml import etree

from fsc.io.pictures import MAX_PNG_PIXELS, MAX_PNG_SIDE, png_size, to_dot, to_mermaid, to_svg
from fsc.model import Action, Machine, State, Transition

DOT_ID = 'x [image="/etc/passwd"]; y'
MERMAID_ID = "A\n%%{init: {'securityLevel': 'loose'}}%%\nclick A call alert()"
COND = 'robot.a < 1 && robot.b\n%%{init}%%; # "q"'


def hostile(bad_id: str) -> Machine:
    return Machine(name='M" ]; evil [label="x', initial=bad_id, states=[
        State(bad_id, x=0, y=0, actions=[Action("Kick\nclick B")],
              transitions=[Transition("T\nclick", "Plain", COND)]),
        State("Plain", x=200, y=0, children=[State("Inner", x=200, y=0)], initial="Inner",
              transitions=[Transition("Back", bad_id)]),
    ])


def test_dot_reads_back_with_the_ids_as_written_and_nothing_more():
    dot = to_dot(hostile(DOT_ID))
    (graph,) = pydot.graph_from_dot_data(dot)
    nodes = {n.get_name() for n in graph.get_nodes()}
    for sub in graph.get_subgraphs():
        nodes |= {n.get_name() for n in sub.get_nodes()}
    quoted = '"' + DOT_ID.replace('"', '\\"') + '"'
    assert quoted in nodes and "y" not in nodes and "evil" not in nodes
    assert "image" not in {key for n in graph.get_nodes() for key in n.get_attributes()}
    assert len(graph.get_edges()) == 3  # the start arrow and the two transitions


def test_mermaid_has_no_line_but_its_own():
    text = to_mermaid(hostile(MERMAID_ID))
    lines = text.splitlines()
    assert not [line for line in lines if line.strip().startswith(("%%", "click"))]
    assert all(line.startswith(("stateDiagram-v2", "    ")) for line in lines)
    assert "<" not in text
    for line in lines[1:]:
        body = line.strip()
        assert "%" not in body and "\n" not in body
    assert any('as s_1' in line and '"A' in line for line in lines)


def test_svg_text_stays_text():
    machine = hostile("S<script>alert(1)</script>")
    machine.states[0].transitions[0].cond = "robot.a < 1 && </text><script>x</script>"
    svg = etree.fromstring(to_svg(machine))
    assert not svg.findall(".//{http://www.w3.org/2000/svg}script")
    texts = "".join(svg.itertext())
    assert "</text><script>x</script>" in texts


@pytest.mark.parametrize(("width", "height"), [(40_260, 40_190), (100_000, 50), (9000, 9000)])
def test_a_far_state_gives_a_bounded_picture(width, height):
    w, h = png_size(width, height)
    assert w <= MAX_PNG_SIDE and h <= MAX_PNG_SIDE and w * h <= MAX_PNG_PIXELS
    assert abs(w / h - width / height) / (width / height) < 0.05 or min(w, h) == 1


def test_an_ordinary_picture_keeps_its_size():
    assert png_size(800, 600) == (800, 600)
    assert png_size(800, 600, 2.0) == (1600, 1200)


def test_the_png_of_a_far_state_is_scaled_down():
    import struct

    from fsc.raster import to_png

    machine = Machine(name="Far", initial="A", states=[
        State("A", x=0, y=0, transitions=[Transition("T", "B")]), State("B", x=40000, y=40000)])
    png = to_png(machine)
    width, height = struct.unpack(">II", png[16:24])  # the IHDR chunk
    assert width * height <= MAX_PNG_PIXELS and max(width, height) <= MAX_PNG_SIDE
    assert width > 1000  # scaled down, not thrown away
