"""Pictures rendered by Qt without a window: the one place outside the designer that uses Qt.

:func:`to_png` rasterises a design's SVG drawing (:func:`fsc.io.pictures.to_svg`);
:func:`gui_application` is the Qt application fonts and images need, offscreen when there is no
display (the simulator's pictures, :mod:`fsc.sim.picture`, paint with it too). Qt is imported
only when a picture is made, so nothing else pays for it.
"""

from __future__ import annotations

import os

from fsc.errors import FscError
from fsc.io.pictures import png_size, to_svg
from fsc.model import Machine

_keep_alive: list[object] = []
"""The application object made here: Qt needs it alive as long as it is used."""


def gui_application():
    """The process's Qt GUI application, made when there is none.

    A QApplication (not a mere QGuiApplication), so that widgets made later in the same
    process (the designer, a test's) still work; offscreen without a display."""
    from PySide6.QtGui import QGuiApplication

    app = QGuiApplication.instance()
    if app is None:
        from PySide6.QtWidgets import QApplication

        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
        app = QApplication([])
        _keep_alive.append(app)
    elif not isinstance(app, QGuiApplication):
        raise FscError("pictures need a Qt GUI application; this process runs a "
                       "QCoreApplication")
    return app


def to_png(machine: Machine, *, scale: float = 1.0) -> bytes:
    """The SVG drawing rendered to PNG at ``scale``, scaled down to fit
    :func:`fsc.io.pictures.png_size`'s bounds."""
    gui_application()
    from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QRectF
    from PySide6.QtGui import QColor, QImage, QPainter
    from PySide6.QtSvg import QSvgRenderer

    renderer = QSvgRenderer(QByteArray(to_svg(machine)))
    if not renderer.isValid():
        raise FscError("Qt could not read the SVG drawing of this design")
    size = renderer.defaultSize()
    width, height = png_size(size.width(), size.height(), scale)
    image = QImage(width, height, QImage.Format.Format_ARGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    renderer.render(painter, QRectF(0, 0, width, height))
    painter.end()
    buffer = QBuffer()
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    # PySide6's stubs type format as bytes, but at run time only a str is accepted.
    if not image.save(buffer, "PNG"):  # type: ignore[call-overload]
        raise FscError("Qt could not encode the PNG image")
    return bytes(buffer.data().data())
