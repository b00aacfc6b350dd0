"""Reading and writing the .fsc dialect: Figure 3 as printed, positions, nesting, constants."""

from pathlib import Path

import pytest

from fsc.errors import ModelError
from fsc.io.fsc_format import format_number, read_fsc, read_fsc_bytes, save_fsc, write_fsc
from fsc.model import Constant, Machine, State, Transition

DATA = Path(__file__).parent.parent / "data"


def test_figure3_loads_with_repair_warning_at_the_bare_lt():
    result = read_fsc(DATA / "figure3.fsc")
    repairs = [d for d in result.diagnostics if d.code == "xml-repair"]
    assert [(d.line, d.column) for d in repairs] == [(13, 74)]
    assert all(not d.is_error for d in result.diagnostics)
    m = result.machine
    assert [s.id for s in m.states] == ["SearchBallState", "KickState", "GoToBallState"]
    assert m.initial == "SearchBallState"
    ball_known = m.transition("BallKnownT")[1]
    assert ball_known.target is None
    assert ball_known.cond == " if (robot.ballknown) return true;"
    close = m.transition("CloseEnoughT")[1]
    # XML turns the newline written inside the value into a space; the text is kept as is.
    assert close.cond == "if (robot.ball.distance < threshold)     return true;"
    assert close.target == "KickState"
    assert [a.id for a in m.state("GoToBallState").actions] == ["GoToPose"]
    assert (m.state("KickState").x, m.state("KickState").y) == (804, 455)


def test_figure3_positions_of_elements_and_attributes():
    m = read_fsc(DATA / "figure3.fsc").machine
    kick = m.state("KickState")
    assert (kick.source.line, kick.source.column) == (7, 3)
    assert kick.source.of("x") == (7, 28)
    unknown = m.transition("BallUnknownT")[1]
    assert unknown.source.of("target") == (9, 13)  # the attribute sits on the next line
    close = m.transition("CloseEnoughT")[1]
    assert close.source.of("cond") == (13, 50)
    # offset 24 is the '<', 36 the newline written in the file, 41 the 'r' of "return"
    assert close.source.locate("cond", 24) == (13, 74)
    assert close.source.locate("cond", 36) == (13, 86)
    assert close.source.locate("cond", 41) == (14, 5)
    assert close.cond[41] == "r"


def test_locate_counts_entity_references_as_one_character():
    data = (b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\n'
            b'<state id="A"><transition id="T" cond="a &amp;&amp; b &lt;&#10;c"/></state>\n'
            b'</scxml>\n')
    t = read_fsc_bytes(data).machine.transition("T")[1]
    assert t.cond == "a && b <\nc"
    line, col = t.source.of("cond")
    assert (line, col) == (2, 40)
    assert t.source.locate("cond", 2) == (2, 42)  # first '&' (written "&amp;")
    assert t.source.locate("cond", 3) == (2, 47)  # second '&'
    assert t.source.locate("cond", 9) == (2, 64)  # 'c' after "&#10;"
    assert t.source.locate("cond", 10) == (2, 65)  # just past the end
    assert t.source.locate("cond", 99) == (2, 65)


def test_nested_states_constants_and_lang_round_trip():
    m = Machine(name="Nested", platform="soccer", initial="Outer",
                constants=[Constant("threshold", "0.3"), Constant("flag", "true")])
    inner_a = State("InnerA", 10, 20.5, transitions=[Transition("Up", "Outer", "")])
    inner_b = State("InnerB", -3, 4, transitions=[Transition("Raw", None, "x < 1 && y", "cpp")])
    m.states.append(State("Outer", 100, 200, w=300, h=150.25, initial="InnerB",
                          children=[inner_a, inner_b]))
    m.states.append(State("Other", 0, 0))
    data = write_fsc(m)
    text = data.decode()
    assert '<state id="Outer" x="100" y="200" w="300" h="150.25" initial="InnerB">' in text
    assert 'cond="x &lt; 1 &amp;&amp; y"' in text and 'lang="cpp"' in text
    assert '<datamodel>' in text and '<data id="threshold" expr="0.3"/>' in text
    back = read_fsc_bytes(data)
    assert back.diagnostics == []
    assert back.machine == m
    assert write_fsc(back.machine) == data


