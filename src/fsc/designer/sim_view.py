"""Live top-down view of a pitch (what a simulator whose ``draws`` is ``"pitch"`` shows), for
the designer's Run panel.

:class:`SimView` is fed with :meth:`SimView.update_frame` (an :class:`fsc.sim.frame.Frame`,
e.g. ``episode.frame`` after each step) and repaints the field, goals, ball, opponents and the
robots' paths coloured by their designs' active states, with the same painter as ``fsc run
--sim NAME --picture`` (keeping the pitch's aspect ratio whatever its size). The legend (score,
time, each state's colour, the current one marked) is text under the pitch that wraps onto more
lines in a narrow dock instead of running off its edge.
"""

from __future__ import annotations

from html import escape

from PySide6 import QtCore, QtGui, QtWidgets

from fsc.sim.frame import Frame, state_colour
from fsc.sim.picture import AWAY, HOME, paint_frame


class _Pitch(QtWidgets.QWidget):
    """The pitch itself, painted from the last frame."""

    def __init__(self, parent: QtWidgets.QWidget | None = None) -> None:
        super().__init__(parent)
        self.frame: Frame | None = None
        self.setMinimumSize(240, 150)
        self.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding,
                           QtWidgets.QSizePolicy.Policy.Expanding)

    def sizeHint(self) -> QtCore.QSize:  # noqa: N802 (Qt's name)
        return QtCore.QSize(480, 320)

    def paintEvent(self, event: QtGui.QPaintEvent) -> None:  # noqa: N802 (Qt's name)
        painter = QtGui.QPainter(self)
        try:
            if self.frame is None:
                painter.fillRect(self.rect(), QtGui.QColor("#202020"))
                painter.setPen(QtGui.QColor("#bbbbbb"))
                painter.drawText(self.rect(), QtCore.Qt.AlignmentFlag.AlignCenter,
                                 "Run the design on a simulator to see it play here")
                return
            paint_frame(painter, self.frame, self.width(), self.height(), legend=False)
        finally:
            painter.end()


class SimView(QtWidgets.QWidget):
    """The pitch and its legend; empty (a hint) before the first frame."""

    def __init__(self, parent: QtWidgets.QWidget | None = None):
        super().__init__(parent)
        self.pitch = _Pitch(self)
        self.legend = QtWidgets.QLabel(self)
        self.legend.setObjectName("simLegend")
        self.legend.setWordWrap(True)
        self.legend.setTextFormat(QtCore.Qt.TextFormat.RichText)
        self.legend.setStyleSheet("QLabel { background: #202020; color: #f0f0f0; "
                                  "padding: 3px 6px; }")
        self.legend.setVisible(False)
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.pitch, 1)
        layout.addWidget(self.legend)
        self.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding,
                           QtWidgets.QSizePolicy.Policy.Expanding)
        self.setAccessibleName("Simulation view")

    @property
    def frame(self) -> Frame | None:
        return self.pitch.frame

    def update_frame(self, frame: Frame | None) -> None:
        """Show ``frame`` (None clears the view). Cheap: repaints on the next paint event."""
        self.pitch.frame = frame
        if frame is not None:
            self.setToolTip(f"{frame.title}: {frame.goals_for}:{frame.goals_against}, "
                            f"t = {frame.time:.1f} s, state {frame.state or '-'}")
            text = legend_html(frame)
            if text != self.legend.text():
                self.legend.setText(text)
        self.legend.setVisible(frame is not None)
        self.pitch.update()

    def sizeHint(self) -> QtCore.QSize:  # noqa: N802 (Qt's name)
        return QtCore.QSize(480, 380)


def legend_html(frame: Frame) -> str:
    """The legend as rich text: the score line, then a swatch and name per state (the current
    one bold with ◀), one line per controller of a team. A swatch stays with its name when
    the text wraps."""

    def states(names, current) -> str:
        return " &nbsp; ".join(
            f"<span style='white-space: nowrap'><span style='color: "
            f"{state_colour(frame, name)}'>■</span>&nbsp;"
            + (f"<b>{escape(name)}&nbsp;◀</b>" if name == current else escape(name))
            + "</span>" for name in names)

    head = (f"<b>{escape(frame.title)}</b> &nbsp; {frame.goals_for}:{frame.goals_against}"
            f" &nbsp; t={frame.time:.1f}&nbsp;s")
    if not frame.players:
        return f"{head}<br>{states(frame.states, frame.state)}"
    lines = [head]
    for track in frame.players:
        colour = HOME if track.team == "home" else AWAY
        who = (f"<span style='color: {colour}'>●</span>&nbsp;{escape(track.key)} "
               f"{escape(track.label)}")
        lines.append(f"{who}: {states(track.states, track.state)}" if track.states else who)
    return "<br>".join(lines)
