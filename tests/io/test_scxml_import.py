"""SCXML import: our own export comes back equal; general SCXML maps what it can and reports
every construct that does not, with its line; the whole corpus imports or is refused."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsc.errors import DesignLoadError
from fsc.io.fsc_format import read_fsc
from fsc.io.scxml import _JS_RESERVED, export_scxml, import_scxml, import_scxml_bytes
from fsc.model import Machine
from fsc.platform import load_profile
from helpers.machines import machines, random_machine

DATA = Path(__file__).parents[1] / "data"
CORPUS = Path(__file__).parents[3] / "shared" / "corpus" / "scxml"


def round_trip(machine: Machine, profile=None) -> Machine:
    result = import_scxml_bytes(export_scxml(machine, profile))
    assert result.diagnostics == []
    return result.machine


# ---- our own export: lossless ------------------------------------------------------------


@pytest.mark.parametrize("name", ["flat.fsc", "nested.fsc", "figure3.fsc"])
def test_test_designs_round_trip(name: str) -> None:
    machine = read_fsc(DATA / name).machine
    profile = load_profile(machine.platform) if machine.platform else None
    assert round_trip(machine, profile) == machine


def test_random_designs_round_trip() -> None:
    for seed in range(60):
        machine = random_machine(random.Random(seed))
        machine.platform = "soccer" if seed % 3 == 0 else None
        assert round_trip(machine) == machine, seed


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(machines())
def test_any_design_round_trips(machine: Machine) -> None:
    # What export refuses on purpose (tested in test_export.py) is made exportable first:
    # raw C++ becomes raw ECMAScript, constant names ECMAScript reserves get a prefix.
    for _, t in machine.all_transitions():
        if t.lang is not None:
            t.lang = "ecmascript"
    state_ids = machine.state_ids()
    for c in machine.constants:
        # states and data share SCXML's id space; "robot" is the data model's own variable
        while c.id in _JS_RESERVED or c.id.startswith("_") or c.id in state_ids:
            c.id = "c" + c.id
    if "robot" in state_ids:
        machine.rename_state("robot", machine.unique_id("robotState"))
    assert round_trip(machine) == machine


# ---- general SCXML -------------------------------------------------------------------------

GENERAL = b"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" datamodel="ecmascript"
       initial="Run" name="general">
  <datamodel>
    <data id="limit" expr="3"/>
    <data id="label" expr="'text'"/>
    <data id="counter"/>
  </datamodel>
  <script>var x = 1;</script>
  <state id="Run">
    <initial><transition target="Fast"/></initial>
    <onentry><log expr="'in'"/></onentry>
    <state id="Fast">
      <transition cond="robot.speed &gt; limit" target="Stop"/>
      <transition event="fsc.step" cond="robot.speed &lt; 1" target="Slow"/>
    </state>
    <state id="Slow">
      <transition event="tick" target="Fast"><assign location="x" expr="2"/></transition>
      <transition cond="In('Fast')" target="h"/>
    </state>
    <history id="h"/>
    <invoke type="scxml" src="other.scxml"/>
  </state>
  <parallel id="Both">
    <state id="Left"/>
    <state id="Right"/>
  </parallel>
  <final id="Stop">
    <transition target="Nowhere"/>
  </final>
  <state id="bad-id"><transition target="Run Both"/></state>
</scxml>
"""


def general():
    result = import_scxml_bytes(GENERAL, file="general.scxml")
    by_line: dict[int, list] = {}
    for d in result.diagnostics:
        assert d.file == "general.scxml" and d.line is not None, d
        by_line.setdefault(d.line, []).append(d)
    return result.machine, by_line


def test_what_maps_is_imported() -> None:
    machine, _ = general()
    assert [s.id for s in machine.states] == ["Run", "Both", "Stop", "bad_id"]
    run = machine.state("Run")
    assert [c.id for c in run.children] == ["Fast", "Slow"]
    assert run.initial == "Fast" and machine.initial == "Run"
    fast = machine.state("Fast")
    assert [(t.target, t.cond, t.lang) for t in fast.transitions] == [
        ("Stop", "robot.speed > limit", None), ("Slow", "robot.speed < 1", None)]
    assert [c.id for c in machine.constants] == ["limit"]
    assert machine.constants[0].expr == "3"
    # Transitions get ids of their source; all ids are valid and unique.
    ids = [t.id for _, t in machine.all_transitions()]
    assert len(set(ids)) == len(ids) and ids[0] == "Fast_T1"


