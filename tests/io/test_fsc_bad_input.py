"""Unusable or hostile input: a clear DesignLoadError with a line, never a traceback or a hang."""

import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsc.checker import check
from fsc.errors import DesignLoadError
from fsc.io.fsc_format import read_fsc, read_fsc_bytes, write_fsc
from helpers.bad_designs import CASES, HEAD, ROOT


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_is_a_clear_error_with_a_line(name):
    data, line, words = CASES[name]
    start = time.monotonic()
    if words is None:
        # Well-formed, but a trick: loads, warns, and reads nothing.
        result = read_fsc_bytes(data, file="x.fsc")
        assert result.machine.states == []
        assert [d.code for d in result.diagnostics] == ["unknown-element"]
        return
    with pytest.raises(DesignLoadError) as info:
        read_fsc_bytes(data, file="x.fsc")
    assert time.monotonic() - start < 5  # refused at once, not after expanding anything
    exc = info.value
    assert words in exc.message
    assert exc.file == "x.fsc"
    assert exc.line == line
    assert str(exc).startswith(f"x.fsc:{line}:")
    assert "Traceback" not in str(exc)


def test_not_utf8_points_at_the_bad_byte():
    with pytest.raises(DesignLoadError) as info:
        read_fsc_bytes(HEAD + ROOT + b'  <state id="Caf\xe9"/>\n</scxml>\n')
    assert (info.value.line, info.value.column) == (3, 17)
    assert "0xe9" in info.value.message


def test_error_column_after_a_repair_refers_to_the_file():
    # The bare '<' on line 3 is repaired into "&lt;" (3 characters longer); an error after it
    # on the same line is reported at its column in the file, not in the repaired text.
    line3 = b'  <state id="A"><transition id="T" cond="a %s b"/></bad>\n'
    with pytest.raises(DesignLoadError) as escaped:
        read_fsc_bytes(HEAD + ROOT + line3 % b"&lt;" + b"</scxml>\n")
    with pytest.raises(DesignLoadError) as repaired:
        read_fsc_bytes(HEAD + ROOT + line3 % b"<" + b"</scxml>\n")
    assert escaped.value.line == repaired.value.line == 3
    assert repaired.value.column == escaped.value.column - 3


def test_unreadable_paths(tmp_path):
    with pytest.raises(DesignLoadError, match="No such file"):
        read_fsc(tmp_path / "missing.fsc")
    with pytest.raises(DesignLoadError, match="folder"):
        read_fsc(tmp_path)


def test_bare_ampersand_is_repaired_with_a_warning():
    data = HEAD + ROOT + b'  <state id="A">\n    <transition id="T" cond="a && b"/>\n  </state>\n' \
        b'</scxml>\n'
    result = read_fsc_bytes(data)
    assert result.machine.transition("T")[1].cond == "a && b"
    assert [(d.code, d.line, d.column) for d in result.diagnostics] == [
        ("xml-repair", 4, 32), ("xml-repair", 4, 33)]


def test_declared_encoding_other_than_utf8_is_read_as_utf8_with_a_warning():
    data = ('<?xml version="1.0" encoding="ISO-8859-1"?>\n'
            '<scxml xmlns="http://www.w3.org/2005/07/scxml" name="Café"><state id="A"/></scxml>')
    result = read_fsc_bytes(data.encode("utf-8"))
    assert result.machine.name == "Café"
    assert [(d.code, d.line, d.column) for d in result.diagnostics] == [("xml-encoding", 1, 31)]
    assert read_fsc_bytes(HEAD + ROOT + b"</scxml>").diagnostics == []


FIGURE3 = (Path(__file__).parent.parent / "data" / "figure3.fsc").read_bytes()


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(FIGURE3)), st.integers(0, 8), st.binary(max_size=6)),
                min_size=1, max_size=4))
def test_mangled_files_never_escape_as_anything_but_a_load_error(edits):
    data = FIGURE3
    for at, drop, insert in edits:
        data = data[:at] + insert + data[at + drop:]
    try:
        loaded = read_fsc_bytes(data, file="m.fsc")
    except DesignLoadError as exc:
        assert exc.line is not None and exc.message
        return
    check(loaded.machine, file="m.fsc")
    # Whatever loads can be saved and loads back the same.
    assert read_fsc_bytes(write_fsc(loaded.machine)).machine == loaded.machine


def test_many_repairs_are_summarised_and_deep_nesting_is_refused_clearly():
    cond = b"a < b && " * 30
    data = HEAD + ROOT + b'  <state id="A"><transition id="T" cond="' + cond + b'"/></state>\n' \
        b"</scxml>\n"
    result = read_fsc_bytes(data)
    assert result.machine.transition("T")[1].cond == cond.decode()
    assert len(result.diagnostics) == 21
    assert result.diagnostics[-1].message.startswith("... and 70 more")
    deep = ROOT + b"<state>" * 300 + b"</state>" * 300 + b"</scxml>"
    with pytest.raises(DesignLoadError, match="nested more than 260 deep"):
        read_fsc_bytes(deep)
