"""Top-down pictures of a soccer episode: field, goals, the ball's path and the robot's path
coloured by the design's active state. A team frame (:attr:`Frame.players`) shows every
player: each path coloured by its own controller's state (a player without a design dashed in
its team's colour), each player a disc in its current state's colour ringed in its team's, with
its shirt number, and a legend row per controller.

:func:`paint_frame` draws a :class:`~fsc.sim.frame.Frame` with any ``QPainter`` (the designer's
live view paints a widget with it); :func:`save_png` paints a ``QImage`` and writes a PNG. Qt is
imported only here and only when drawing, and no display is needed: without one the offscreen
platform is used.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from fsc.errors import FscError
from fsc.raster import gui_application
from fsc.sim.frame import Frame, state_colour

GRASS = "#3f8f3f"
GRASS_DARK = "#357a35"
LINE = "#f4f4f4"
HOME = "#2a6fdb"  # dm-control's home team is blue, attacks +x
AWAY = "#d23c3c"
BALL = "#ffffff"
LEGEND_H = 34


def _qt():
    from PySide6 import QtCore, QtGui

    return QtCore, QtGui


def paint_frame(painter, frame: Frame, width: int, height: int, *, legend: bool = True) -> None:
    """Draw ``frame`` into the rectangle (0, 0, width, height) of ``painter``'s device; with
    ``legend`` False the pitch takes it all (a live view shows its legend as widgets that wrap
    in a narrow window)."""
    QtCore, QtGui = _qt()
    painter.save()
    painter.setRenderHint(QtGui.QPainter.RenderHint.Antialiasing, True)
    painter.fillRect(QtCore.QRectF(0, 0, width, height), QtGui.QColor("#202020"))

    pitch_h = max(1.0, height - (legend_height(frame) if legend else 0))
    margin = 8.0
    span_x = 2.0 * frame.half_length
    span_y = 2.0 * frame.half_width
    scale = min((width - 2 * margin) / span_x, (pitch_h - 2 * margin) / span_y)
    cx, cy = width / 2.0, pitch_h / 2.0

    def pt(x: float, y: float):
        # World y points up on the picture.
        return QtCore.QPointF(cx + x * scale, cy - y * scale)

    def rect(x0: float, y0: float, x1: float, y1: float):
        return QtCore.QRectF(pt(x0, y1), pt(x1, y0))

    # Grass with mowing stripes, walls, field lines.
    painter.fillRect(rect(-frame.half_length, -frame.half_width, frame.half_length,
                          frame.half_width), QtGui.QColor(GRASS))
    stripes = 12
    stripe_w = span_x / stripes
    for i in range(0, stripes, 2):
        x0 = -frame.half_length + i * stripe_w
        painter.fillRect(rect(x0, -frame.half_width, x0 + stripe_w, frame.half_width),
                         QtGui.QColor(GRASS_DARK))
    pen = QtGui.QPen(QtGui.QColor(LINE), max(1.5, scale * 0.15))
    painter.setPen(pen)
    painter.setBrush(QtCore.Qt.BrushStyle.NoBrush)
    painter.drawRect(rect(-frame.field_x, -frame.field_y, frame.field_x, frame.field_y))
    painter.drawLine(pt(0, -frame.field_y), pt(0, frame.field_y))
    radius = min(frame.field_x, frame.field_y) * 0.2
    painter.drawEllipse(pt(0, 0), radius * scale, radius * scale)

    # Goals: home (the design defends it) at -x, away (it attacks) at +x.
    for sign, colour in ((-1.0, HOME), (1.0, AWAY)):
        front = sign * frame.field_x
        back = sign * (frame.field_x + frame.goal_depth)
        goal = rect(min(front, back), -frame.goal_half_width, max(front, back),
                    frame.goal_half_width)
        painter.setPen(QtGui.QPen(QtGui.QColor(colour), max(2.0, scale * 0.25)))
        fill = QtGui.QColor(colour)
        fill.setAlpha(70)
        painter.setBrush(fill)
        painter.drawRect(goal)

    def polyline(points, colour: str, width_m: float, dashed: bool = False, min_px=1.0):
        p = QtGui.QPen(QtGui.QColor(colour), max(min_px, width_m * scale))
        p.setCapStyle(QtCore.Qt.PenCapStyle.RoundCap)
        if dashed:
            p.setStyle(QtCore.Qt.PenStyle.DashLine)
        painter.setPen(p)
        for run in _runs(points):
            painter.drawPolyline(QtGui.QPolygonF([pt(q.x, q.y) for q in run]))

    def marker(x: float, y: float, theta: float | None, colour: str, r_m: float):
        painter.setPen(QtGui.QPen(QtGui.QColor("#111111"), 1.5))
        painter.setBrush(QtGui.QColor(colour))
        r = max(3.0, r_m * scale)
        painter.drawEllipse(pt(x, y), r, r)
        if theta is not None:
            painter.setPen(QtGui.QPen(QtGui.QColor("#111111"), 2.0))
            tip = pt(x + math.cos(theta) * r_m * 2.2, y + math.sin(theta) * r_m * 2.2)
            painter.drawLine(pt(x, y), tip)

    if frame.players:
        _paint_players(painter, frame, pt, polyline, scale)
        if legend:
            _legend(painter, frame, width, pitch_h)
        painter.restore()
        return
    polyline(frame.opponent_path, AWAY, 0.12, dashed=True)
    # The robot's path, one run of segments per stretch in the same state.
    path = frame.robot_path
    start = 0
    for i in range(1, len(path) + 1):
        if i == len(path) or path[i].state != path[start].state:
            segment = path[start:min(i + 1, len(path))]
            polyline(segment, state_colour(frame, path[start].state), 0.3, min_px=3.0)
            start = i
    # The ball over the robot (it mostly rolls just ahead of it), and a ring where each run of
    # the robot's path starts (kick-off, and again after each goal).
    polyline(frame.ball_path, BALL, 0.1, dashed=True)
    for run in _runs(path):
        painter.setPen(QtGui.QPen(QtGui.QColor(HOME), 2.0))
        painter.setBrush(QtCore.Qt.BrushStyle.NoBrush)
        r = max(4.0, 0.6 * scale)
        painter.drawEllipse(pt(run[0].x, run[0].y), r, r)
    if frame.opponent_path:
        last = frame.opponent_path[-1]
        marker(last.x, last.y, frame.opponent_theta, AWAY, 0.5)
    if frame.ball_path:
        last = frame.ball_path[-1]
        marker(last.x, last.y, None, BALL, 0.35)
    if path:
        last = path[-1]
        marker(last.x, last.y, frame.robot_theta, HOME, 0.5)

    if legend:
        _legend(painter, frame, width, pitch_h)
    painter.restore()


def _state_runs(path):
    """``path`` cut into runs of points in the same state (each run ends on the next run's
    first point, so the line is unbroken)."""
    start = 0
    for i in range(1, len(path) + 1):
        if i == len(path) or path[i].state != path[start].state:
            yield path[start].state, path[start:min(i + 1, len(path))]
            start = i


def _paint_players(painter, frame: Frame, pt, polyline, scale: float) -> None:
    """Every player of a team frame: paths, then the ball, then the players on top."""
    QtCore, QtGui = _qt()
    for track in frame.players:
        team = HOME if track.team == "home" else AWAY
        if not track.states:  # no controller: a dashed line in the team's colour
            polyline(track.path, team, 0.12, dashed=True)
            continue
        for state, run in _state_runs(track.path):
            polyline(run, state_colour(frame, state), 0.22, min_px=2.5)
    polyline(frame.ball_path, BALL, 0.1, dashed=True)
    if frame.ball_path:
        last = frame.ball_path[-1]
        painter.setPen(QtGui.QPen(QtGui.QColor("#111111"), 1.5))
        painter.setBrush(QtGui.QColor(BALL))
        r = max(3.0, 0.35 * scale)
        painter.drawEllipse(pt(last.x, last.y), r, r)
    font = painter.font()
    for track in frame.players:
        if not track.path:
            continue
        last = track.path[-1]
        team = QtGui.QColor(HOME if track.team == "home" else AWAY)
        fill = QtGui.QColor(state_colour(frame, track.state) if track.states else team)
        r = max(7.0, 0.55 * scale)
        centre = pt(last.x, last.y)
        painter.setPen(QtGui.QPen(QtGui.QColor("#111111"), 2.0))
        tip = pt(last.x + math.cos(track.theta) * 1.3, last.y + math.sin(track.theta) * 1.3)
        painter.drawLine(centre, tip)
        painter.setPen(QtGui.QPen(team, max(2.0, r * 0.25)))
        painter.setBrush(fill)
        painter.drawEllipse(centre, r, r)
        font.setPixelSize(max(8, int(r * 1.1)))
        font.setBold(True)
        painter.setFont(font)
        painter.setPen(QtGui.QColor("#111111" if fill.lightness() > 140 else "#ffffff"))
        painter.drawText(QtCore.QRectF(centre.x() - r, centre.y() - r, 2 * r, 2 * r),
                         QtCore.Qt.AlignmentFlag.AlignCenter, track.number)
    font.setBold(False)
    painter.setFont(font)


def legend_height(frame: Frame) -> int:
    """Pixels under the pitch for the legend: one row, plus one per controller of a team."""
    return LEGEND_H * (1 + sum(1 for p in frame.players if p.states))


JUMP = 2.5
"""Metres between two path points (0.1 s apart) that no robot or ball covers: the simulator
placed it anew (after a goal, or a throw-in), so the path is not joined across."""


def _runs(points):
    """``points`` cut where they jump; runs of fewer than two points are dropped."""
    run = []
    for q in points:
        if run and math.dist((run[-1].x, run[-1].y), (q.x, q.y)) > JUMP:
            if len(run) > 1:
                yield run
            run = []
        run.append(q)
    if len(run) > 1:
        yield run


def _legend(painter, frame: Frame, width: int, top: float) -> None:
    QtCore, QtGui = _qt()
    font = painter.font()
    font.setPixelSize(14)
    painter.setFont(font)
    metrics = QtGui.QFontMetrics(font)
    y = top + LEGEND_H / 2.0
    x = 10.0
    painter.setPen(QtGui.QColor("#f0f0f0"))
    head = f"{frame.title}   {frame.goals_for}:{frame.goals_against}   t={frame.time:.1f} s"
    painter.drawText(QtCore.QPointF(x, y + 5), head)
    if frame.players:
        # the team rings, then each player without a controller (dashed in its colour)
        x += metrics.horizontalAdvance(head) + 24
        keys = [("home", HOME, False), ("away", AWAY, False)]
        keys += [(f"{p.key} {p.label}", HOME if p.team == "home" else AWAY, True)
                 for p in frame.players if not p.states]
        for label, colour, dashed in keys:
            pen = QtGui.QPen(QtGui.QColor(colour), 3.0)
            if dashed:
                pen.setStyle(QtCore.Qt.PenStyle.DashLine)
                painter.setPen(pen)
                painter.drawLine(QtCore.QPointF(x, y), QtCore.QPointF(x + 22, y))
            else:
                painter.setPen(pen)
                painter.setBrush(QtCore.Qt.BrushStyle.NoBrush)
                painter.drawEllipse(QtCore.QPointF(x + 11, y), 6.0, 6.0)
            painter.setPen(QtGui.QColor("#f0f0f0"))
            painter.drawText(QtCore.QPointF(x + 28, y + 5), label)
            x += 28 + metrics.horizontalAdvance(label) + 18
        rows = [p for p in frame.players if p.states]
        font.setPixelSize(12)  # a row per controller: smaller, so a design's states fit
        painter.setFont(font)
        metrics = QtGui.QFontMetrics(font)
        for row, track in enumerate(rows, 1):
            _legend_row(painter, frame, metrics, f"{track.key} {track.label}:", track.states,
                        track.state, 10.0, y + row * LEGEND_H, width)
        return
    x += metrics.horizontalAdvance(head) + 24
    _legend_row(painter, frame, metrics, None, frame.states, frame.state, x, y, width)


def _legend_row(painter, frame: Frame, metrics, head: str | None, states, current,
                x: float, y: float, width: int) -> None:
    """One legend row: ``head``, then a swatch and name per state (``◀`` on the current)."""
    QtCore, QtGui = _qt()
    if head is not None:
        painter.setPen(QtGui.QColor("#f0f0f0"))
        painter.drawText(QtCore.QPointF(x, y + 5), head)
        x += metrics.horizontalAdvance(head) + 14
    swatch, gap = (22, 18) if head is None else (14, 12)  # a team's rows hold more
    for state in states:
        colour = QtGui.QColor(state_colour(frame, state))
        painter.setPen(QtCore.Qt.PenStyle.NoPen)
        painter.setBrush(colour)
        painter.drawRect(QtCore.QRectF(x, y - 6, swatch, 12))
        painter.setPen(QtGui.QColor("#f0f0f0"))
        label = state + ("  ◀" if state == current else "")
        painter.drawText(QtCore.QPointF(x + swatch + 6, y + 5), label)
        x += swatch + 6 + metrics.horizontalAdvance(label) + gap
        if x > width - 40:
            break


def save_png(frame: Frame, path: str | os.PathLike[str], *, width: int = 1200) -> Path:
    """Write ``frame`` as a PNG ``width`` pixels wide (height follows the pitch's shape)."""
    _, QtGui = _qt()
    gui_application()
    height = int(round(width * frame.half_width / frame.half_length)) + legend_height(frame)
    image = QtGui.QImage(width, height, QtGui.QImage.Format.Format_ARGB32)
    painter = QtGui.QPainter(image)
    try:
        paint_frame(painter, frame, width, height)
    finally:
        painter.end()
    out = Path(path)
    QtCore, _ = _qt()
    buffer = QtCore.QBuffer()
    buffer.open(QtCore.QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, "PNG"):  # type: ignore[call-overload]  # str works at run time
        raise FscError(f"{out}: could not encode the picture")
    from fsc.io.atomic import atomic_write

    try:  # atomically, never through a link planted at ``out``
        atomic_write(out, bytes(buffer.data().data()))
    except OSError as exc:
        raise FscError(f"{out}: could not write the picture: "
                       f"{exc.strerror or exc}") from None
    return out
