"""A composite whose children a file places on its title bar: drawn with its title above
them (the box grows upwards), never with a child over its name; the children stay where the
file has them."""

from __future__ import annotations

from PySide6.QtCore import QRectF

from fsc.designer.items import TITLE_H

CROWDED = b"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Play">
  <state id="Play" x="0" y="0" w="400" h="240">
    <state id="Kickoff" x="-100" y="-110"/>
    <state id="Attack" x="90" y="20"/>
  </state>
  <state id="Rest" x="500" y="0"/>
</scxml>
"""


def test_children_on_a_title_bar_are_drawn_below_the_title(make_window, tmp_path):
    path = tmp_path / "crowded.fsc"
    path.write_bytes(CROWDED)
    window = make_window(path)
    scene = window.scene
    play = scene.state_rect("Play")
    title = QRectF(play.left(), play.top(), play.width(), TITLE_H)
    kickoff = scene.state_rect("Kickoff")
    # the file's box would put the title over Kickoff (its top is at y = -120)
    assert kickoff.top() < -120 + TITLE_H
    assert not title.intersects(kickoff) and not title.intersects(scene.state_rect("Attack"))
    assert play.contains(kickoff) and play.bottom() == 120  # grown upwards only
    assert kickoff.center().x() == -100 and kickoff.center().y() == -110  # where the file is
    window.view.centerOn(play.center())
    window.view.viewport().grab().save(str(tmp_path / "title_bar.png"))
    # the children can still be picked up where they are drawn, and the title renamed
    assert scene.state_item_at(kickoff.center()).element_id == "Kickoff"
    assert scene.state_item_at(title.center()).element_id == "Play"
