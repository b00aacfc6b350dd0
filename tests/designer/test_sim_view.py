"""The live simulator view: the pitch keeps its shape and the legend under it wraps in a
narrow dock instead of running off its edge (every state's name stays readable)."""

from __future__ import annotations

from fsc.designer.sim_view import SimView, legend_html
from fsc.sim.frame import Frame, PathPoint, PlayerTrack

STATES = ["SearchBallState", "GoToBallState", "KickState", "DribbleState", "ShootState"]


def frame(**kw) -> Frame:
    base = dict(title="Striker · seed 1", half_length=4.5, half_width=3.0, field_x=4.5,
                field_y=3.0, goal_half_width=0.8, goal_depth=0.5, time=1.5, goals_for=1,
                goals_against=0, states=STATES, state="KickState",
                robot_path=[PathPoint(0.0, 0.0, "SearchBallState"),
                            PathPoint(0.5, 0.2, "KickState")])
    base.update(kw)
    return Frame(**base)


def test_the_legend_wraps_in_a_narrow_view_and_names_every_state(qtbot, tmp_path):
    view = SimView()
    qtbot.addWidget(view)
    view.resize(260, 300)
    view.show()
    qtbot.waitExposed(view)
    view.update_frame(frame())
    qtbot.waitUntil(lambda: view.legend.isVisible(), timeout=5_000)
    text = view.legend.text()
    for state in STATES:
        assert state in text
    assert "KickState&nbsp;◀" in text  # the current state is marked
    one_line = view.legend.fontMetrics().height()
    # several lines, all inside the view (nothing cut off at its right or bottom)
    assert view.legend.heightForWidth(view.width()) > 3 * one_line
    assert view.legend.geometry().bottom() <= view.height()
    assert view.legend.width() <= view.width()
    view.grab().save(str(tmp_path / "narrow-sim-view.png"))


def test_a_team_has_a_legend_line_per_controller():
    players = [PlayerTrack("home1", "home", "striker", states=STATES[:2], state=STATES[0]),
               PlayerTrack("home2", "home", "keeper", states=STATES[2:4], state=STATES[3]),
               PlayerTrack("away1", "away", "baseline")]
    text = legend_html(frame(players=players))
    lines = text.split("<br>")
    assert len(lines) == 4
    assert "home1 striker" in lines[1] and "SearchBallState&nbsp;◀" in lines[1]
    assert "home2 keeper" in lines[2] and "DribbleState&nbsp;◀" in lines[2]
    assert "away1 baseline" in lines[3]