def test_writer_format_is_fixed():
    m = Machine(name="S", states=[State("A", 1.0, 2.0, transitions=[Transition("T", "A", "c")])])
    assert write_fsc(m).decode() == (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" name="S">\n'
        '  <state id="A" x="1" y="2">\n'
        '    <transition id="T" event="" cond="c" target="A"/>\n'
        '  </state>\n'
        '</scxml>\n'
    )


def test_newlines_and_tabs_in_conditions_survive():
    m = Machine(states=[State("A", transitions=[Transition("T", None, "a\n\tb\r c")])])
    assert read_fsc_bytes(write_fsc(m)).machine == m


def test_format_number():
    assert format_number(3.0) == "3"
    assert format_number(-0.0) == "0"
    assert format_number(0.1) == "0.1"
    assert float(format_number(1e20)) == 1e20
    with pytest.raises(ModelError):
        format_number(float("nan"))


def test_text_xml_cannot_hold_is_refused_when_writing():
    m = Machine(states=[State("A", transitions=[Transition("T", None, "a\x01")])])
    with pytest.raises(ModelError, match="U\\+0001"):
        write_fsc(m)


def test_save_is_atomic_and_keeps_old_file_on_failure(tmp_path, monkeypatch):
    path = tmp_path / "d.fsc"
    m = read_fsc(DATA / "figure3.fsc").machine
    save_fsc(m, path)
    first = path.read_bytes()
    assert read_fsc(path).machine == m

    import fsc.io.atomic as atomic

    def broken_fsync(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", broken_fsync)
    m.states[0].x = 1234
    with pytest.raises(OSError):
        save_fsc(m, path)
    assert path.read_bytes() == first
    assert [p.name for p in tmp_path.iterdir()] == ["d.fsc"]  # no temporary file left


def test_unknown_elements_and_attributes_warn_and_event_is_ignored():
    data = (b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" foo="1">\n'
            b'  <state id="A" x="1" y="zz">\n'
            b'    <transition id="T" event="go" cond=""/>\n'
            b'    <onentry/>\n'
            b'  </state>\n'
            b'  <final id="F"/>\n'
            b'</scxml>\n')
    result = read_fsc_bytes(data, file="f.fsc")
    codes = sorted((d.code, d.line, d.severity.value) for d in result.diagnostics)
    assert codes == [
        ("bad-number", 2, "error"),
        ("event-ignored", 3, "warning"),
        ("unknown-attribute", 1, "warning"),
        ("unknown-element", 4, "warning"),
        ("unknown-element", 6, "warning"),
    ]
    assert [s.id for s in result.machine.states] == ["A"]


def test_bom_and_crlf_line_ends_keep_positions_right():
    text = ('<?xml version="1.0" encoding="UTF-8"?>\r\n'
            '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\r\n'
            '\t<state id="A">\r\n'
            '\t\t<transition id="T" cond="robot.a &amp;&amp;\r\n robot.b" target="Nope"/>\r\n'
            '\t</state>\r\n</scxml>\r\n')
    result = read_fsc_bytes(b"\xef\xbb\xbf" + text.encode())
    t = result.machine.transition("T")[1]
    assert t.cond == "robot.a &&  robot.b"  # the line break inside the value reads as a space
    assert (t.source.line, t.source.column) == (4, 3)
    assert t.source.of("cond") == (4, 28)
    assert t.source.locate("cond", 8) == (4, 36)  # the first '&'
    assert t.source.locate("cond", 12) == (5, 2)  # 'r' of the second "robot"
    assert t.source.of("target") == (5, 19)


def test_figure3_is_the_paper_byte_for_byte():
    paper = Path(__file__).parents[3] / "shared" / "000_099c130abde02726.txt"
    if not paper.exists():
        pytest.skip("the seed paper travels in ../shared")
    text = paper.read_text(encoding="utf-8")
    start = text.index('```\n<?xml version="1.0"') + 4
    figure = text[start:text.index("```", start)]
    assert (DATA / "figure3.fsc").read_text(encoding="utf-8") == figure
