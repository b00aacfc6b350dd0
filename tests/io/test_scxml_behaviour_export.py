"""SPEC section 8 in the SCXML export and import: the markup of time, parameters, includes and
the decide-act order stays W3C-valid, reads back into the design it came from, leaves designs
without section 8 exactly as they were exported before, and refuses what cannot run."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

from fsc.io.fsc_format import read_fsc, read_fsc_bytes
from fsc.io.scxml import FSC_NS, QT_NS, SCXML_NS, ScxmlExportError, export_scxml, import_scxml_bytes
from fsc.model import Action, Machine, Param, State, Transition
from fsc.platform import load_profile
from helpers.behaviour_machines import behaviour_case

TESTS = Path(__file__).parents[1]
BEHAVIOUR = TESTS / "data" / "behaviour"
SCHEMA_DIR = TESTS.parents[1] / "shared" / "corpus" / "scxml" / "schema"
NS = {"s": SCXML_NS, "fsc": FSC_NS, "qt": QT_NS}
DESIGNS = sorted(BEHAVIOUR.glob("*.fsc"))


@pytest.fixture(scope="module")
def schema() -> etree.XMLSchema:
    if not (SCHEMA_DIR / "scxml.xsd").exists():
        pytest.skip("W3C SCXML schema not in ../shared/corpus/scxml/schema")
    return etree.XMLSchema(file=str(SCHEMA_DIR / "scxml.xsd"))


def load(path: Path):
    machine = read_fsc(path).machine
    profile = load_profile(machine.platform, design_path=path) if machine.platform else None
    return machine, profile


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.stem)
def test_behaviour_designs_export_valid_scxml_and_read_back_equal(schema, path: Path) -> None:
    machine, profile = load(path)
    data = export_scxml(machine, profile, design_path=path)
    schema.assertValid(etree.fromstring(data))
    back = import_scxml_bytes(data)
    assert back.machine == machine
    assert not [d for d in back.diagnostics if d.is_error or d.severity.name == "WARNING"]


@pytest.mark.parametrize("name", ["flat.fsc", "nested.fsc", "figure3.fsc", "deep_nesting.fsc"])
def test_a_design_without_section_8_gets_none_of_its_markup(name: str) -> None:
    path = TESTS / "data" / name
    machine, profile = load(path)
    doc = etree.fromstring(export_scxml(machine, profile, design_path=path))
    assert doc.findall(".//s:onentry", NS) == [] and doc.findall(".//s:assign", NS) == []
    assert not [d for d in doc.findall("s:datamodel/s:data", NS) if d.get("id").startswith("fsc_")]
    assert {k for e in doc.iter() for k in e.attrib} & {
        f"{{{FSC_NS}}}{a}" for a in ("period", "order", "src", "type")} == set()


def test_state_time_reads_the_holding_states_clock() -> None:
    path = BEHAVIOUR / "ancestor_time.fsc"
    doc = etree.fromstring(export_scxml(*load(path), design_path=path))
    assert doc.get(f"{{{FSC_NS}}}period") == "0.01"
    timeout = doc.find(".//s:transition[@fsc:id='TimeoutT']", NS)
    assert timeout.get("cond") == "((fsc_now - fsc_t_Play) >= 0.045)"
    # Play's entry step is set when it is entered, its time when that step begins (the host
    # has given fsc_now by then): in the first transition of each of its leaves
    assert [a.get("expr") for a in doc.findall("s:state[@id='Play']/s:onentry/s:assign", NS)] \
        == ["fsc_k + 1"]
    first = doc.find(".//s:state[@id='Seek']/s:transition", NS)
    assert [(c.tag.split("}")[1], c.get("cond") or c.get("location")) for c in first] == [
        ("assign", "fsc_k"), ("if", "fsc_e_Play == fsc_k"), ("send", None),
        ("raise", None)]


def test_a_transition_to_a_descendant_keeps_its_source_entered() -> None:
    """SCXML exits and re-enters the source of an external transition to its own
    descendant; SPEC section 2 does not, which state.time can now tell apart."""
    machine = Machine("m", [State("P", w=300, h=200, children=[State("A"), State("B")],
                                  transitions=[Transition("Down", "B", "state.steps == 2"),
                                               Transition("Self", "P", "state.steps > 5")])])
    doc = etree.fromstring(export_scxml(machine))
    assert doc.find(".//s:transition[@fsc:id='Down']", NS).get("type") == "internal"
    assert doc.find(".//s:transition[@fsc:id='Self']", NS).get("type") is None


def test_arguments_are_params_of_the_action_send_with_their_types() -> None:
    path = BEHAVIOUR / "params_declared.fsc"
    machine, profile = load(path)
    doc = etree.fromstring(export_scxml(machine, profile, design_path=path))
    hit = doc.find(".//s:state[@id='Hit']/s:transition[@fsc:role='actions']", NS)
    walk = hit.findall("s:send", NS)[1]
    assert walk.get("event") == "fsc.action.Walk"
    # the profile's declaration order, defaults filled in and marked, every type said
    assert [(p.get("name"), p.get("expr"), p.get(f"{{{FSC_NS}}}type"),
             p.get(f"{{{FSC_NS}}}default")) for p in walk.findall("s:param", NS)] == [
        ("x", "0", "float", None), ("y", "0", "float", "true"),
        ("speed", "0.5", "float", "true")]
    aim = doc.find(".//s:state[@id='Aim']/s:transition[@fsc:role='actions']/s:send", NS)
    assert [(p.get("name"), p.get("expr")) for p in aim.findall("s:param", NS)] == [
        ("x", "robot.bx"), ("y", "0"), ("speed", "1")]


def test_decide_act_selects_first_then_acts() -> None:
    path = BEHAVIOUR / "decide_act.fsc"
    doc = etree.fromstring(export_scxml(*load(path), design_path=path))
    assert doc.get(f"{{{FSC_NS}}}order") == "decide-act"
    start = doc.find("s:state[@id='Start']", NS)
    roles = [(t.get(f"{{{FSC_NS}}}role") or t.get(f"{{{FSC_NS}}}id"), t.get("event"))
             for t in start.findall("s:transition", NS)]
    assert roles == [("select", "fsc.step"), ("actions", "fsc.step.act"),
                     ("GoT", "fsc.step"), ("idle", "fsc.step.select")]
    go = start.find("s:transition[@fsc:id='GoT']", NS)
    assert [c.get("event") for c in go] == ["fsc.transition.GoT", "fsc.step.act"]


def test_an_include_is_exported_flattened_with_full_ids() -> None:
    path = BEHAVIOUR / "nested_outer.fsc"
    doc = etree.fromstring(export_scxml(*load(path), design_path=path))
    ids = [s.get("id") for s in doc.iter(f"{{{SCXML_NS}}}state")]
    assert ids == ["Match", "Match.Play", "Match.Fallen", "Match.Fallen.Rise",
                   "Match.Fallen.Settle"]
    assert doc.find("s:state", NS).get(f"{{{FSC_NS}}}src") == "nested_half.fsc"
    # the include's contents are the other file's: only the design's own include is marked
    fallen = doc.find(".//s:state[@id='Match.Fallen']", NS)
    assert fallen.get(f"{{{FSC_NS}}}src") is None
    # each design sees its own constants: settle is 5 in Half (the override 2 is getup.fsc's)
    back = fallen.find("s:transition[@fsc:id='Match.BackT']", NS)
    assert "> 5)" in back.get("cond")


def test_what_cannot_run_is_refused_with_every_reason(tmp_path: Path) -> None:
    profile = load_profile("clock.platform.toml", design_path=BEHAVIOUR / "x.fsc")
    machine = Machine("m", [
        State("A", actions=[Action("Walk", [Param("speed", "0.5")])],
              transitions=[Transition("T", None, "state.time > 1")]),
        State("B", src="missing.fsc")],
        constants=[])
    machine.constants = read_fsc_bytes(
        b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"><datamodel>'
        b'<data id="fsc_k" expr="1"/></datamodel><state id="Z"/></scxml>').machine.constants
    with pytest.raises(ScxmlExportError) as refused:
        export_scxml(machine, profile, design_path=tmp_path / "m.fsc")
    message = str(refused.value)
    assert "action 'Walk' of state 'A': parameter 'x' has no value and no default" in message
    assert "constant 'fsc_k': the name is reserved" in message
    assert "missing.fsc" in message


def test_arguments_without_a_platform_round_trip_as_written() -> None:
    machine = Machine("m", [State("A", actions=[
        Action("Go", [Param("speed", "robot.v * 2"), Param("far", "state.steps > 3")]),
        Action("Stop")])], order="act-decide")
    data = export_scxml(machine)
    doc = etree.fromstring(data)
    params = doc.findall(".//s:send[@event='fsc.action.Go']/s:param", NS)
    assert [(p.get("name"), p.get("expr"), p.get(f"{{{FSC_NS}}}expr"),
             p.get(f"{{{FSC_NS}}}type")) for p in params] == [
        ("speed", "(robot.v * 2)", "robot.v * 2", None),
        ("far", "((fsc_k - fsc_e_A) > 3)", "state.steps > 3", "bool")]
    assert import_scxml_bytes(data).machine == machine


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31))
def test_random_behaviour_designs_read_back_equal_and_stay_valid(schema, seed: int) -> None:
    """Arguments in any order (given or defaulted), both step orders, clocks on every kind of
    state: the import gives back the design the export was made from."""
    case = behaviour_case(seed, steps=1)
    data = export_scxml(case.machine, case.profile)
    assert schema.validate(etree.fromstring(data)), (seed, schema.error_log)
    assert import_scxml_bytes(data).machine == case.machine
