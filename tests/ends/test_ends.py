"""Target and aborted states (``fsc:end``) and the names that read them, ``state.done`` /
``state.aborted``: the file format, what each name means for a composite, and the checker's
rules, each at its line and column."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsc.app.design import open_design
from fsc.checker import check
from fsc.conditions.parser import parse_condition
from fsc.ends import ends_below, leaf_indices, python_names, uses_ends
from fsc.errors import ModelError
from fsc.io.fsc_format import read_fsc, read_fsc_bytes, write_fsc

DATA = Path(__file__).parents[1] / "data" / "ends"


def test_the_marking_reads_and_writes_back():
    machine = read_fsc(DATA / "fetch.fsc").machine
    ends = {s.id: s.end for s in machine.all_states()}
    assert ends == {"Fetch": None, "Seek": None, "Carry": "target", "Lift": None,
                    "Hold": "aborted", "Fail": "aborted", "Rest": None}
    text = write_fsc(machine)
    assert b'<state id="Carry" x="300" y="150" initial="Lift" fsc:end="target">' in text
    again = read_fsc_bytes(text).machine
    assert {s.id: s.end for s in again.all_states()} == ends
    assert write_fsc(again) == text


def test_a_design_without_ends_declares_no_namespace_for_them():
    machine = read_fsc(DATA / "fetch.fsc").machine
    for state in machine.all_states():
        machine.set_state_end(state.id, None)
    assert b"fsc:" not in write_fsc(machine)


def test_marking_is_an_edit_that_returns_the_old_value():
    machine = read_fsc(DATA / "fetch.fsc").machine
    assert machine.set_state_end("Seek", "target") is None
    assert machine.set_state_end("Seek", None) == "target"
    with pytest.raises(ModelError, match="one of target, aborted"):
        machine.set_state_end("Seek", "finished")


def test_an_unknown_marking_is_an_error_at_its_line():
    text = (DATA / "fetch.fsc").read_bytes().replace(b'fsc:end="target"', b'fsc:end="won"')
    result = read_fsc_bytes(text, file="x.fsc")
    bad = [d for d in result.diagnostics if d.code == "bad-end"]
    assert [(d.line, d.severity.value) for d in bad] == [(14, "error")]
    assert result.machine.find_state("Carry").end is None


def test_the_first_marked_state_below_decides():
    machine = read_fsc(DATA / "fetch.fsc").machine
    ends = ends_below(machine.state("Fetch"))
    # Carry is a target: its child Hold's own 'aborted' is hidden behind it
    assert ends.marked == {"target": ("Carry",), "aborted": ("Fail",)}
    assert ends.leaves == {"target": ("Lift", "Hold"), "aborted": ("Fail",)}
    inner = ends_below(machine.state("Carry"))  # read from Carry, Hold's own marking counts
    assert inner.leaves == {"target": (), "aborted": ("Hold",)}
    index = leaf_indices(machine)
    assert index == {"Seek": 0, "Lift": 1, "Hold": 2, "Fail": 3, "Rest": 4}
    assert python_names(ends, index, "leaf") == {"done": "leaf == 1 or leaf == 2",
                                                 "aborted": "leaf == 3"}
    assert python_names(inner, index, "leaf")["done"] == "False"


def test_an_included_designs_ends_are_read_through_the_include():
    opened = open_design(DATA / "play.fsc")
    assert opened.ok, opened.diagnostics
    first = opened.machine.state("First")
    assert ends_below(first).marked == {"target": ("First.Done",),
                                        "aborted": ("First.Missed",)}


def test_uses_ends_sees_only_the_two_names():
    assert uses_ends(parse_condition("robot.x and not state.done"))
    assert uses_ends(parse_condition("state.aborted"))
    assert not uses_ends(parse_condition("state.time > 1 and robot.done"))


BAD = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml"
       xmlns:fsc="https://fsc-designer.org/ns/scxml/1" version="1.0" initial="A">
  <state id="A" x="100" y="100">
    <transition id="T1" event="" cond="robot.x and state.done" target="B"/>
    <action id="Go"><param name="v" expr="state.aborted"/></action>
  </state>
  <state id="B" x="300" y="100">
    <transition id="T2" event="" cond="state.aborted" target="A"/>
    <state id="C" x="300" y="100" fsc:end="target"/>
  </state>
</scxml>
"""


def test_the_checker_refuses_the_names_where_they_mean_nothing():
    machine = read_fsc_bytes(BAD.encode(), file="bad.fsc").machine
    found = [(d.code, d.severity.value, d.line, d.column, d.element)
             for d in check(machine, file="bad.fsc") if d.code and d.code.startswith("end-")]
    assert found == [
        ("end-name", "error", 5, 52, "T1"),  # atomic A: nothing below it can end
        ("end-name", "error", 6, 43, "A"),  # a parameter is not a transition
        ("end-never", "warning", 9, 40, "T2"),  # nothing below B is aborted
    ]


def test_designs_that_read_them_where_they_mean_something_check_clean():
    for name in ("fetch.fsc", "play.fsc"):
        opened = open_design(DATA / name)
        assert [d for d in opened.diagnostics if d.severity.value != "note"] == []


def test_exported_scxml_keeps_the_marking_for_the_import(tmp_path):
    from fsc.io.scxml import export_scxml, import_scxml_bytes

    opened = open_design(DATA / "fetch.fsc")
    document = export_scxml(opened.machine, opened.profile)
    assert b'fsc:end="target"' in document
    back = import_scxml_bytes(document).machine
    assert {s.id: s.end for s in back.all_states()} == \
        {s.id: s.end for s in opened.machine.all_states()}


def test_an_include_whose_design_has_no_such_end_gets_the_warning(tmp_path):
    (tmp_path / "sub.fsc").write_text(
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A">\n'
        '  <state id="A" x="1" y="1"/>\n</scxml>\n', encoding="utf-8")
    (tmp_path / "top.fsc").write_text(
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="S">\n'
        '  <state id="S" x="1" y="1" src="sub.fsc">\n'
        '    <transition id="T" event="" cond="state.done" target="B"/>\n'
        '  </state>\n  <state id="B" x="1" y="1"/>\n</scxml>\n', encoding="utf-8")
    opened = open_design(tmp_path / "top.fsc")
    found = [(d.code, d.line, d.column) for d in opened.diagnostics]
    assert found == [("end-never", 3, 39)]
    assert open_design(DATA / "play.fsc").diagnostics == []  # kick.fsc has both ends