@pytest.mark.parametrize(("line", "code", "words"), [
    (6, "scxml-unsupported", "data 'label'"),
    (7, "scxml-unsupported", "data 'counter' without a value"),
    (9, "scxml-unsupported", "<script>"),
    (12, "scxml-unsupported", "<log> in <onentry>"),
    (18, "scxml-unsupported", "event trigger 'tick'"),
    (18, "scxml-unsupported", "<assign> in a transition"),
    (19, "scxml-condition", "kept as raw ECMAScript"),
    (21, "scxml-unsupported", "history state 'h'"),
    (22, "scxml-unsupported", "<invoke>"),
    (24, "scxml-unsupported", "parallel state 'Both'"),
    (28, "scxml-unsupported", "final state 'Stop'"),
    (29, "scxml-target", "'Nowhere' is not a state"),
    (31, "scxml-id", "'bad-id' is not an identifier"),
    (31, "scxml-unsupported", "several states"),
])
def test_what_does_not_map_is_reported_with_its_line(line: int, code: str, words: str) -> None:
    _, by_line = general()
    found = by_line.get(line, [])
    assert any(d.code == code and words in d.message for d in found), \
        f"line {line}: {[d.message for d in found]}"


def test_history_and_parallel_targets_are_kept_as_states() -> None:
    machine, _ = general()
    slow = machine.state("Slow")
    assert slow.transitions[1].target == "Run"  # the history's parent
    assert slow.transitions[1].lang == "ecmascript"
    assert machine.state("bad_id").transitions[0].target == "Run"
    assert machine.state("Stop").transitions[0].target == "Nowhere"  # the checker reports it


def test_a_file_without_layout_is_laid_out() -> None:
    machine, by_line = general()
    assert any(d.code == "scxml-layout" for d in by_line[2])
    tops = [(s.x, s.y) for s in machine.states]
    assert len(set(tops)) == len(tops)  # no two top-level states on top of each other


def test_qt_creator_layout_is_read() -> None:
    if not CORPUS.exists():
        pytest.skip("corpus not present")
    machine = import_scxml(CORPUS / "robotics" / "test_sm.scxml").machine
    assert (machine.state("State_1").x, machine.state("State_1").y) == \
        pytest.approx((366.85, 170.10))
    # Nested: geometry is relative to the parent's item position.
    machine = import_scxml(CORPUS / "robotics" / "demo_sm.scxml").machine
    aborting = machine.state("st2Aborting")
    assert (aborting.x, aborting.y) == pytest.approx((392.09 + 152.42 / 2, 849.03 + 50))
    faulted = machine.state("st1Faulted")
    assert (faulted.w, faulted.h) == pytest.approx((478.02, 182.85))


@pytest.mark.parametrize("name", ["test-enc-ISO-8859-1.scxml", "test-enc-UTF-16.scxml",
                                  "test-enc-UTF8.scxml", "test-enc-WINDOWS-1252.scxml"])
def test_encodings(name: str) -> None:
    path = CORPUS / "w3c" / name
    if not path.exists():
        pytest.skip("corpus not present")
    machine = import_scxml(path).machine
    assert machine.states


@pytest.mark.parametrize(("data", "words"), [
    (b"not xml at all", "not an XML document"),
    (b'<?xml version="1.0"?><ascxml xmlns="http://www.w3.org/2005/07/scxml"/>', "<ascxml>"),
    (b'<!DOCTYPE scxml [<!ENTITY a "b">]><scxml/>', "DOCTYPE"),
])
def test_unusable_input_is_refused(data: bytes, words: str) -> None:
    with pytest.raises(DesignLoadError, match=words):
        import_scxml_bytes(data, file="x.scxml")


def test_unicode_and_duplicate_ids_become_unique_identifiers() -> None:
    data = """<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">
      <state id="Zustand_ä"><transition target="a.b"/></state>
      <state id="a.b"/><state id="a_b"/><state/>
    </scxml>""".encode()
    machine = import_scxml_bytes(data).machine
    ids = [s.id for s in machine.states]
    assert ids[0] == "Zustand__" and ids[1] == "a_b" and ids[2] == "a_b_2" and ids[3] == "State"
    assert machine.states[0].transitions[0].target == "a_b"


# ---- the whole corpus ----------------------------------------------------------------------


