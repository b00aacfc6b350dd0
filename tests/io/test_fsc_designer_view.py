"""Designer view data in a .fsc (a state's colour, a composite drawn collapsed, notes on the
canvas): written in FSC's own namespace only when a design has any, read back unchanged, and
left out of what the behaviour is made of (SCXML export, engine)."""

from pathlib import Path

import pytest
from lxml import etree

from fsc.errors import ModelError
from fsc.io.fsc_format import FSC_NS, read_fsc, read_fsc_bytes, save_fsc, write_fsc
from fsc.io.scxml import export_scxml
from fsc.model import Machine, Note, State, Transition

DATA = Path(__file__).parents[1] / "data"


def viewed() -> Machine:
    inner = State("Inner", 40, 80)
    outer = State("Outer", 40, 60, w=300, h=200, children=[inner], color="#aa3300",
                  collapsed=True)
    plain = State("Plain", 400, 60, color="#00ff7f",
                  transitions=[Transition("T1", target="Inner", cond="true")])
    return Machine("Viewed", [plain, outer], notes=[
        Note("Note1", "Keeps the ball\nin sight: <not> & always", 500, 300, 220, 90),
        Note("Note2", "", -100, -50)])


def test_view_data_round_trips_through_write_and_read(tmp_path) -> None:
    machine = viewed()
    save_fsc(machine, tmp_path / "viewed.fsc")
    result = read_fsc(tmp_path / "viewed.fsc")
    assert result.diagnostics == []
    assert result.machine == machine
    assert result.machine.states[1].collapsed and result.machine.states[1].color == "#aa3300"
    assert result.machine.notes[0].text == "Keeps the ball\nin sight: <not> & always"
    assert write_fsc(result.machine) == (tmp_path / "viewed.fsc").read_bytes()


def test_view_data_is_in_our_namespace() -> None:
    root = etree.fromstring(write_fsc(viewed()))
    assert root.nsmap["fsc"] == FSC_NS
    plain = root[0]
    assert plain.get(f"{{{FSC_NS}}}color") == "#00ff7f" and "color" not in plain.attrib
    assert root[1].get(f"{{{FSC_NS}}}collapsed") == "true"
    notes = root.findall(f"{{{FSC_NS}}}note")
    assert [n.get("id") for n in notes] == ["Note1", "Note2"]
    assert notes[0].get("w") == "220" and notes[1].text is None


@pytest.mark.parametrize("name", ["figure3.fsc", "nested.fsc", "flat.fsc"])
def test_files_without_view_data_write_byte_for_byte_as_before(name: str) -> None:
    data = (DATA / name).read_bytes()
    written = write_fsc(read_fsc(DATA / name).machine)
    assert FSC_NS.encode() not in written
    if name != "figure3.fsc":  # (Figure 3 as printed needs repairs)
        assert written == data


def test_scxml_export_leaves_view_data_out() -> None:
    exported = export_scxml(viewed())
    text = exported if isinstance(exported, str) else exported.decode()
    assert "Keeps the ball" not in text and "#aa3300" not in text
    assert "collapsed" not in text and "note" not in text.lower().replace("fsc:note", "")


def test_view_data_does_not_change_the_behaviour() -> None:
    plain = viewed()
    plain.notes.clear()
    for state in plain.all_states():
        state.color, state.collapsed = None, False
    assert export_scxml(viewed()) == export_scxml(plain)


def test_bad_view_data_is_ignored_with_a_warning_at_its_place() -> None:
    data = f"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" xmlns:fsc="{FSC_NS}" version="1.0">
  <state id="A" x="0" y="0" fsc:color="red" fsc:collapsed="yes"/>
  <fsc:note id="N" x="1" y="nan" w="5" h="5">hi<b/></fsc:note>
</scxml>
""".encode()
    result = read_fsc_bytes(data, file="bad.fsc")
    state = result.machine.states[0]
    assert state.color is None and not state.collapsed
    codes = [(d.code, d.line) for d in result.diagnostics]
    assert ("bad-color", 3) in codes and ("bad-flag", 3) in codes
    assert ("bad-number", 4) in codes and ("unknown-element", 4) in codes
    note = result.machine.notes[0]
    assert (note.text, note.y, note.w, note.h) == ("hi", 0.0, 60.0, 30.0)  # the least size


def test_an_unknown_attribute_in_our_namespace_is_reported() -> None:
    data = f"""<scxml xmlns="http://www.w3.org/2005/07/scxml" xmlns:fsc="{FSC_NS}">
  <state id="A" fsc:shape="round"/>
</scxml>""".encode()
    result = read_fsc_bytes(data)
    assert [d.code for d in result.diagnostics] == ["unknown-attribute"]


def test_model_edits_validate_and_return_the_old_value() -> None:
    machine = viewed()
    assert machine.set_state_color("Plain", "#ABCDEF") == "#00ff7f"
    assert machine.state("Plain").color == "#abcdef"
    with pytest.raises(ModelError, match="#rrggbb"):
        machine.set_state_color("Plain", "blue")
    with pytest.raises(ModelError, match="no child states"):
        machine.set_collapsed("Plain", True)
    assert machine.set_collapsed("Outer", False) is True
    with pytest.raises(ModelError, match="already used"):
        machine.add_note(Note("Plain"))
    assert machine.unique_id("Note1") == "Note11"  # notes take part in fresh ids
    index, note = machine.remove_note("Note1")
    machine.add_note(note, index)
    assert machine.notes[0] is note
    assert machine.set_note_box("Note1", 1, 2, 100, 50) == (500, 300, 220, 90)
    with pytest.raises(ModelError, match="at least"):
        machine.set_note_box("Note1", 1, 2, 10, 50)
    with pytest.raises(ModelError, match="U\\+0001"):
        write_fsc(Machine(notes=[Note("N", "a\x01")]))
