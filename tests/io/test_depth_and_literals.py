"""What the writer saves the reader reads back: states nested at most MAX_STATE_DEPTH deep
(deeper is refused where edited, checked and saved), constants within 64 bits."""

from __future__ import annotations

import pytest

from fsc.checker import check
from fsc.errors import ModelError
from fsc.io.fsc_format import read_fsc_bytes, write_fsc
from fsc.io.scxml import export_scxml, import_scxml_bytes
from fsc.model import MAX_STATE_DEPTH, Action, Constant, Machine, State, Transition, parse_literal


def nested(depth: int) -> Machine:
    leaf = State(f"S{depth}", actions=[Action("Kick")],
                 transitions=[Transition(f"T{depth}", "S1", "robot.go")])
    state = leaf
    for level in range(depth - 1, 0, -1):
        state = State(f"S{level}", children=[state], initial=state.id)
    return Machine(name="Deep", initial="S1", states=[state])


def test_the_deepest_design_saves_exports_and_reads_back():
    machine = nested(MAX_STATE_DEPTH)
    assert not [d for d in check(machine) if d.is_error]
    again = read_fsc_bytes(write_fsc(machine)).machine
    assert len(list(again.all_states())) == MAX_STATE_DEPTH
    imported = import_scxml_bytes(export_scxml(machine)).machine
    assert len(list(imported.all_states())) == MAX_STATE_DEPTH


def test_one_level_deeper_is_refused_by_the_checker_and_the_writer():
    machine = nested(MAX_STATE_DEPTH + 1)
    codes = [d.code for d in check(machine) if d.is_error]
    assert codes == ["too-deep-nesting"]
    with pytest.raises(ModelError, match=f"at most {MAX_STATE_DEPTH}"):
        write_fsc(machine)


def test_an_edit_that_would_nest_too_deep_is_refused():
    machine = nested(MAX_STATE_DEPTH)
    with pytest.raises(ModelError, match="nest at most"):
        machine.add_state(State("Extra"), f"S{MAX_STATE_DEPTH}")
    machine.add_state(State("Top"))
    with pytest.raises(ModelError, match="nest at most"):
        machine.reparent_state("S1", "Top")


@pytest.mark.parametrize("text", ["9223372036854775808", "-9223372036854775809", "1" * 5000])
def test_an_int_outside_64_bits_is_refused_where_written(text):
    with pytest.raises(ModelError, match="64-bit"):
        parse_literal(text)
    machine = Machine(name="M", initial="A", constants=[Constant("big", text)],
                      states=[State("A")])
    assert [d.code for d in check(machine) if d.is_error] == ["bad-constant"]


def test_the_64_bit_ends_pass():
    assert parse_literal("9223372036854775807") == 2**63 - 1
    assert parse_literal("-9223372036854775808") == -(2**63)


@pytest.mark.parametrize("depth", [253, 254])
def test_exports_of_designs_the_reader_still_takes_re_import(depth):
    imported = import_scxml_bytes(export_scxml(nested(depth))).machine
    assert len(list(imported.all_states())) == depth
    assert [d.code for d in check(imported) if d.is_error] == ["too-deep-nesting"]


def test_hostile_depth_is_one_error():
    from fsc.errors import DesignLoadError

    data = b'<scxml xmlns="http://www.w3.org/2005/07/scxml">' + b"<state>" * 5000 + \
        b"</state>" * 5000 + b"</scxml>"
    for reader in (read_fsc_bytes, import_scxml_bytes):
        with pytest.raises(DesignLoadError, match="nested more than"):
            reader(data)