def test_every_corpus_file_imports_or_is_refused() -> None:
    if not CORPUS.exists():
        pytest.skip("corpus not present")
    from helpers.scxml_corpus import import_all

    outcomes = import_all(CORPUS)
    assert len(outcomes) >= 270
    for o in outcomes:
        if o.refused is not None:
            assert o.path.suffix in (".xsd", ".ascxml", ".xml"), (o.path, o.refused)
            continue
        for d in o.diagnostics:
            assert d.line is not None and d.message, (o.path, d)
    imported = [o for o in outcomes if o.refused is None]
    assert len(imported) >= 240
    assert sum(o.states for o in imported) > 1000


def test_states_the_file_does_not_place_go_beside_the_ones_it_does() -> None:
    path = CORPUS / "qt" / "namespaces1.scxml"
    if not path.exists():
        pytest.skip("corpus not present")
    result = import_scxml(path)
    one, two = result.machine.states
    assert (one.x, one.y) == (135, 218)  # 134 - 60 + 122 / 2: the box's centre
    assert two.x > one.x + 100 and two.y == one.y
    assert [d.code for d in result.diagnostics].count("scxml-layout") == 1


def test_imported_corpus_designs_export_again_or_are_refused_with_a_reason() -> None:
    if not (CORPUS / "schema" / "scxml.xsd").exists():
        pytest.skip("corpus not present")
    from lxml import etree

    from fsc.io.scxml import ScxmlExportError

    schema = etree.XMLSchema(file=str(CORPUS / "schema" / "scxml.xsd"))
    exported = 0
    for path in sorted((CORPUS / "qt").glob("*.scxml")) + sorted(
            (CORPUS / "robotics").glob("*.scxml")):
        machine = import_scxml(path).machine
        try:
            document = export_scxml(machine)
        except ScxmlExportError as exc:
            assert "cannot export to SCXML" in str(exc)
            continue
        assert schema.validate(etree.fromstring(document)), (path, schema.error_log)
        exported += 1
    assert exported >= 30


# ---- never a crash -------------------------------------------------------------------------

# States and transitions are drawn more often, so that there is something to map.
_TAGS = ("state",) * 5 + ("transition",) * 5 + (
    "parallel", "final", "history", "initial", "onentry", "onexit", "datamodel", "data", "send",
    "raise", "log", "script", "invoke", "donedata", "unknown",
    "{http://www.qt.io/2015/02/scxml-ext}editorinfo", "{urn:other}thing")
_ATTRIBUTES = ("id", "target", "event", "cond", "initial", "expr", "type", "src", "geometry",
               "{https://fsc-designer.org/ns/scxml/1}id",
               "{https://fsc-designer.org/ns/scxml/1}x",
               "{https://fsc-designer.org/ns/scxml/1}role",
               "{https://fsc-designer.org/ns/scxml/1}state")
_VALUES = ("", "A", "B", "A B", "a.b", "1", "robot.x > 1", "In('A')", "fsc.step", "actions",
           "1;2;3;4;5;6", "x;y", "nan", "'s'", "true", "_event.name", "é", "-3.5")


def _elements():
    from fsc.io.scxml import SCXML_NS

    def build(tag, attributes, children):
        name = tag if tag.startswith("{") else f"{{{SCXML_NS}}}{tag}"
        return (name, attributes, children)

    leaf = st.builds(build, st.sampled_from(_TAGS),
                     st.dictionaries(st.sampled_from(_ATTRIBUTES), st.sampled_from(_VALUES),
                                     max_size=4), st.just([]))
    return st.recursive(leaf, lambda inner: st.builds(
        build, st.sampled_from(_TAGS),
        st.dictionaries(st.sampled_from(_ATTRIBUTES), st.sampled_from(_VALUES), max_size=4),
        st.lists(inner, max_size=4)), max_leaves=25)


def _document(children) -> bytes:
    from lxml import etree

    from fsc.io.scxml import SCXML_NS

    def make(parent, node):
        tag, attributes, kids = node
        element = etree.SubElement(parent, tag)
        for key, value in attributes.items():
            element.set(key, value)
        for kid in kids:
            make(element, kid)

    root = etree.Element(f"{{{SCXML_NS}}}scxml", version="1.0")
    for child in children:
        make(root, child)
    return etree.tostring(root)


@settings(max_examples=150, deadline=None)
@given(st.lists(_elements(), max_size=5))
def test_any_scxml_imports_with_diagnostics_and_never_crashes(children) -> None:
    result = import_scxml_bytes(_document(children), file="fuzz.scxml")
    for d in result.diagnostics:
        assert d.line is not None
    ids = [s.id for s in result.machine.all_states()]
    assert len(set(ids)) == len(ids)
    tids = [t.id for _, t in result.machine.all_transitions()]
    assert all(tids) and len(set(tids)) == len(tids)
