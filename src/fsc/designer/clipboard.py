"""Data for the system clipboard that the clipboard may delete whenever it likes.

The clipboard owns what it is given and deletes it when something else is copied, or at
exit, after the Python interpreter has gone. A ``QMimeData()`` made from Python is
PySide's subclass, whose destructor calls into Python: deleted at exit it crashes the
process (a segfault once the designer has closed, after any Copy). :func:`mime_data` gives a
plain one that Qt itself made, which needs no Python to go.
"""

from __future__ import annotations

from PySide6.QtCore import QMimeData
from PySide6.QtGui import QStandardItem, QStandardItemModel


def mime_data(formats: dict[str, bytes], text: str | None = None) -> QMimeData:
    """A QMimeData made by Qt (an item model's drag data, emptied) holding ``formats``
    (MIME type -> bytes) and ``text``, for ``QClipboard.setMimeData``."""
    model = QStandardItemModel()
    model.appendRow(QStandardItem())
    made = model.mimeData([model.index(0, 0)])
    for name in made.formats():
        made.removeFormat(name)
    for name, data in formats.items():
        made.setData(name, data)
    if text is not None:
        made.setText(text)
    return made
