"""The designer's document: owns the machine, its platform profile, its file and its undo stack.

Every edit goes through a method here. Each method validates (the model's editing methods raise
:class:`~fsc.errors.ModelError` before changing anything) and then pushes exactly one command
on :attr:`Document.undo_stack`; a refused edit changes nothing and pushes nothing. Views (scene,
property browser, object browser, problems panel) draw from :attr:`Document.machine` and react
to :attr:`Document.changed` / :attr:`Document.modelChanged` and
:attr:`Document.selectionChanged`; they never hold the truth.
"""

from __future__ import annotations

import contextlib
import copy
import os
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from PySide6.QtCore import QFileSystemWatcher, QObject, QTimer, Signal
from PySide6.QtGui import QUndoStack

from fsc.designer import commands as cmd
from fsc.designer.commands import Change, EditCommand
from fsc.designer.included import DESIGNS, IncludeCache, Preview, include_path, preview
from fsc.diagnostics import Diagnostic
from fsc.errors import FscError, ModelError
from fsc.model import Action, Machine, Note, Param, State, Transition

if TYPE_CHECKING:
    from fsc.platform.profile import Profile

CLIPBOARD_MIME = "application/x-fsc-fragment"
"""Mime type of copied states: an .fsc document holding copies of them."""


class Document(QObject):
    """One open design."""

    changed = Signal()
    """After any command's redo or undo: the model changed."""
    modelChanged = Signal(object)
    """Like ``changed``, with a :class:`~fsc.designer.commands.Change` saying what changed."""
    selectionChanged = Signal()
    modifiedChanged = Signal(bool)
    pathChanged = Signal()
    profileChanged = Signal()
    includesChanged = Signal()
    diagnosticsChanged = Signal()
    """The guard analysis has proved every state (no model change): read :meth:`diagnostics`
    again."""

    PROOF_SLICE_S = 0.1
    """How long one :meth:`diagnostics` call may prove guards; a big design is proved a slice
    at a time, between events, so opening it never blocks for the whole analysis."""
    PROOF_PAUSE_MS = 100
    """While a mouse button is held (a drag), the next proof slice waits this long."""
    """A file this design reuses as a state (``src=``) was saved: included states redraw."""

    def __init__(self, machine: Machine | None = None, path: Path | None = None,
                 load_diagnostics: list[Diagnostic] | None = None,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.machine = machine if machine is not None else Machine(name="Untitled")
        self.path = Path(path) if path is not None else None
        self.undo_stack = QUndoStack(self)
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)
        self.profile: Profile | None = None
        self._profile_problems: list[Diagnostic] = []
        self._load_diagnostics = list(load_diagnostics or [])
        self._diagnostics: list[Diagnostic] | None = None
        self._proving = False
        self._selection: list[str] = []
        self.interacting = False
        """True while a gesture on the canvas is under way (a drag): background work waits."""
        self._waits = 0
        """How many :meth:`background_waits` blocks are open."""
        self._retired = False
        self.includes = IncludeCache()
        DESIGNS.saved.connect(self._design_saved)
        # a reused design edited outside the designer (an editor, git checkout) redraws too
        self._include_watcher = QFileSystemWatcher(self)
        self._include_watcher.fileChanged.connect(self._design_saved)
        self._reload_profile()

    # ---- files ---------------------------------------------------------------------------

    @classmethod
    def open(cls, path: str | os.PathLike, parent: QObject | None = None) -> Document:
        """Read a design; raises DesignLoadError when the file cannot be used at all."""
        from fsc.io.fsc_format import read_fsc

        result = read_fsc(Path(path))
        return cls(result.machine, Path(path), list(result.diagnostics), parent)

    def save(self, path: str | os.PathLike | None = None) -> None:
        """Write the design atomically (to ``path``, or where it came from)."""
        from fsc.io.fsc_format import save_fsc

        target = Path(path) if path is not None else self.path
        if target is None:
            raise FscError("the design has no file yet: choose where to save it")
        save_fsc(self.machine, target)
        DESIGNS.saved.emit(str(target.resolve()))  # every window including it redraws
        moved = target != self.path
        self.path = target
        self._load_diagnostics = []  # the file now holds the repaired design
        self._diagnostics = None
        self.undo_stack.setClean()
        if moved:
            self._reload_profile()  # a relative platform path depends on the file's folder
            self.pathChanged.emit()

    # ---- designs reused as states (SPEC section 8.3) -------------------------------------

    def included_path(self, state_id: str) -> Path | None:
        """The file state ``state_id`` reuses (None: it is an ordinary state)."""
        return include_path(self.machine.state(state_id), self.path)

    def include_preview(self, state_id: str) -> Preview | None:
        """What the including state shows of its file (None: not an include)."""
        state = self.machine.state(state_id)
        path = include_path(state, self.path)
        if path is None or state.src is None:
            return None
        machine, why = self.includes.get(path)
        if path.exists() and str(path) not in self._include_watcher.files():
            self._include_watcher.addPath(str(path))  # again after an atomic save replaced it
        return preview(state.src, path, machine, why)

    def _design_saved(self, path: str) -> None:
        if self.includes.forget(Path(path)):
            self._diagnostics = None  # the checker reads the included file too
            self.includesChanged.emit()

    def _on_clean_changed(self, clean: bool) -> None:
        self.modifiedChanged.emit(not clean)

    def is_modified(self) -> bool:
        return not self.undo_stack.isClean()

    def display_name(self) -> str:
        return self.path.name if self.path is not None else "untitled.fsc"

    # ---- profile and diagnostics ---------------------------------------------------------

    def _reload_profile(self) -> None:
        """Load the profile the design names, as every front end does (an error diagnostic
        when it cannot be loaded)."""
        from fsc.app.design import design_profile

        file = str(self.path) if self.path else None
        self.profile, problems = design_profile(self.machine, self.path, file)
        self._profile_problems = problems
        self._diagnostics = None
        self.profileChanged.emit()

    def diagnostics(self) -> list[Diagnostic]:
        """What the checker and the guard analysis say about the design now (cached until
        the next change; the analysis keeps each state's results by its guards' texts, so
        after an edit only the edited state is solved again). While states are left to prove
        (a ``guard-analysis-pending`` note), the next slice follows once events are handled
        and :attr:`diagnosticsChanged` tells when it is there."""
        if self._diagnostics is None:
            from fsc.analysis import PENDING, check

            file = str(self.path) if self.path else None
            found: list[Diagnostic] = list(self._load_diagnostics)
            found.extend(self._profile_problems)
            found.extend(check(self.machine, profile=self.profile, file=file,
                               budget_s=self.PROOF_SLICE_S))
            if self.path is None and not self.machine.states:
                # a new design is not an error yet: the canvas says how to start instead
                found = [d for d in found if d.code != "no-states"]
            self._diagnostics = found
            if not self._proving and any(d.code == PENDING for d in found):
                self._proving = True
                QTimer.singleShot(0, self._prove_more)
        return self._diagnostics

    @contextlib.contextmanager
    def background_waits(self) -> Iterator[None]:
        """Background work waits inside this block: the window does something long that lets
        events through (drawing another design to replace this one, with a Cancel)."""
        self._waits += 1
        try:
            yield
        finally:
            self._waits -= 1

    def retire(self) -> None:
        """The window shows another document now: this one's background work stops (a big
        design's proof, left running, took the event loop's time from the one shown)."""
        self._retired = True

    def _prove_more(self) -> None:
        from fsc.analysis import PENDING

        if self._retired:
            self._proving = False
            return
        if self.interacting or self._waits:
            # a drag is under way (the scene says so), or the window draws another design:
            # that comes first, the proof goes on after it. Not the application's mouse
            # state: a press that never saw its release would stop the proof for good. (A
            # Generate or Build job's thread never touches z3 objects, not even by a garbage
            # collection: see fsc.designer.threads.)
            QTimer.singleShot(self.PROOF_PAUSE_MS, self._prove_more)
            return
        if self._diagnostics is None or not any(d.code == PENDING for d in self._diagnostics):
            self._proving = False  # an edit came between: its diagnostics() goes on
            return
        # the next slice fills the analysis's cache only: the panels and the canvas read the
        # diagnostics again once, when every state is proved, not after each slice
        from fsc.analysis import analyse_design

        if analyse_design(self.machine, self.profile, budget_s=self.PROOF_SLICE_S).pending:
            QTimer.singleShot(0, self._prove_more)
            return
        self._proving = False
        self._diagnostics = None
        self.diagnosticsChanged.emit()

    # ---- selection -----------------------------------------------------------------------

    def selected_ids(self) -> list[str]:
        return list(self._selection)

    def select(self, ids: list[str]) -> None:
        """Select states and transitions by id ("" is the machine itself)."""
        ids = list(dict.fromkeys(ids))
        if ids != self._selection:
            self._selection = ids
            self.selectionChanged.emit()

    def kind_of(self, element_id: str
                ) -> Literal["state", "transition", "note", "machine"] | None:
        if element_id == "":
            return "machine"
        if self.machine.find_state(element_id) is not None:
            return "state"
        if self.machine.find_transition(element_id) is not None:
            return "transition"
        if self.machine.find_note(element_id) is not None:
            return "note"
        return None

    # ---- the command plumbing ------------------------------------------------------------

    def _push(self, command: EditCommand) -> None:
        command.apply_first()  # raises ModelError with nothing changed
        self.undo_stack.push(command)

    def _notify(self, change: Change) -> None:
        """Called by every command after its redo or undo."""
        if change.structure or change.content or change.renamed:
            # where states are drawn means nothing to the checker: a move keeps its findings
            self._diagnostics = None
        if change.renamed or change.structure:
            selection = [change.renamed.get(i, i) for i in self._selection]
            selection = [i for i in selection if self.kind_of(i) is not None]
            if selection != self._selection:
                self._selection = selection
                self.selectionChanged.emit()
        self.modelChanged.emit(change)
        self.changed.emit()

    # ---- edits: states -------------------------------------------------------------------

    def add_state(self, x: float, y: float, parent_id: str | None = None,
                  state_id: str | None = None) -> str:
        """Add a state centred at (x, y), at top level or inside ``parent_id``."""
        if parent_id is not None:
            self.machine.state(parent_id)
        new_id = state_id if state_id is not None else self.machine.unique_id("State")
        if self.kind_of(new_id) == "transition":
            raise ModelError(f"the id {new_id!r} is already used by a transition")
        self._push(cmd.AddStateCommand(self, State(new_id, float(x), float(y)), parent_id))
        return new_id

    def remove_elements(self, ids: list[str]) -> None:
        """Delete states (with their subtrees and incoming transitions) and transitions."""
        ids = [i for i in dict.fromkeys(ids) if i]
        kinds = {i: self.kind_of(i) for i in ids}
        unknown = [i for i, k in kinds.items() if k is None]
        if unknown:
            raise ModelError(f"nothing with id {unknown[0]!r} to delete")
        states = [i for i in ids if kinds[i] == "state"]
        inside = {s.id for i in states for s in self.machine.state(i).walk()}
        # a state inside another deleted state goes with it; so do transitions from inside
        top_states = [i for i in states
                      if not any(a.id in states for a in self.machine.ancestors(i)[:-1])]
        transitions = [i for i in ids if kinds[i] == "transition"
                       and self.machine.transition(i)[0].id not in inside]
        notes = [i for i in ids if kinds[i] == "note"]
        if not top_states and not transitions and not notes:
            return
        macro = cmd.StepMacroCommand(self, "Delete" if len(ids) != 1 else f"Delete {ids[0]}")
        for n in notes:
            macro.add(cmd.RemoveNoteCommand(self, n))
        for t in transitions:
            macro.add(cmd.RemoveTransitionCommand(self, t))
        for s in top_states:
            macro.add(cmd.RemoveStateCommand(self, s))
        self._push(macro)

    def rename(self, element_id: str, new_id: str) -> None:
        """Rename a state (transitions into it follow) or a transition."""
        kind = self.kind_of(element_id)
        if kind == "state":
            command: EditCommand = cmd.RenameStateCommand(self, element_id, new_id)
        elif kind == "transition":
            command = cmd.RenameTransitionCommand(self, element_id, new_id)
        else:
            raise ModelError(f"nothing with id {element_id!r} to rename")
        if element_id == new_id:
            return
        # ids are unique across states and transitions together: generated code uses both
        if self.kind_of(new_id) is not None:
            raise ModelError(f"the id {new_id!r} is already used by a {self.kind_of(new_id)}")
        self._push(command)

    def move_states(self, positions: dict[str, tuple[float, float]],
                    merge_key: object = None,
                    parents: dict[str, str | None] | None = None) -> None:
        """Move states to new centres (children move along); one ``merge_key`` = one undo.

        ``parents`` re-parents states after the move (a drop into a container, or out of one
        with ``None``), in the same undo step."""
        if positions or parents:
            self._push(cmd.MoveStatesCommand(self, positions, merge_key, parents))

    def resize_state(self, state_id: str, w: float | None, h: float | None,
                     merge_key: object = None) -> None:
        if w is not None and w <= 0 or h is not None and h <= 0:
            raise ModelError("a state's size must be positive")
        self._push(cmd.ResizeStateCommand(self, state_id, w, h, merge_key))

    def set_boxes(self, boxes: dict[str, tuple[float, float, float | None, float | None]],
                  text: str = "Auto layout", merge_key: object = None) -> None:
        """Put states at new centres with new sizes (None: drawn to fit), one undo step;
        children stay where they are. One ``merge_key`` = one undo step (a resize drag)."""
        if boxes:
            self._push(cmd.SetBoxesCommand(self, boxes, text, merge_key))

    def reparent_state(self, state_id: str, parent_id: str | None,
                       index: int | None = None) -> None:
        """Move a state into a composite state (``None``: to top level)."""
        parent = self.machine.parent_of(state_id)
        if (parent.id if parent else None) == parent_id and index is None:
            self.machine.state(state_id)
            return
        self._push(cmd.ReparentStateCommand(self, state_id, parent_id, index))

    def set_initial(self, state_id: str) -> None:
        """Make a state the initial state of its parent (or of the machine)."""
        self._push(cmd.SetInitialCommand(self, state_id))

    # ---- edits: transitions --------------------------------------------------------------

    def _fresh_transition_id(self, taken: set[str] | None = None) -> str:
        used = self.machine.state_ids() | self.machine.transition_ids() | (taken or set())
        n = 1
        while f"T{n}" in used:
            n += 1
        return f"T{n}"

    def add_transition(self, source_id: str, target_id: str | None, cond: str = "",
                       transition_id: str | None = None) -> str:
        """Add a transition (lowest priority); returns its id."""
        new_id = transition_id or self._fresh_transition_id()
        if transition_id and self.kind_of(transition_id) == "state":
            raise ModelError(f"the id {transition_id!r} is already used by a state")
        self._push(cmd.AddTransitionCommand(self, source_id, Transition(new_id, target_id, cond)))
        return new_id

    def set_target(self, transition_id: str, target: str | None) -> None:
        self._push(cmd.SetTargetCommand(self, transition_id, target or None))

    def set_condition(self, transition_id: str, cond: str, lang: str | None = None,
                      merge_key: object = None) -> None:
        self._push(cmd.SetConditionCommand(self, transition_id, cond, lang or None, merge_key))

    def move_transition(self, transition_id: str, new_index: int) -> None:
        """Give a transition another priority: its 0-based index among its source's."""
        source, transition = self.machine.transition(transition_id)
        if source.transitions.index(transition) != new_index:
            self._push(cmd.MoveTransitionCommand(self, transition_id, new_index))

    # ---- edits: actions ------------------------------------------------------------------

    def add_action(self, state_id: str, action_id: str, index: int | None = None) -> None:
        self._push(cmd.AddActionCommand(self, state_id, action_id, index))

    def remove_action(self, state_id: str, index: int) -> None:
        self._push(cmd.RemoveActionCommand(self, state_id, index))

    def move_action(self, state_id: str, old_index: int, new_index: int) -> None:
        if old_index != new_index:
            self._push(cmd.MoveActionCommand(self, state_id, old_index, new_index))

    def set_actions(self, state_id: str, actions: list[str] | list[Action]) -> None:
        """Replace a state's actions as one undo step: ids, or actions with their arguments
        (an id alone keeps no arguments)."""
        state = self.machine.state(state_id)
        wanted = [a if isinstance(a, Action) else Action(a) for a in actions]
        if state.actions == wanted:
            return
        macro = cmd.StepMacroCommand(self, f"Set actions of {state_id}")
        for i in range(len(state.actions) - 1, -1, -1):
            macro.add(cmd.RemoveActionCommand(self, state_id, i))
        for action in wanted:
            macro.add(cmd.AddActionCommand(self, state_id, action.id, params=action.params))
        self._push(macro)

    def set_action_params(self, state_id: str, index: int, params: list[Param]) -> None:
        """The arguments of the action at ``index`` (one undo step)."""
        if self.machine.state(state_id).actions[index].params != params:
            self._push(cmd.SetActionParamsCommand(self, state_id, index, params))

    def set_state_src(self, state_id: str, src: str | None) -> None:
        """Make a state reuse the design at ``src`` (relative to this file), or with None a
        plain state again (one undo step)."""
        src = src or None
        if src != self.machine.state(state_id).src:
            self._push(cmd.SetStateSrcCommand(self, state_id, src))

    def set_override(self, state_id: str, name: str, expr: str | None) -> None:
        """Override constant ``name`` of the design a state reuses (None: stop)."""
        state = self.machine.state(state_id)
        current = next((p.expr for p in state.overrides if p.name == name), None)
        if (expr or None) != current:
            self._push(cmd.SetOverrideCommand(self, state_id, name, expr or None))

    def set_state_end(self, state_id: str, end: str | None) -> None:
        """Mark a state as a ``target`` or ``aborted`` end of its design (None: unmark)."""
        if end != self.machine.state(state_id).end:
            self._push(cmd.SetStateEndCommand(self, state_id, end))

    def set_order(self, order: str | None) -> None:
        """The step order (SPEC section 8.4); None: not written (act-decide)."""
        if order != self.machine.order:
            self._push(cmd.SetOrderCommand(self, order))

    # ---- edits: view data (colours, collapsed composites, notes) ---------------------------

    def set_state_color(self, state_ids: list[str], color: str | None) -> None:
        """Draw states in ``color`` (``#rrggbb``; None: the default colours), one undo step."""
        changed = [i for i in state_ids if self.machine.state(i).color != color]
        if changed:
            self._push(cmd.SetStateColorCommand(self, changed, color))

    def set_collapsed(self, state_id: str, collapsed: bool) -> None:
        """Draw a composite closed (its children hidden) or open (one undo step)."""
        if self.machine.state(state_id).collapsed != collapsed:
            self._push(cmd.SetCollapsedCommand(self, state_id, collapsed))

    def add_note(self, x: float, y: float, text: str = "") -> str:
        """Put a note centred at (x, y) on the canvas; returns its id."""
        note = Note(self.machine.unique_id("Note"), text, float(x), float(y))
        self._push(cmd.AddNoteCommand(self, note))
        return note.id

    def set_note_text(self, note_id: str, text: str) -> None:
        if self.machine.note(note_id).text != text:
            self._push(cmd.SetNoteTextCommand(self, note_id, text))

    def set_note_box(self, note_id: str, box: tuple[float, float, float, float],
                     text: str = "Move note", merge_key: object = None) -> None:
        """Move or resize a note (centre x, y and size w, h); one ``merge_key``, one undo."""
        note = self.machine.note(note_id)
        if (note.x, note.y, note.w, note.h) != tuple(box):
            self._push(cmd.SetNoteBoxCommand(self, note_id, box, text, merge_key))

    # ---- edits: the machine --------------------------------------------------------------

    def set_machine_name(self, name: str) -> None:
        if name != self.machine.name:
            self._push(cmd.SetMachineNameCommand(self, name))

    def set_platform(self, ref: str | None) -> None:
        ref = ref or None
        if ref != self.machine.platform:
            self._push(cmd.SetPlatformCommand(self, ref))

    def set_constant(self, constant_id: str, expr: str) -> None:
        self._push(cmd.SetConstantCommand(self, constant_id, expr))

    def remove_constant(self, constant_id: str) -> None:
        self._push(cmd.RemoveConstantCommand(self, constant_id))

    # ---- clipboard -----------------------------------------------------------------------

    def copy_fragment(self, ids: list[str]) -> bytes | None:
        """The selected states (with subtrees, actions, and the transitions among them) and
        notes as an .fsc document, for the clipboard; None when neither is among ``ids``."""
        from fsc.io.fsc_format import write_fsc

        states = [i for i in ids if self.kind_of(i) == "state"]
        top = [i for i in states
               if not any(a.id in states for a in self.machine.ancestors(i)[:-1])]
        notes = [copy.deepcopy(self.machine.note(i)) for i in ids if self.kind_of(i) == "note"]
        if not top and not notes:
            return None
        copies = [copy.deepcopy(self.machine.state(i)) for i in top]
        kept = {s.id for c in copies for s in c.walk()}
        for c in copies:
            for s in c.walk():
                # a transition to a state left behind would dangle in another design
                s.transitions = [t for t in s.transitions if t.target is None or t.target in kept]
        return write_fsc(Machine(name="fragment", states=copies, notes=notes))

    def copy_parent(self, ids: list[str]) -> str | None:
        """The state holding all the states of a copy (None: top level, or no one parent),
        so a paste lands beside the originals instead of over their container."""
        states = [i for i in ids if self.kind_of(i) == "state"]
        top = [i for i in states
               if not any(a.id in states for a in self.machine.ancestors(i)[:-1])]
        parents = {(p.id if (p := self.machine.parent_of(i)) else None) for i in top}
        return parents.pop() if len(parents) == 1 else None

    def paste_fragment(self, data: bytes, offset: tuple[float, float] = (20.0, 20.0),
                       parent_id: str | None = None) -> list[str]:
        """Paste copied states and notes with fresh unique ids, shifted by ``offset``, the
        states at top level or inside ``parent_id`` (when that state still exists); one undo
        step. Returns the ids of the pasted top-level states and notes."""
        from fsc.io.fsc_format import read_fsc_bytes

        fragment = read_fsc_bytes(data).machine
        if not fragment.states and not fragment.notes:
            return []
        forget_sources(fragment)  # lines of the clipboard's text mean nothing in this file
        if parent_id is not None and self.kind_of(parent_id) != "state":
            parent_id = None  # the container was deleted or renamed since the copy
        taken: set[str] = set()
        renames: dict[str, str] = {}
        for s in fragment.all_states():
            renames[s.id] = self.machine.unique_id(_stem(s.id), taken)
            taken.add(renames[s.id])
        for s in fragment.all_states():
            s.id = renames[s.id]
            s.x += offset[0]
            s.y += offset[1]
            if s.initial is not None:
                s.initial = renames.get(s.initial)
            for t in s.transitions:
                stem = _stem(t.id)
                t.id = (self._fresh_transition_id(taken) if stem == "T"
                        else self.machine.unique_id(stem, taken))
                taken.add(t.id)
                if t.target is not None:
                    t.target = renames.get(t.target)
        for note in fragment.notes:
            note.id = self.machine.unique_id(_stem(note.id), taken)
            taken.add(note.id)
            note.x += offset[0]
            note.y += offset[1]
        macro = cmd.StepMacroCommand(self, "Paste")
        for s in fragment.states:
            macro.add(cmd.AddStateCommand(self, s, parent_id))
        for note in fragment.notes:
            macro.add(cmd.AddNoteCommand(self, note))
        self._push(macro)
        return [s.id for s in fragment.states] + [note.id for note in fragment.notes]


def forget_sources(machine: Machine) -> None:
    """Drop every element's place in the text it was read from: for a design read from other
    text than its file (a paste, a recovery copy), those lines would point at the wrong place."""
    machine.source = None
    for constant in machine.constants:
        constant.source = None
    for note in machine.notes:
        note.source = None
    for s in machine.all_states():
        s.source = None
        elements: tuple[Action | Transition, ...] = (*s.actions, *s.transitions)
        for element in elements:
            element.source = None


def _stem(element_id: str) -> str:
    """``State12`` -> ``State``: pasted copies are numbered afresh."""
    return element_id.rstrip("0123456789") or element_id
