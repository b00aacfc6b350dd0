"""The top-down picture of a team episode: every player, each coloured by its own controller's
state, and a legend row per controller (drawn without a display or MuJoCo)."""

from __future__ import annotations

from PySide6 import QtGui

from fsc.sim.frame import Frame, PathPoint, PlayerTrack, state_colour
from fsc.sim.picture import LEGEND_H, legend_height, save_png

WIDTH = 640


def team_frame() -> Frame:
    f = Frame(half_length=32.0, half_width=24.0, field_x=28.0, field_y=20.0,
              goal_half_width=6.0, goal_depth=4.0, title="team")
    striker = PlayerTrack("home1", "home", "Striker", ["SearchState", "KickState"])
    striker.path = [PathPoint(-20.0 + i, 10.0, "SearchState") for i in range(8)]
    striker.path += [PathPoint(-12.0 + i, 10.0, "KickState") for i in range(8)]
    keeper = PlayerTrack("home2", "home", "Keeper", ["GuardState", "SearchState"])
    keeper.path = [PathPoint(-24.0, -10.0 + i, "GuardState") for i in range(8)]
    still = PlayerTrack("away1", "away", "still")
    still.path = [PathPoint(15.0, 0.0), PathPoint(15.0, 0.0)]
    baseline = PlayerTrack("away2", "away", "baseline")
    baseline.path = [PathPoint(20.0 - i, -12.0) for i in range(8)]
    for track in (striker, keeper):
        track.state = track.path[-1].state
    f.players = [striker, keeper, still, baseline]
    f.states = ["SearchState", "KickState", "GuardState"]  # shared names share a colour
    f.ball_path = [PathPoint(0.0, 0.0), PathPoint(1.0, 1.0)]
    return f


def pixel(image: QtGui.QImage, frame: Frame, x: float, y: float) -> QtGui.QColor:
    """The picture's colour at pitch point (x, y) (the painter's own mapping)."""
    pitch_h = image.height() - legend_height(frame)
    scale = min((WIDTH - 16) / (2 * frame.half_length), (pitch_h - 16) / (2 * frame.half_width))
    return image.pixelColor(round(WIDTH / 2 + x * scale), round(pitch_h / 2 - y * scale))


def near(colour: QtGui.QColor, name: str) -> bool:
    want = QtGui.QColor(name)
    return (abs(colour.red() - want.red()) + abs(colour.green() - want.green())
            + abs(colour.blue() - want.blue())) < 30


def test_each_players_path_is_coloured_by_its_own_controllers_state(tmp_path):
    f = team_frame()
    image = QtGui.QImage(str(save_png(f, tmp_path / "team.png", width=WIDTH)))
    assert not image.isNull()
    assert legend_height(f) == 3 * LEGEND_H  # a head row, then one per controller
    assert image.height() == round(WIDTH * 24 / 32) + 3 * LEGEND_H
    assert near(pixel(image, f, -17.0, 10.0), state_colour(f, "SearchState"))
    assert near(pixel(image, f, -8.0, 10.0), state_colour(f, "KickState"))
    assert near(pixel(image, f, -24.0, -6.0), state_colour(f, "GuardState"))
    # a player disc is filled with its current state's colour (beside its shirt number)
    assert near(pixel(image, f, -5.0 - 0.35, 10.0), state_colour(f, "KickState"))
    assert near(pixel(image, f, -24.0 - 0.35, -3.0), state_colour(f, "GuardState"))


def test_a_team_frame_copies_its_players_apart():
    f = team_frame()
    snapshot = f.copy()
    f.players[0].path.append(PathPoint(0.0, 0.0, "SearchState"))
    f.players[0].state = "SearchState"
    assert len(snapshot.players[0].path) == 16
    assert snapshot.players[0].state == "KickState"
    assert [p.number for p in snapshot.players] == ["1", "2", "1", "2"]
