"""The Code Editor (the paper's Fig. 2, right): a condition editor for one transition.

:class:`ConditionEdit` is a :class:`QPlainTextEdit` that

- highlights the condition language (:class:`ConditionHighlighter`),
- checks the text as it is typed with :func:`fsc.conditions.analyse_condition` in the design's
  :class:`~fsc.conditions.ConditionContext`, underlines each issue with a wavy line (extra
  selections, so the highlighter's colours stay) and emits the issues for a message line,
- completes robot fields, constants and functions (a :class:`QCompleter` fed by
  :func:`fsc.conditions.completions` at the cursor).

:class:`CodeEditorDialog` puts the editor, the message line and the condition's language
(checked condition or raw target code) together; :func:`edit_condition` opens it for a
transition of a document and applies the result through ``Document.set_condition``, so it is
one undoable step. Cancel, Escape or closing the window asks before a changed condition
is thrown away. Nothing here changes the model directly.

Under the message line the dialog shows what the guard analysis (:mod:`fsc.analysis`) proves
about the typed condition in its state: that it can never fire and why, the transitions it
overlaps. It runs a moment after typing pauses and solves only the edited state.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from PySide6.QtCore import QModelIndex, Qt, QTimer, Signal
from PySide6.QtGui import (
    QCloseEvent,
    QColor,
    QFont,
    QFontDatabase,
    QKeyEvent,
    QStandardItem,
    QStandardItemModel,
    QSyntaxHighlighter,
    QTextCharFormat,
    QTextCursor,
)
from PySide6.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QCompleter,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QLabel,
    QMessageBox,
    QPlainTextEdit,
    QTextEdit,
    QVBoxLayout,
    QWidget,
)

from fsc.conditions import ConditionContext, analyse_condition, completions
from fsc.conditions.analysis import ConditionAnalysis

# Raw-code languages offered besides the checked condition language (SPEC section 4).
LANGUAGES: list[tuple[str, str | None]] = [
    ("Condition (checked)", None),
    ("Raw C++ code (cpp)", "cpp"),
    ("Raw Python code (python)", "python"),
]

# Characters that may make up a (dotted) name being completed.
_NAME_CHARS = re.compile(r"[A-Za-z0-9_.]*\Z")

COMPLETION_ROLE = Qt.ItemDataRole.UserRole + 1
"""Role of the completion model holding the text to insert (display shows label + detail)."""
START_ROLE = Qt.ItemDataRole.UserRole + 2
"""Role holding where the replaced word begins (an offset into the text)."""


@dataclass(frozen=True)
class Issue:
    """One problem in the edited text, positioned in the editor (UTF-16 positions)."""

    severity: str
    message: str
    start: int
    end: int
    line: int
    column: int

    def format(self) -> str:
        return f"{self.line}:{self.column}: {self.severity}: {self.message}"


def _utf16_index(text: str, index: int) -> int:
    """Python string offset -> QTextDocument position (which counts UTF-16 code units)."""
    return len(text[:index].encode("utf-16-le")) // 2


def _line_column(text: str, index: int) -> tuple[int, int]:
    before = text[:index]
    return before.count("\n") + 1, index - (before.rfind("\n") + 1) + 1


def _severity_name(severity) -> str:
    return str(getattr(severity, "value", severity))


class ConditionHighlighter(QSyntaxHighlighter):
    """Colours literals, keywords, operators, robot fields, functions and constants."""

    KEYWORDS = ("true", "false", "and", "or", "not", "if", "return")

    def __init__(self, document, context=None) -> None:
        super().__init__(document)
        self._context = context
        self.formats = {
            "number": self._format("#098658"),
            "keyword": self._format("#0000ff", bold=True),
            "operator": self._format("#a0522d"),
            "field": self._format("#795e26"),
            "function": self._format("#af00db"),
            "constant": self._format("#267f99", italic=True),
            "unknown": self._format("#000000"),
        }
        self._token = re.compile(
            r"(?P<number>\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
            r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)"
            r"|(?P<operator>&&|\|\||[!<>=]=|[-+*/%<>!()])"
        )

    @staticmethod
    def _format(color: str, *, bold: bool = False, italic: bool = False) -> QTextCharFormat:
        fmt = QTextCharFormat()
        fmt.setForeground(QColor(color))
        if bold:
            fmt.setFontWeight(QFont.Weight.Bold)
        fmt.setFontItalic(italic)
        return fmt

    def set_context(self, context) -> None:
        self._context = context
        self.rehighlight()

    def kind_of_name(self, name: str, followed_by_paren: bool) -> str:
        """How a name is coloured: keyword, field, function, constant or unknown."""
        if name in self.KEYWORDS:
            return "keyword"
        if name.startswith("robot."):
            return "field"
        if name == "robot":
            return "field"
        if followed_by_paren:
            return "function"
        if self._context is not None and name in self._context.constants:
            return "constant"
        return "unknown"

    def highlightBlock(self, text: str) -> None:  # noqa: N802 (Qt's name)
        for match in self._token.finditer(text):
            kind = match.lastgroup
            if kind is None:  # never: every alternative of the pattern is a named group
                continue
            if kind == "name":
                rest = text[match.end():].lstrip()
                kind = self.kind_of_name(match.group(), rest.startswith("("))
            start = _utf16_index(text, match.start())
            length = _utf16_index(text, match.end()) - start
            self.setFormat(start, length, self.formats[kind])


class ConditionEdit(QPlainTextEdit):
    """A condition editor that checks as you type and completes names.

    ``issuesChanged`` carries the list of :class:`Issue` after every check.
    """

    issuesChanged = Signal(list)
    submitted = Signal()
    """Ctrl+Enter: the user is done (the dialog takes it as OK)."""

    def __init__(self, parent: QWidget | None = None, *, context=None,
                 lang: str | None = None) -> None:
        super().__init__(parent)
        self._context = context
        self._lang = lang
        self._issues: list[Issue] = []
        self.setTabChangesFocus(True)
        self.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        self.setPlaceholderText("robot.ballknown && robot.ball.distance < 0.3")
        self.highlighter = ConditionHighlighter(self.document(), context)

        self.completion_model = QStandardItemModel(self)
        self.completer = QCompleter(self.completion_model, self)
        self.completer.setWidget(self)
        self.completer.setCompletionRole(COMPLETION_ROLE)
        # completions() already chose what fits at the cursor: show them all.
        self.completer.setCompletionMode(QCompleter.CompletionMode.UnfilteredPopupCompletion)
        self.completer.setCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
        # PySide6's stubs lack the index operator that picks an overload of a signal
        self.completer.activated[QModelIndex].connect(  # type: ignore[index]
            self.insert_completion)

        self.textChanged.connect(self.check)

    # ---- context -------------------------------------------------------------------------

    def set_context(self, context) -> None:
        self._context = context
        self.highlighter.set_context(context)
        self.check()

    def set_lang(self, lang: str | None) -> None:
        self._lang = lang
        self.check()

    def lang(self) -> str | None:
        return self._lang

    # ---- checking as you type ------------------------------------------------------------

    def issues(self) -> list[Issue]:
        return list(self._issues)

    def analyse(self, text: str) -> ConditionAnalysis:
        """The analysis :meth:`check` shows (a parameter's field analyses an expression)."""
        return analyse_condition(text, lang=self._lang, context=self._context)

    def check(self) -> list[Issue]:
        """Analyse the text, underline its issues and emit ``issuesChanged``."""
        text = self.toPlainText()
        analysis = self.analyse(text)
        issues = []
        for issue in analysis.issues:
            start = max(0, min(issue.start, len(text)))
            end = max(start, min(issue.end, len(text)))
            line, column = _line_column(text, start)
            issues.append(Issue(_severity_name(issue.severity), issue.message,
                                _utf16_index(text, start), _utf16_index(text, end),
                                line, column))
        self._issues = issues
        self._underline(issues)
        self.issuesChanged.emit(issues)
        return issues

    def _underline(self, issues: list[Issue]) -> None:
        colours = {"error": QColor("red"), "warning": QColor("#d08000")}
        selections = []
        last = self.document().characterCount() - 1  # without the final paragraph separator
        for issue in issues:
            colour = colours.get(issue.severity)
            if colour is None:
                continue  # notes are shown in the message line only
            start, end = issue.start, issue.end
            if end <= start:  # an empty range (e.g. "unexpected end"): mark one character
                start, end = (start, start + 1) if start < last else (max(0, last - 1), last)
            selection = QTextEdit.ExtraSelection()
            selection.format.setUnderlineStyle(QTextCharFormat.UnderlineStyle.WaveUnderline)
            selection.format.setUnderlineColor(colour)
            selection.format.setToolTip(issue.message)
            cursor = QTextCursor(self.document())
            cursor.setPosition(start)
            cursor.setPosition(end, QTextCursor.MoveMode.KeepAnchor)
            selection.cursor = cursor
            selections.append(selection)
        self.setExtraSelections(selections)

    # ---- completion ----------------------------------------------------------------------

    def update_completions(self, *, force: bool = False) -> list[str]:
        """Ask fsc.conditions for what fits at the cursor; show the popup if anything does.

        Returns the labels offered. Without ``force`` the popup opens only while a name is
        being typed (so it does not pop up after an operator or a space).
        """
        text = self.toPlainText()
        offset = self._python_offset(self.textCursor())
        typed = _NAME_CHARS.search(text[:offset])  # always matches, maybe the empty string
        if not force and not (typed and typed.group()):
            self._popup().hide()
            return []
        self.completion_model.clear()
        labels = []
        for item in completions(text, offset, self._context):
            shown = f"{item.label}    {item.detail}" if item.detail else item.label
            row = QStandardItem(shown)
            row.setData(item.label, COMPLETION_ROLE)
            row.setData(item.start, START_ROLE)
            row.setToolTip(f"{item.kind}: {item.detail}" if item.detail else item.kind)
            row.setEditable(False)
            self.completion_model.appendRow(row)
            labels.append(item.label)
        popup = self._popup()
        if not labels:
            popup.hide()
            return []
        popup.setCurrentIndex(self.completer.completionModel().index(0, 0))
        rect = self.cursorRect()
        rect.setWidth(max(260, popup.sizeHintForColumn(0)
                          + popup.verticalScrollBar().sizeHint().width()))
        self.completer.complete(rect)
        return labels

    def insert_completion(self, index) -> None:
        """Replace the word being typed (from the completion's start to the cursor)."""
        label, start = index.data(COMPLETION_ROLE), index.data(START_ROLE)
        text = self.toPlainText()
        cursor = self.textCursor()
        cursor.setPosition(_utf16_index(text, start))
        cursor.setPosition(self.textCursor().position(), QTextCursor.MoveMode.KeepAnchor)
        cursor.insertText(label)
        self.setTextCursor(cursor)
        self._popup().hide()

    def _popup(self) -> QAbstractItemView:
        popup = self.completer.popup()
        assert popup is not None  # QCompleter makes its list view when first asked
        return popup

    def _python_offset(self, cursor: QTextCursor) -> int:
        """The cursor's position (UTF-16 units) as an offset into the Python string."""
        text = self.toPlainText()
        return len(text.encode("utf-16-le")[: cursor.position() * 2].decode("utf-16-le"))

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt's name)
        popup = self._popup()
        ctrl = bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
        if ctrl and event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            popup.hide()  # Ctrl+Enter applies even with the completion list open
            self.submitted.emit()
            return
        if popup.isVisible() and event.key() in (
            Qt.Key.Key_Enter, Qt.Key.Key_Return, Qt.Key.Key_Escape, Qt.Key.Key_Tab,
            Qt.Key.Key_Backtab,
        ):
            event.ignore()  # the completer's popup takes these
            return
        if ctrl and event.key() == Qt.Key.Key_Space:
            self.update_completions(force=True)
            return
        super().keyPressEvent(event)
        if event.text() and (event.text().isalnum() or event.text() in "._"):
            self.update_completions()
        elif event.key() in (Qt.Key.Key_Backspace, Qt.Key.Key_Delete) and popup.isVisible():
            self.update_completions()
        elif event.text():
            popup.hide()


class CodeEditorDialog(QDialog):
    """The Code Editor dialog: edit one condition, see its problems, pick its language."""

    PROOF_DELAY_MS = 120
    """How long typing pauses before the guard analysis runs."""

    def __init__(self, cond: str = "", lang: str | None = None, *, context=None,
                 title: str = "Condition", parent: QWidget | None = None,
                 guard_findings: Callable[[str, str | None], list[str]] | None = None
                 ) -> None:
        """``guard_findings(cond, lang)``: what the guard analysis says of the condition
        typed (messages); None shows nothing of it."""
        super().__init__(parent)
        self.setWindowTitle(title)
        self.resize(560, 300)

        self.lang_combo = QComboBox()
        for label, value in LANGUAGES:
            self.lang_combo.addItem(label, value)
        if lang is not None and self.lang_combo.findData(lang) < 0:
            self.lang_combo.addItem(f"Raw code ({lang})", lang)
        self.lang_combo.setCurrentIndex(self.lang_combo.findData(lang))

        self.editor = ConditionEdit(context=context, lang=lang)
        self.editor.setToolTip("Ctrl+Space: completions; Ctrl+Enter: OK")
        self.message = QLabel()
        self.message.setObjectName("conditionMessage")
        self.message.setWordWrap(True)
        self.message.setTextFormat(Qt.TextFormat.PlainText)
        self.message.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)

        self.proof = QLabel()
        self.proof.setObjectName("guardFindings")
        self.proof.setWordWrap(True)
        self.proof.setTextFormat(Qt.TextFormat.PlainText)
        self.proof.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.proof.setStyleSheet("color: #9a6700;")
        self.proof.hide()
        self._guard_findings = guard_findings
        self._proof_timer = QTimer(self)
        self._proof_timer.setSingleShot(True)
        self._proof_timer.setInterval(self.PROOF_DELAY_MS)
        self._proof_timer.timeout.connect(self.prove)

        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.apply)
        self.buttons.rejected.connect(self.cancel)

        form = QFormLayout()
        form.addRow("Language:", self.lang_combo)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(self.editor, 1)
        layout.addWidget(self.message)
        layout.addWidget(self.proof)
        layout.addWidget(self.buttons)

        self.editor.issuesChanged.connect(self._show_issues)
        self.editor.submitted.connect(self.apply)
        self.lang_combo.currentIndexChanged.connect(
            lambda _i: self.editor.set_lang(self.lang_combo.currentData()))
        if guard_findings is not None:
            self.editor.textChanged.connect(self._proof_timer.start)
            self.lang_combo.currentIndexChanged.connect(lambda _i: self._proof_timer.start())
        self.editor.setPlainText(cond)  # checks it, which fills the message line
        self._original = (cond, lang)
        self.editor.moveCursor(QTextCursor.MoveOperation.End)
        self.editor.setFocus()

    def is_changed(self) -> bool:
        """Whether the text or the language differs from what the dialog opened with."""
        return (self.condition(), self.lang()) != self._original

    def apply(self) -> bool:
        """OK or Ctrl+Enter: close and apply, after asking when the condition has errors
        (the design would not build); on No the user keeps editing. True when closed."""
        errors = [i for i in self.editor.issues() if i.severity == "error"]
        if errors and not self.ask_keep_errors(errors[0].message):
            self.editor.setFocus()
            return False
        self.accept()
        return True

    def ask_keep_errors(self, message: str) -> bool:
        """Whether to apply a condition with errors (tests replace this: no modal box)."""
        answer = QMessageBox.question(
            self, self.windowTitle(),
            f"The condition has an error:\n{message}\n\nApply it anyway? (The design will "
            "not build until it is fixed.)",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.No)
        return answer == QMessageBox.StandardButton.Yes

    def ask_discard(self) -> bool:
        """Whether to throw the typed changes away (tests replace this: no modal box)."""
        answer = QMessageBox.question(
            self, self.windowTitle(), "Discard changes to the condition?",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.No)
        return answer == QMessageBox.StandardButton.Yes

    def cancel(self) -> bool:
        """Cancel, Escape or the window's close button: close without applying, after asking
        when the condition was changed; on No the user keeps editing. True when closed."""
        if self.is_changed() and not self.ask_discard():
            self.editor.setFocus()
            return False
        self.reject()
        return True

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt's name)
        # QDialog would reject() straight away on Escape
        if event.key() == Qt.Key.Key_Escape and event.modifiers() == Qt.KeyboardModifier.NoModifier:
            self.cancel()
            return
        super().keyPressEvent(event)

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 (Qt's name)
        # the user closing the window asks like Cancel; a close() from code does not
        if event.spontaneous() and self.isVisible() and not self.cancel():
            event.ignore()
            return
        super().closeEvent(event)

    def _show_issues(self, issues: list[Issue]) -> None:
        if not issues:
            text = "No problems." if self.editor.toPlainText().strip() else \
                "Empty condition: always true."
            self.message.setStyleSheet("color: #2e7d32;")
            self.message.setText(text)
            return
        worst = "error" if any(i.severity == "error" for i in issues) else \
            "warning" if any(i.severity == "warning" for i in issues) else "note"
        colour = {"error": "#c62828", "warning": "#9a6700", "note": "#555555"}[worst]
        self.message.setStyleSheet(f"color: {colour};")
        self.message.setText("\n".join(i.format() for i in issues))

    def prove(self) -> None:
        """Show what the guard analysis says of the condition as typed now."""
        self._proof_timer.stop()
        if self._guard_findings is None:
            return
        messages = self._guard_findings(self.condition(), self.lang())
        self.proof.setText("\n".join(messages))
        self.proof.setVisible(bool(messages))

    def condition(self) -> str:
        return self.editor.toPlainText()

    def lang(self) -> str | None:
        return self.lang_combo.currentData()


LIVE_SOLVER_TIMEOUT_MS = 100
"""Time limit of each solver query while typing: an undecided one claims nothing."""
LIVE_BUDGET_S = 0.3
"""How long one pass may solve while typing (a composite state has a chain per state inside
it); a transition in a chain left unsolved shows nothing here (the Problems panel proves it
after OK)."""


def condition_context(document):
    """The condition context of a document's design and platform profile."""
    return ConditionContext.for_design(document.machine, document.profile)


def edit_condition(document, transition_id: str, parent: QWidget | None = None,
                   *, exec_dialog=None) -> bool:
    """Open the Code Editor for a transition; on OK set its condition (one undoable step).

    ``exec_dialog`` runs the dialog and returns whether it was accepted (tests pass one that
    types into it); by default the dialog runs modally. Returns whether anything changed.
    """
    _, transition = document.machine.transition(transition_id)
    context = condition_context(document)

    def guard_findings(cond: str, lang: str | None) -> list[str]:
        from fsc.analysis import transition_findings

        return [f.message for f in transition_findings(
            document.machine, document.profile, transition_id, cond, lang,
            timeout_ms=LIVE_SOLVER_TIMEOUT_MS, context=context, budget_s=LIVE_BUDGET_S)]

    dialog = CodeEditorDialog(transition.cond, transition.lang, context=context,
                              title=f"Condition of {transition_id}", parent=parent,
                              guard_findings=guard_findings)
    accepted = exec_dialog(dialog) if exec_dialog else dialog.exec() == QDialog.DialogCode.Accepted
    if not accepted:
        return False
    cond, lang = dialog.condition(), dialog.lang()
    if (cond, lang) == (transition.cond, transition.lang):
        return False
    document.set_condition(transition_id, cond, lang)  # ModelError propagates: nothing changed
    return True
