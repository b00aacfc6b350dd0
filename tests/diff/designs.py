"""Hand-made designs for the diff tests: a base and small edits of it, as .fsc text."""

from __future__ import annotations

from fsc.io.fsc_format import read_fsc_bytes
from fsc.model import Machine

HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n'
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" '
        'initial="Search" name="Striker">\n')

BASE = HEAD + """\
  <datamodel>
    <data id="threshold" expr="0.3"/>
  </datamodel>
  <state id="Search" x="100" y="100">
    <transition id="SeenT" event="" cond="robot.ballknown" target="GoTo"/>
    <action id="SearchObject"/>
  </state>
  <state id="GoTo" x="300" y="100">
    <transition id="LostT" event="" cond="!robot.ballknown" target="Search"/>
    <transition id="CloseT" event="" cond="robot.ball.distance &lt; threshold" target="Kick"/>
    <action id="GoToPose"/>
  </state>
  <state id="Kick" x="500" y="100">
    <transition id="DoneT" event="" cond="!robot.ballknown" target="Search"/>
    <action id="Kick"/>
  </state>
</scxml>
"""


def edit(old: str, new: str, text: str = BASE) -> str:
    """``text`` with ``old`` replaced once (it must be there)."""
    assert text.count(old) == 1, old
    return text.replace(old, new)


def machine(text: str) -> Machine:
    return read_fsc_bytes(text.encode("utf-8")).machine
