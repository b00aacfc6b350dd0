"""One way to show the progress of a long piece of work in the designer (opening a huge design,
auto layout): a modal progress dialog with Cancel that appears only when the work lasts.

The work runs in the GUI thread in steps and calls :meth:`Progress.step` between them; the
dialog keeps the window painted and answers Cancel there::

    progress = Progress(window, "Auto layout", "Laying out states…")
    for i, part in enumerate(parts):
        if not progress.step(i, len(parts)):
            break          # the user pressed Cancel
        ...
    progress.close()
"""

from __future__ import annotations

import time

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QProgressDialog, QWidget

SHOW_AFTER_S = 0.3
"""Work shorter than this shows no dialog at all."""
EVENTS_EVERY_S = 0.05
"""How often the steps let the window repaint and take the Cancel click."""
FILL_LATER_ABOVE = 200
"""A design with more states than this is drawn first: its Problems panel, Object Browser
and problem count fill in once the window has painted (the check alone takes about a
second on 1,000 states)."""
FILL_DELAY_MS = 100
"""How long after a big design is put in the window the panels fill in."""


def fills_later(machine) -> bool:
    """Whether the panels of ``machine``'s window fill in after its first paint."""
    count = 0
    for _ in machine.all_states():
        count += 1
        if count > FILL_LATER_ABOVE:
            return True
    return False


class Progress:
    """A progress dialog shown once the work has lasted :data:`SHOW_AFTER_S`."""

    def __init__(self, parent: QWidget | None, title: str, label: str) -> None:
        self._parent = parent
        self._title = title
        self._label = label
        self._dialog: QProgressDialog | None = None
        self._started = time.perf_counter()
        self._last_events = 0.0
        self.cancelled = False

    @property
    def dialog(self) -> QProgressDialog | None:
        """The dialog once shown (None before: the work was short so far)."""
        return self._dialog

    def step(self, done: int, total: int, label: str | None = None) -> bool:
        """Report ``done`` of ``total``; False when the user cancelled."""
        now = time.perf_counter()
        if label is not None:
            self._label = label
        if self._dialog is None and now - self._started >= SHOW_AFTER_S:
            self._show(total)
        if self._dialog is not None:
            self._dialog.setMaximum(max(total, 1))
            self._dialog.setValue(min(done, total))
            if self._dialog.labelText() != self._label:
                self._dialog.setLabelText(self._label)
        if now - self._last_events >= EVENTS_EVERY_S:
            self._last_events = now
            QApplication.processEvents()
        if self._dialog is not None and self._dialog.wasCanceled():
            self.cancelled = True
        return not self.cancelled

    def show_now(self, total: int = 0) -> QProgressDialog:
        """Show the dialog at once (work known to be long)."""
        if self._dialog is None:
            self._show(total)
        assert self._dialog is not None
        return self._dialog

    def _show(self, total: int) -> None:
        dialog = QProgressDialog(self._label, "Cancel", 0, max(total, 1), self._parent)
        dialog.setObjectName("progressDialog")
        dialog.setWindowTitle(self._title)
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(0)
        dialog.setAutoClose(False)
        dialog.setAutoReset(False)
        dialog.show()
        self._dialog = dialog
        QApplication.processEvents()

    def close(self) -> None:
        if self._dialog is not None:
            self._dialog.close()
            self._dialog.deleteLater()
            self._dialog = None
