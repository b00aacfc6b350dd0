"""Render docs/screenshots/action-selector.png and code-editor.png offscreen.

Run: QT_QPA_PLATFORM=offscreen .venv/bin/python tests/designer/make_screenshots_panels.py
The dialogs are shown on the bundled striker example with its soccer platform, in the state a
user would see them: the Action Selector filtered, the Code Editor with an error and the
completion popup open.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtGui import QPainter, QPixmap  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "docs" / "screenshots"


def settle(app: QApplication) -> None:
    for _ in range(5):
        app.processEvents()


def action_selector(document, app) -> Path:
    from fsc.designer.action_selector import ActionSelectorDialog, platform_actions

    state = document.machine.state("GoToBallState")
    dialog = ActionSelectorDialog(platform_actions(document.profile),
                                  [a.id for a in state.actions],
                                  platform=document.profile.name,
                                  title=f"Actions of {state.id}")
    dialog.show()
    QTest.keyClicks(dialog.filter_edit, "look")  # add LookAtBall, as a user would
    QTest.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
    QTest.keyClicks(dialog.filter_edit, "ball")
    dialog.current_list.setCurrentRow(1)
    settle(app)
    path = OUT / "action-selector.png"
    dialog.grab().save(str(path))
    dialog.close()
    return path


def code_editor(document, app) -> Path:
    from fsc.designer.code_editor import CodeEditorDialog, condition_context

    dialog = CodeEditorDialog("", context=condition_context(document),
                              title="Condition of CloseEnoughT")
    dialog.show()
    settle(app)
    editor = dialog.editor
    QTest.keyClicks(editor, "robot.ballknwn && robot.ba")
    settle(app)
    popup = editor.completer.popup()
    shot = dialog.grab()
    if popup.isVisible():  # the popup is a window of its own: paint it where it stands
        canvas = QPixmap(shot.size())
        canvas.fill(Qt.GlobalColor.white)
        painter = QPainter(canvas)
        painter.drawPixmap(0, 0, shot)
        offset = popup.mapToGlobal(QPoint(0, 0)) - dialog.mapToGlobal(QPoint(0, 0))
        painter.drawPixmap(offset, popup.grab())
        painter.end()
        shot = canvas
    path = OUT / "code-editor.png"
    shot.save(str(path))
    dialog.close()
    return path


def main() -> int:
    from fsc.designer.document import Document

    app = QApplication.instance() or QApplication(sys.argv)
    OUT.mkdir(parents=True, exist_ok=True)
    document = Document.open(REPO / "examples" / "striker.fsc")
    for path in (action_selector(document, app), code_editor(document, app)):
        print(path.relative_to(REPO))
    return 0


if __name__ == "__main__":
    sys.exit(main())
