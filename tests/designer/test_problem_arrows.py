"""An arrow whose transition has an error is drawn as a wavy red line (as under a misspelt
word), so the problem shows without colour too; fixed, it is straight again."""

from __future__ import annotations

from PySide6.QtCore import QLineF, QPointF

from fsc.designer.items import ERROR_MARK, WAVE_HEIGHT, wavy


def red_rows(window, x: float, y0: float, y1: float) -> set[int]:
    """The viewport rows where the column at scene x shows the error colour."""
    image = window.view.viewport().grab().toImage()
    column = window.view.mapFromScene(QPointF(x, 0)).x()
    top = window.view.mapFromScene(QPointF(0, y0)).y()
    bottom = window.view.mapFromScene(QPointF(0, y1)).y()
    return {y for y in range(top, bottom) for dx in (-1, 0, 1)
            if image.pixelColor(column + dx, y).red() > 150
            and image.pixelColor(column + dx, y).green() < 90}


def test_an_erroneous_transition_is_a_wavy_red_arrow(window, qtbot, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(500, 0, state_id="B")
    doc.add_state(0, 200, state_id="C")
    doc.add_state(500, 200, state_id="D")
    doc.add_transition("A", "B", "robot.b0 &&", transition_id="Broken")
    doc.add_transition("C", "D", "robot.b1", transition_id="Fine")
    doc.add_transition("D", "C", "robot.b2", transition_id="Back")
    scene = window.scene
    broken = scene.transition_items["Broken"]
    qtbot.waitUntil(lambda: any(d.severity == "error" for d in broken.marks), timeout=8000)
    window.view.centerOn(250, 100)
    window.view.viewport().grab().save(str(tmp_path / "wavy.png"))
    assert broken._wavy is not None  # painted as a wave
    # the wave swings to both sides of the straight line between the boxes
    line = broken.path()
    ys = {round(line.pointAtPercent(t).y(), 3) for t in (0.1, 0.5, 0.9)}
    assert ys == {0.0}
    swing = [p.y for p in (broken._wavy.elementAt(i) for i in
                           range(broken._wavy.elementCount()))]
    assert max(swing) > WAVE_HEIGHT * 0.9 and min(swing) < -WAVE_HEIGHT * 0.9
    # on the screen: at several places along it the red line is off the centre line
    off = [rows for x in (120, 170, 220, 330) if (rows := red_rows(window, x, -12, 12))]
    centre = window.view.mapFromScene(QPointF(0, 0)).y()
    assert len(off) >= 3 and any(min(r) < centre - 1 or max(r) > centre + 1 for r in off)
    assert scene.transition_items["Fine"]._wavy is None  # no error: a plain arrow
    doc.set_condition("Broken", "robot.b0")
    qtbot.waitUntil(lambda: not broken.marks, timeout=8000)
    window.view.viewport().grab()
    assert all(abs(r - centre) <= 2 for x in (120, 220) for r in red_rows(window, x, -12, 12))


def test_the_wave_follows_a_curve_and_keeps_its_ends():
    from PySide6.QtGui import QPainterPath

    path = QPainterPath(QPointF(0, 0))
    path.quadTo(QPointF(100, 80), QPointF(200, 0))
    waved = wavy(path, end_gap=10.0)
    first = waved.elementAt(0)
    last = waved.elementAt(waved.elementCount() - 1)
    assert QLineF(QPointF(first.x, first.y), path.pointAtPercent(0)).length() < 1e-6
    assert QLineF(QPointF(last.x, last.y), path.pointAtPercent(1)).length() < 1e-6
    # every point is within the wave's height of the curve
    for i in range(waved.elementCount()):
        e = waved.elementAt(i)
        nearest = min(QLineF(QPointF(e.x, e.y), path.pointAtPercent(t / 200)).length()
                      for t in range(201))
        assert nearest <= WAVE_HEIGHT + 0.5
    assert ERROR_MARK.name() == "#c62828"
