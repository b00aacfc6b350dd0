"""A combo box that applies a choice once it is made (the property browser's Parent, Target,
Platform and Step order boxes, the Run panel's Robot box)."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QFocusEvent, QKeyEvent
from PySide6.QtWidgets import QComboBox, QWidget


class ChoiceComboBox(QComboBox):
    """A combo box that emits :attr:`committed` once per real choice.

    QComboBox emits ``activated`` for every entry the arrow keys, typed letters or the wheel
    pass on a closed box; applying each would move the state through every parent on the way
    (an undo step apiece). Here a choice from the popup commits at once, while browsing the
    closed box only moves the shown entry: Enter or leaving the box commits it, Escape puts
    the committed entry back.
    """

    committed = Signal(int)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._browsing = False
        self._pending = False
        self._committed_index = -1
        self.activated.connect(self._activated)

    def settle(self) -> None:
        """The shown entry is the model's (after the owner filled the box): nothing pending."""
        self._pending = False
        self._committed_index = self.currentIndex()

    def _activated(self, index: int) -> None:
        if self._browsing:
            self._pending = True
            return
        self._commit(index)

    def _commit(self, index: int) -> None:
        self._pending = False
        self._committed_index = index
        self.committed.emit(index)

    def _browse(self, handler, event) -> None:
        self._browsing = not self.view().isVisible()  # a closed box: keys and wheel browse
        try:
            handler(event)
        finally:
            self._browsing = False

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt's name)
        if self._pending and event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self._commit(self.currentIndex())
            return
        if self._pending and event.key() == Qt.Key.Key_Escape:
            self._pending = False
            self.setCurrentIndex(self._committed_index)
            return
        self._browse(super().keyPressEvent, event)

    def wheelEvent(self, event) -> None:  # noqa: N802 (Qt's name)
        self._browse(super().wheelEvent, event)

    def focusOutEvent(self, event: QFocusEvent) -> None:  # noqa: N802 (Qt's name)
        # its own popup opening, or the window losing focus, is no choice yet
        if self._pending and event.reason() not in (Qt.FocusReason.PopupFocusReason,
                                                    Qt.FocusReason.ActiveWindowFocusReason):
            self._commit(self.currentIndex())
        super().focusOutEvent(event)
