"""SCXML export: valid against the W3C schema, the host contract's markup, conditions in
ECMAScript, Qt Creator layout, and refusals with clear messages."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from lxml import etree

from fsc.conditions.parser import parse_condition
from fsc.conditions.translate import to_ecmascript
from fsc.io.fsc_format import read_fsc
from fsc.io.scxml import (
    FSC_NS,
    QT_NS,
    SCXML_NS,
    ScxmlExportError,
    export_scxml,
)
from fsc.model import Action, Constant, Machine, State, Transition
from fsc.platform import load_profile
from helpers.machines import random_machine

DATA = Path(__file__).parents[1] / "data"
SCHEMA_DIR = Path(__file__).parents[3] / "shared" / "corpus" / "scxml" / "schema"
NS = {"s": SCXML_NS, "fsc": FSC_NS, "qt": QT_NS}

@pytest.fixture(scope="module")
def schema() -> etree.XMLSchema:
    if not (SCHEMA_DIR / "scxml.xsd").exists():
        pytest.skip("W3C SCXML schema not in ../shared/corpus/scxml/schema")
    # scxml.xsd imports xml.xsd from w3.org; libxml2 skips that import (no network) and
    # nothing in the schema uses it.
    return etree.XMLSchema(file=str(SCHEMA_DIR / "scxml.xsd"))


def design(name: str):
    machine = read_fsc(DATA / name).machine
    profile = load_profile(machine.platform) if machine.platform else None
    return machine, profile


def striker() -> Machine:
    return Machine("Striker", [
        State("Play", 300, 300, 400, 300, actions=[Action("Watch")], children=[
            State("Search", 250, 250, actions=[Action("SearchObject"), Action("TurnHead")],
                  transitions=[Transition("Found", "Kick", "robot.ballknown and "
                                          "robot.distance < near")]),
            State("Kick", 350, 350, actions=[Action("Kick")],
                  transitions=[Transition("Done", "Search")]),
        ], transitions=[Transition("Whistle", "Idle", "robot.whistle")]),
        State("Idle", 700, 300, transitions=[Transition("Stay", None, "!robot.whistle")]),
    ], constants=[Constant("near", "0.5")])


@pytest.mark.parametrize("name", ["flat.fsc", "nested.fsc", "figure3.fsc"])
def test_test_designs_export_valid_scxml(schema, name: str) -> None:
    doc = etree.fromstring(export_scxml(*design(name)))
    schema.assertValid(doc)


def test_random_designs_export_valid_scxml(schema) -> None:
    for seed in range(40):
        doc = etree.fromstring(export_scxml(random_machine(random.Random(seed))))
        assert schema.validate(doc), (seed, schema.error_log)


def test_the_schema_catches_a_broken_document(schema) -> None:
    # The check above can fail: a transition outside a state is not SCXML.
    doc = etree.fromstring(export_scxml(striker()))
    doc.append(etree.Element(f"{{{SCXML_NS}}}transition", event="x"))
    assert not schema.validate(doc)


def test_contract_markup() -> None:
    doc = etree.fromstring(export_scxml(striker()))
    assert doc.get("datamodel") == "ecmascript"
    assert [d.get("id") for d in doc.findall("s:datamodel/s:data", NS)] == ["robot", "near"]
    # Every transition fires on fsc.step; every design transition reports itself.
    transitions = doc.findall(".//s:transition", NS)
    assert {t.get("event") for t in transitions} == {"fsc.step"}
    design = [t for t in transitions if t.get(f"{{{FSC_NS}}}role") != "actions"]
    assert [t.get(f"{{{FSC_NS}}}id") for t in design] == ["Whistle", "Found", "Done", "Stay"]
    for t in design:
        assert [s.get("event") for s in t.findall("s:send", NS)] == \
            ["fsc.transition." + t.get(f"{{{FSC_NS}}}id")]
    # Each leaf's first transition sends its whole chain's actions, outermost first.
    search = doc.find(".//s:state[@id='Search']", NS)
    first = search.find("s:transition", NS)
    assert first.get(f"{{{FSC_NS}}}role") == "actions"
    assert [s.get("event") for s in first.findall("s:send", NS)] == \
        ["fsc.action.Watch", "fsc.action.SearchObject", "fsc.action.TurnHead"]
    assert first.find("s:raise", NS).get("event") == "fsc.step.select"
    assert first.get("target") is None  # targetless: the configuration stays
    # Composite states have no actions transition: the leaf speaks for the chain.
    play = doc.find("s:state[@id='Play']", NS)
    assert all(t.get(f"{{{FSC_NS}}}role") is None for t in play.findall("s:transition", NS))
    # Targetless stays targetless, unconditional has no cond.
    stay = doc.find(".//s:transition[@fsc:id='Stay']", NS)
    assert stay.get("target") is None and stay.get("cond") == "(!robot.whistle)"
    assert doc.find(".//s:transition[@fsc:id='Done']", NS).get("cond") is None


def test_platform_constants_become_data_unless_the_design_overrides_them() -> None:
    machine, profile = design("flat.fsc")
    own = {c.id for c in machine.constants}
    names = [n for n in profile.constants if n not in own]
    if not names:
        pytest.skip("the soccer profile declares no constants of its own")
    name = names[0]
    doc = etree.fromstring(export_scxml(machine, profile))
    platform_data = doc.findall("s:datamodel/s:data[@fsc:role='platform']", NS)
    assert name in {d.get("id") for d in platform_data}
    machine.constants.append(Constant(name, "1"))
    doc = etree.fromstring(export_scxml(machine, profile))
    data = [d for d in doc.findall("s:datamodel/s:data", NS) if d.get("id") == name]
    assert len(data) == 1 and data[0].get("expr") == "1"
    assert data[0].get(f"{{{FSC_NS}}}role") is None


def test_qt_creator_geometry_is_relative_to_the_parent() -> None:
    doc = etree.fromstring(export_scxml(striker()))
    play = doc.find("s:state[@id='Play']/qt:editorinfo", NS)
    search = doc.find(".//s:state[@id='Search']/qt:editorinfo", NS)
    assert play.get("geometry") == "300;300;-200;-150;400;300"
    # Search's centre (250, 250) is (-50, -50) from Play's item position (its centre).
    x, y, rx, ry, w, h = (float(v) for v in search.get("geometry").split(";"))
    assert (x, y) == (-50, -50) and (x + 300 + rx + w / 2, y + 300 + ry + h / 2) == (250, 250)
    assert search.get("scenegeometry").split(";")[:2] == ["250", "250"]


@pytest.mark.parametrize(("text", "js"), [
    ("robot.a && !robot.b", "(robot.a && (!robot.b))"),
    ("robot.a and not robot.b or robot.c", "((robot.a && (!robot.b)) || robot.c)"),
    ("robot.x % 3 == -1", "((robot.x % 3) == (-1))"),
    ("robot.x / 2 > 1.5", "((robot.x / 2) > 1.5)"),
    ("abs(robot.x) < min(robot.y, 2) || max(1, 2) >= 2",
     "((Math.abs(robot.x) < Math.min(robot.y, 2)) || (Math.max(1, 2) >= 2))"),
    ("true != False", "(true != false)"),
    ("robot.ball.distance <= threshold", "(robot.ball.distance <= threshold)"),
])
def test_conditions_in_ecmascript(text: str, js: str) -> None:
    assert to_ecmascript(parse_condition(text)) == js


def test_export_keeps_the_condition_as_written() -> None:
    doc = etree.fromstring(export_scxml(striker()))
    found = doc.find(".//s:transition[@fsc:id='Found']", NS)
    assert found.get("cond") == "(robot.ballknown && (robot.distance < near))"
    assert found.get(f"{{{FSC_NS}}}cond") == "robot.ballknown and robot.distance < near"


def test_designs_that_cannot_run_in_ecmascript_are_refused_with_every_reason() -> None:
    machine = striker()
    machine.set_condition("Found", "std::abs(robot.x) < 2", lang="cpp")
    machine.set_condition("Done", "robot.x <")
    machine.set_condition("Stay", "mystery(robot.x)")
    with pytest.raises(ScxmlExportError) as caught:
        export_scxml(machine)
    message = str(caught.value)
    assert "transition 'Found' of state 'Search'" in message and "raw cpp" in message
    assert "transition 'Done' of state 'Kick'" in message
    assert "unknown function 'mystery'" in message


def test_raw_ecmascript_conditions_pass_verbatim() -> None:
    machine = striker()
    machine.set_condition("Found", "In('Kick') === false", lang="ecmascript")
    doc = etree.fromstring(export_scxml(machine))
    assert doc.find(".//s:transition[@fsc:id='Found']", NS).get("cond") == \
        "In('Kick') === false"


def test_constants_that_clash_with_ecmascript_are_refused() -> None:
    machine = striker()
    machine.constants.append(Constant("Math", "1"))
    with pytest.raises(ScxmlExportError, match="constant 'Math'"):
        export_scxml(machine)


def test_export_is_deterministic() -> None:
    assert export_scxml(striker()) == export_scxml(striker())



def test_platform_functions_need_an_ecmascript_spelling() -> None:
    from fsc.platform.profile import parse_profile

    text = """
name = "arena"
[robot]
x = "float"
[functions.clamp]
params = ["float"]
returns = "float"
cpp = "arena::clamp"
%s
"""
    machine = Machine("m", [State("A", transitions=[Transition("t", "A", "clamp(robot.x) > 1")])])
    with pytest.raises(ScxmlExportError, match="'clamp' has no ECMAScript spelling"):
        export_scxml(machine, parse_profile(text % ""))
    profile = parse_profile(text % 'ecmascript = "arena.clamp"')
    doc = etree.fromstring(export_scxml(machine, profile))
    assert doc.find(".//s:transition[@fsc:id='t']", NS).get("cond") == "(arena.clamp(robot.x) > 1)"
