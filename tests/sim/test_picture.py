"""Top-down pictures and the live view: paths coloured by state, drawn without a display."""

from __future__ import annotations

from PySide6 import QtGui

from fsc.sim.frame import Frame, PathPoint, state_colour
from fsc.sim.picture import LEGEND_H, save_png


def frame() -> Frame:
    f = Frame(half_length=32.0, half_width=24.0, field_x=28.0, field_y=20.0,
              goal_half_width=6.0, goal_depth=4.0,
              states=["SearchBallState", "GoToBallState", "KickState"], title="test")
    # The robot searches on the left half, then walks to the right: never kicks.
    f.robot_path = [PathPoint(-20.0 + i, -10.0, "SearchBallState") for i in range(10)]
    f.robot_path += [PathPoint(-10.0 + 2 * i, -10.0 + i, "GoToBallState") for i in range(10)]
    f.ball_path = [PathPoint(10.0, 0.0), PathPoint(11.0, 1.0)]
    f.opponent_path = [PathPoint(-5.0, 5.0)]
    f.state = "GoToBallState"
    return f


def colour_count(image: QtGui.QImage, colour: str, rows: range) -> int:
    want = QtGui.QColor(colour)
    n = 0
    for y in rows:
        for x in range(0, image.width(), 2):
            c = image.pixelColor(x, y)
            if (abs(c.red() - want.red()) + abs(c.green() - want.green())
                    + abs(c.blue() - want.blue())) < 12:
                n += 1
    return n


def test_png_has_the_pitch_shape_and_colours_the_path_by_state(tmp_path):
    f = frame()
    out = save_png(f, tmp_path / "episode.png", width=400)
    image = QtGui.QImage(str(out))
    assert not image.isNull()
    assert image.width() == 400
    assert image.height() == round(400 * 24 / 32) + LEGEND_H
    pitch = range(0, image.height() - LEGEND_H)
    assert colour_count(image, state_colour(f, "SearchBallState"), pitch) > 10
    assert colour_count(image, state_colour(f, "GoToBallState"), pitch) > 10
    assert colour_count(image, state_colour(f, "KickState"), pitch) == 0  # never active


def test_unwritable_picture_is_a_clear_error(tmp_path):
    import pytest

    from fsc.errors import FscError

    with pytest.raises(FscError, match="could not write"):
        save_png(frame(), tmp_path / "no-such-folder" / "x.png")


def test_sim_view_draws_the_frame_it_is_given(qtbot):
    from fsc.designer.sim_view import SimView

    view = SimView()
    qtbot.addWidget(view)
    view.resize(400, 300 + LEGEND_H)
    empty = view.grab().toImage()
    f = frame()
    view.update_frame(f)
    assert view.frame is f
    drawn = view.grab().toImage()
    pitch = range(0, drawn.height() - LEGEND_H)
    go = state_colour(f, "GoToBallState")
    assert colour_count(empty, go, pitch) == 0
    assert colour_count(drawn, go, pitch) > 10
    assert "GoToBallState" in view.toolTip()


def test_paths_are_not_joined_across_a_reset():
    from fsc.sim.picture import _runs

    points = [PathPoint(0.0, 0.0), PathPoint(0.3, 0.0), PathPoint(20.0, 5.0),
              PathPoint(20.3, 5.0), PathPoint(-9.0, 0.0)]
    runs = [[(p.x, p.y) for p in run] for run in _runs(points)]
    assert runs == [[(0.0, 0.0), (0.3, 0.0)], [(20.0, 5.0), (20.3, 5.0)]]
