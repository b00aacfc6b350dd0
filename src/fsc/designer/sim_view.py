"""Live top-down view of a pitch (what a simulator whose ``draws`` is ``"pitch"`` shows), for
the designer's Run panel.

:class:`SimView` is a plain ``QWidget``: the Run panel feeds it with :meth:`SimView.update_frame`
(an :class:`fsc.sim.frame.Frame`, e.g. ``episode.frame`` after each step or every few steps)
and it repaints the field, goals, ball, opponent and the robot's path coloured by the design's
active state, with the same painter as ``fsc run --sim NAME --picture``. It keeps the pitch's
aspect ratio whatever its size. :class:`SimRunner` steps a ``SoccerEpisode`` from a ``QTimer``
so the GUI stays responsive while the view follows it.
"""

from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets

from fsc.sim.frame import Frame
from fsc.sim.picture import LEGEND_H, paint_frame


class SimView(QtWidgets.QWidget):
    """Draws the last frame it was given; empty (a hint) before the first one."""

    def __init__(self, parent: QtWidgets.QWidget | None = None):
        super().__init__(parent)
        self._frame: Frame | None = None
        self.setMinimumSize(240, 180)
        self.setSizePolicy(QtWidgets.QSizePolicy.Policy.Expanding,
                           QtWidgets.QSizePolicy.Policy.Expanding)
        self.setAccessibleName("Simulation view")

    @property
    def frame(self) -> Frame | None:
        return self._frame

    def update_frame(self, frame: Frame | None) -> None:
        """Show ``frame`` (None clears the view). Cheap: repaints on the next paint event."""
        self._frame = frame
        if frame is not None:
            self.setToolTip(f"{frame.title}: {frame.goals_for}:{frame.goals_against}, "
                            f"t = {frame.time:.1f} s, state {frame.state or '-'}")
        self.update()

    def sizeHint(self) -> QtCore.QSize:  # noqa: N802 (Qt's name)
        return QtCore.QSize(480, 360 + LEGEND_H)

    def paintEvent(self, event: QtGui.QPaintEvent) -> None:  # noqa: N802 (Qt's name)
        painter = QtGui.QPainter(self)
        try:
            if self._frame is None:
                painter.fillRect(self.rect(), QtGui.QColor("#202020"))
                painter.setPen(QtGui.QColor("#bbbbbb"))
                painter.drawText(self.rect(), QtCore.Qt.AlignmentFlag.AlignCenter,
                                 "Run the design on a simulator to see it play here")
                return
            paint_frame(painter, self._frame, self.width(), self.height())
        finally:
            painter.end()
