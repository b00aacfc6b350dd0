"""Source positions: every element and attribute value, and Source.locate inside a value,
point at the right characters of the file, for any text (checked on generated machines)."""

from hypothesis import given, settings

from fsc.io.fsc_format import read_fsc_bytes, write_fsc
from fsc.model import Source
from helpers.machines import machines, xml_text

ESCAPED = set('<>&"\n\t\r')


def char_at(lines: list[str], position: tuple[int, int]) -> str:
    line, column = position
    return lines[line - 1][column - 1]


@settings(max_examples=25, deadline=None)
@given(machines(nested=True, text=xml_text()))
def test_positions_point_into_the_written_file(machine):
    text = write_fsc(machine).decode("utf-8")
    lines = text.split("\n")
    loaded = read_fsc_bytes(text.encode("utf-8")).machine
    for state in loaded.all_states():
        assert lines[state.source.line - 1][state.source.column - 1:].startswith(
            f'<state id="{state.id}"')
        assert lines[state.source.of("id")[0] - 1][state.source.of("id")[1] - 1:].startswith(
            f'{state.id}"')
        for t in state.transitions:
            assert lines[t.source.line - 1].lstrip().startswith(f'<transition id="{t.id}"')
            for k, ch in enumerate(t.cond):
                found = char_at(lines, t.source.locate("cond", k))
                assert found == ("&" if ch in ESCAPED else ch), (t.cond, k)
            if t.cond:
                end = t.source.locate("cond", len(t.cond))
                assert char_at(lines, end) == '"'


def test_locate_without_a_file_adds_the_offset():
    assert Source(3, 7).locate("cond", 4) == (3, 11)
    assert Source(3, 7, {"cond": (4, 2)}).locate("cond", 0) == (4, 2)
