"""Undo commands: every edit the designer makes is one of these, pushed on the document's stack.

Each command is named ``<Verb><Noun>Command`` (as in Qt Creator's scxmleditor) and changes the
model only through the :class:`~fsc.model.Machine` editing methods, which validate and return
what is needed to undo exactly.

Validation happens *before* a command reaches the stack: :meth:`EditCommand.apply` does the
change (raising :class:`~fsc.errors.ModelError` with nothing changed), the document then pushes
the already applied command, and the stack's first ``redo()`` only announces the change.
An exception raised inside ``redo()`` would be swallowed by Qt, so the order matters.

A command also says what it touched (:class:`Change`) so the scene can update only those items.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from PySide6.QtGui import QUndoCommand

from fsc.errors import ModelError
from fsc.model import Constant, Machine, Note, Param, RemovedState, State, Transition

if TYPE_CHECKING:
    from fsc.designer.document import Document


@dataclass
class Change:
    """What an edit touched, so that views can update incrementally.

    ``geometry``: state ids whose position or size changed (descendants included).
    ``content``: element ids whose drawn content (label, condition, actions...) changed.
    ``structure``: elements were added, removed, renamed or re-parented, or the machine changed:
    views must reconcile with the model.
    """

    geometry: set[str] = field(default_factory=set)
    content: set[str] = field(default_factory=set)
    structure: bool = False
    renamed: dict[str, str] = field(default_factory=dict)
    """old id -> new id of every element renamed by the edit (applied direction)."""
    view: set[str] = field(default_factory=set)
    """Ids whose view data changed (a state's colour or collapse, a note added, removed,
    edited or moved): drawn again, but the behaviour is the same (nothing to check again)."""

    def merge(self, other: Change) -> Change:
        renamed = dict(self.renamed)
        for old, new in other.renamed.items():
            # a -> b then b -> c is a -> c
            for k, v in list(renamed.items()):
                if v == old:
                    renamed[k] = new
                    break
            else:
                renamed[old] = new
        return Change(self.geometry | other.geometry, self.content | other.content,
                      self.structure or other.structure, renamed, self.view | other.view)

    def inverse(self) -> Change:
        return Change(set(self.geometry), set(self.content), self.structure,
                      {new: old for old, new in self.renamed.items()}, set(self.view))


class EditCommand(QUndoCommand):
    """Base class: ``apply()`` does the change (may raise), ``revert()`` undoes it exactly."""

    def __init__(self, document: Document, text: str) -> None:
        super().__init__(text)
        self.document = document
        self._applied = False

    @property
    def machine(self) -> Machine:
        return self.document.machine

    # subclasses implement these three
    def apply(self) -> None:
        raise NotImplementedError

    def revert(self) -> None:
        raise NotImplementedError

    def change(self) -> Change:
        return Change(structure=True)

    def apply_first(self) -> None:
        """Apply before pushing: raises ModelError with the model unchanged."""
        self.apply()
        self._applied = True

    def redo(self) -> None:
        if self._applied:
            self._applied = False  # first redo() of push(): already done by apply_first()
        else:
            self.apply()
        self.document._notify(self.change())

    def undo(self) -> None:
        self.revert()
        self.document._notify(self.change().inverse())


class MacroCommand(EditCommand):
    """Several commands applied as one undo step; all or nothing.

    The children are kept in a Python list (not parented QUndoCommands), so their Python
    objects stay alive and the document is told about the change once, not once per child.
    """

    def __init__(self, document: Document, text: str, commands: list[EditCommand]) -> None:
        super().__init__(document, text)
        self.commands = commands

    def apply(self) -> None:
        done: list[EditCommand] = []
        try:
            for command in self.commands:
                command.apply()
                done.append(command)
        except Exception:
            for command in reversed(done):
                command.revert()
            raise

    def revert(self) -> None:
        for command in reversed(self.commands):
            command.revert()

    def change(self) -> Change:
        result = Change()
        for command in self.commands:
            result = result.merge(command.change())
        return result


class StepMacroCommand(MacroCommand):
    """A macro whose children must each see the model as the previous ones left it while they
    are being built (paste, remove): children are appended one by one with :meth:`add`, each
    applied at once, so a failing child undoes the others."""

    def __init__(self, document: Document, text: str) -> None:
        super().__init__(document, text, [])

    def add(self, command: EditCommand) -> None:
        try:
            command.apply()
        except Exception:
            for done in reversed(self.commands):
                done.revert()
            self.commands.clear()
            raise
        self.commands.append(command)

    def apply_first(self) -> None:
        # the children were applied as they were added
        self._applied = True


# ---- states ------------------------------------------------------------------------------


class AddStateCommand(EditCommand):
    def __init__(self, document: Document, state: State, parent_id: str | None = None,
                 index: int | None = None) -> None:
        super().__init__(document, f"Add state {state.id}")
        self.state = state
        self.parent_id = parent_id
        self.index = index

    def apply(self) -> None:
        self.machine.add_state(self.state, self.parent_id, self.index)

    def revert(self) -> None:
        self.machine.remove_state(self.state.id)


class RemoveStateCommand(EditCommand):
    def __init__(self, document: Document, state_id: str) -> None:
        super().__init__(document, f"Remove state {state_id}")
        self.state_id = state_id
        self.record: RemovedState | None = None

    def apply(self) -> None:
        self.record = self.machine.remove_state(self.state_id)

    def revert(self) -> None:
        assert self.record is not None
        self.machine.restore_state(self.record)


class RenameStateCommand(EditCommand):
    def __init__(self, document: Document, old_id: str, new_id: str) -> None:
        super().__init__(document, f"Rename state {old_id} to {new_id}")
        self.old_id, self.new_id = old_id, new_id

    def apply(self) -> None:
        self.machine.rename_state(self.old_id, self.new_id)

    def revert(self) -> None:
        self.machine.rename_state(self.new_id, self.old_id)

    def change(self) -> Change:
        return Change(structure=True, renamed={self.old_id: self.new_id})


class MoveStatesCommand(EditCommand):
    """Move states to new centres and, optionally, into other containers (a drop).

    One drag is one undo step: commands with the same ``merge_key`` merge. Positions of every
    affected state (descendants too) are recorded before and after, so undo and redo restore
    them exactly; re-parentings are kept as :class:`ReparentStateCommand` steps, applied after
    the moves and undone before them.
    """

    ID = 1001

    def __init__(self, document: Document, positions: dict[str, tuple[float, float]],
                 merge_key: object = None,
                 parents: dict[str, str | None] | None = None) -> None:
        n = len(positions)
        super().__init__(document, "Move state" if n == 1 else f"Move {n} states")
        self.positions = dict(positions)
        self.parents = dict(parents or {})
        self.merge_key = merge_key
        self.before: dict[str, tuple[float, float]] = {}
        self.after: dict[str, tuple[float, float]] = {}
        self.reparents: list[ReparentStateCommand] = []
        self._done_once = False

    def _index(self) -> dict[str, State]:
        # one walk of the design for the whole command: a lookup per moved state would walk
        # it once each (a drag of a thousand states)
        return {s.id: s for s in self.machine.all_states()}

    def _affected(self, index: dict[str, State]) -> list[State]:
        # parents before descendants (document order), so setting a parent then its child
        # leaves each exactly where recorded
        seen: dict[str, State] = {}
        for state_id in self.positions:
            for s in index[state_id].walk():
                seen[s.id] = s
        return list(seen.values())

    def apply(self) -> None:
        if self._done_once:
            self._restore(self.after)
            for step in self.reparents:
                step.apply()
            return
        index = self._index()
        for state_id in self.positions:  # raises for an unknown id before any change
            if state_id not in index:
                raise ModelError(f"no state {state_id!r}")
        affected = self._affected(index)
        self.before = {s.id: (s.x, s.y) for s in affected}
        for state_id, (x, y) in self.positions.items():
            state = index[state_id]
            dx, dy = x - state.x, y - state.y
            for s in state.walk():
                s.x += dx
                s.y += dy
        self.after = {s.id: (s.x, s.y) for s in affected}
        try:
            for state_id, parent_id in self.parents.items():
                step = ReparentStateCommand(self.document, state_id, parent_id)
                step.apply()
                self.reparents.append(step)
        except Exception:
            for step in reversed(self.reparents):
                step.revert()
            self.reparents.clear()
            self._restore(self.before)
            raise
        self._done_once = True

    def revert(self) -> None:
        for step in reversed(self.reparents):
            step.revert()
        self._restore(self.before)

    def _restore(self, positions: dict[str, tuple[float, float]]) -> None:
        # every affected state is recorded (descendants too): each is set, none moved along
        index = self._index()
        for state_id, (x, y) in positions.items():
            state = index[state_id]
            state.x, state.y = x, y

    def change(self) -> Change:
        return Change(geometry=set(self.before) | set(self.after),
                      structure=bool(self.reparents))

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        if not isinstance(other, MoveStatesCommand) or self.merge_key is None:
            return False
        if other.merge_key != self.merge_key:
            return False
        for k, v in other.before.items():
            self.before.setdefault(k, v)
        self.after.update(other.after)
        self.positions.update(other.positions)
        self.reparents.extend(other.reparents)
        return True


class SetBoxesCommand(EditCommand):
    """Give many states new centres and (composites) sizes at once: an auto layout. Each state
    is set where the layout puts it (none is moved along with its parent), so undo and redo
    are one pass over the design whatever its size."""

    ID = 1010

    def __init__(self, document: Document, boxes: dict[str, tuple[float, float,
                                                                  float | None, float | None]],
                 text: str = "Auto layout", merge_key: object = None) -> None:
        super().__init__(document, text)
        self.boxes = dict(boxes)
        self.merge_key = merge_key
        self.old: dict[str, tuple[float, float, float | None, float | None]] = {}

    def _set(self, boxes: dict[str, tuple[float, float, float | None, float | None]]) -> None:
        index = {s.id: s for s in self.machine.all_states()}
        unknown = [i for i in boxes if i not in index]
        if unknown:
            raise ModelError(f"no state {unknown[0]!r}")
        for state_id, (x, y, w, h) in boxes.items():
            state = index[state_id]
            state.x, state.y, state.w, state.h = x, y, w, h

    def apply(self) -> None:
        index = {s.id: s for s in self.machine.all_states()}
        self.old = {i: (index[i].x, index[i].y, index[i].w, index[i].h)
                    for i in self.boxes if i in index}
        self._set(self.boxes)

    def revert(self) -> None:
        self._set(self.old)

    def change(self) -> Change:
        return Change(geometry=set(self.boxes))

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        # one resize gesture is one undo step
        if (not isinstance(other, SetBoxesCommand) or self.merge_key is None
                or other.merge_key != self.merge_key):
            return False
        for state_id, box in other.old.items():
            self.old.setdefault(state_id, box)
        self.boxes.update(other.boxes)
        return True


class ResizeStateCommand(EditCommand):
    ID = 1002

    def __init__(self, document: Document, state_id: str, w: float | None, h: float | None,
                 merge_key: object = None) -> None:
        super().__init__(document, f"Resize state {state_id}")
        self.state_id, self.size, self.merge_key = state_id, (w, h), merge_key
        self.old: tuple[float | None, float | None] | None = None

    def apply(self) -> None:
        old = self.machine.resize_state(self.state_id, *self.size)
        if self.old is None:
            self.old = old

    def revert(self) -> None:
        assert self.old is not None
        self.machine.resize_state(self.state_id, *self.old)

    def change(self) -> Change:
        return Change(geometry={self.state_id})

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        if (not isinstance(other, ResizeStateCommand) or self.merge_key is None
                or other.merge_key != self.merge_key or other.state_id != self.state_id):
            return False
        self.size = other.size
        return True


class ReparentStateCommand(EditCommand):
    def __init__(self, document: Document, state_id: str, parent_id: str | None,
                 index: int | None = None) -> None:
        where = parent_id if parent_id else "top level"
        super().__init__(document, f"Move state {state_id} into {where}")
        self.state_id, self.parent_id, self.index = state_id, parent_id, index
        self.old_parent: str | None = None
        self.old_index = 0
        self.old_initials: dict[str | None, str | None] = {}

    def apply(self) -> None:
        m = self.machine
        old_parent = m.parent_of(self.state_id)
        # remember every `initial` the model may clear, to restore them exactly
        self.old_initials = {None: m.initial}
        if old_parent is not None:
            self.old_initials[old_parent.id] = old_parent.initial
        self.old_parent, self.old_index = m.reparent_state(self.state_id, self.parent_id,
                                                           self.index)

    def revert(self) -> None:
        m = self.machine
        m.reparent_state(self.state_id, self.old_parent, self.old_index)
        for parent_id, initial in self.old_initials.items():
            m.set_initial(initial, parent_id)


class SetInitialCommand(EditCommand):
    def __init__(self, document: Document, state_id: str | None,
                 parent_id: str | None = None) -> None:
        super().__init__(document, f"Make {state_id} initial")
        self.state_id, self.parent_id = state_id, parent_id
        self.old: str | None = None

    def apply(self) -> None:
        if self.state_id is not None and self.parent_id is None:
            parent = self.machine.parent_of(self.state_id)
            self.parent_id = parent.id if parent else None
        self.old = self.machine.set_initial(self.state_id, self.parent_id)

    def revert(self) -> None:
        self.machine.set_initial(self.old, self.parent_id)

    def change(self) -> Change:
        ids = {i for i in (self.state_id, self.old) if i}
        if self.parent_id is None and not ids:
            first = self.machine.initial_state
            ids = {first.id} if first else set()
        # initial markers of the old and the new initial state change
        return Change(content=ids | ({self.parent_id} if self.parent_id else set()),
                      structure=True)


# ---- transitions -------------------------------------------------------------------------


class AddTransitionCommand(EditCommand):
    def __init__(self, document: Document, source_id: str, transition: Transition,
                 index: int | None = None) -> None:
        super().__init__(document, f"Add transition {transition.id}")
        self.source_id, self.transition, self.index = source_id, transition, index

    def apply(self) -> None:
        self.machine.add_transition(self.source_id, self.transition, self.index)

    def revert(self) -> None:
        self.machine.remove_transition(self.transition.id)


class RemoveTransitionCommand(EditCommand):
    def __init__(self, document: Document, transition_id: str) -> None:
        super().__init__(document, f"Remove transition {transition_id}")
        self.transition_id = transition_id
        self.record: tuple[str, int, Transition] | None = None

    def apply(self) -> None:
        self.record = self.machine.remove_transition(self.transition_id)

    def revert(self) -> None:
        assert self.record is not None
        source_id, index, transition = self.record
        self.machine.add_transition(source_id, transition, index)


class RenameTransitionCommand(EditCommand):
    def __init__(self, document: Document, old_id: str, new_id: str) -> None:
        super().__init__(document, f"Rename transition {old_id} to {new_id}")
        self.old_id, self.new_id = old_id, new_id

    def apply(self) -> None:
        self.machine.rename_transition(self.old_id, self.new_id)

    def revert(self) -> None:
        self.machine.rename_transition(self.new_id, self.old_id)

    def change(self) -> Change:
        return Change(structure=True, renamed={self.old_id: self.new_id})


class SetTargetCommand(EditCommand):
    def __init__(self, document: Document, transition_id: str, target: str | None) -> None:
        super().__init__(document, f"Set target of {transition_id}")
        self.transition_id, self.target = transition_id, target
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_transition_target(self.transition_id, self.target)

    def revert(self) -> None:
        self.machine.set_transition_target(self.transition_id, self.old)


class SetConditionCommand(EditCommand):
    """Set a condition; a run of typing with one ``merge_key`` is one undo step."""

    ID = 1003

    def __init__(self, document: Document, transition_id: str, cond: str,
                 lang: str | None = None, merge_key: object = None) -> None:
        super().__init__(document, f"Set condition of {transition_id}")
        self.transition_id, self.new, self.merge_key = transition_id, (cond, lang), merge_key
        self.old: tuple[str, str | None] | None = None

    def apply(self) -> None:
        old = self.machine.set_condition(self.transition_id, *self.new)
        if self.old is None:
            self.old = old

    def revert(self) -> None:
        assert self.old is not None
        self.machine.set_condition(self.transition_id, *self.old)

    def change(self) -> Change:
        return Change(content={self.transition_id})

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        if (not isinstance(other, SetConditionCommand) or self.merge_key is None
                or other.merge_key != self.merge_key
                or other.transition_id != self.transition_id):
            return False
        self.new = other.new
        return True


class MoveTransitionCommand(EditCommand):
    """Change a transition's priority (its index among its source's transitions)."""

    def __init__(self, document: Document, transition_id: str, new_index: int) -> None:
        super().__init__(document, f"Change priority of {transition_id}")
        self.transition_id, self.new_index = transition_id, new_index
        self.old_index = 0

    def apply(self) -> None:
        self.old_index = self.machine.move_transition(self.transition_id, self.new_index)

    def revert(self) -> None:
        self.machine.move_transition(self.transition_id, self.old_index)

    def change(self) -> Change:
        source, _ = self.machine.transition(self.transition_id)
        return Change(content={t.id for t in source.transitions})


# ---- actions -----------------------------------------------------------------------------


class AddActionCommand(EditCommand):
    def __init__(self, document: Document, state_id: str, action_id: str,
                 index: int | None = None, params: list[Param] | None = None) -> None:
        super().__init__(document, f"Add action {action_id} to {state_id}")
        self.state_id, self.action_id, self.index = state_id, action_id, index
        self.params = [Param(p.name, p.expr) for p in params or ()]
        self.at = 0

    def apply(self) -> None:
        self.at = self.machine.add_action(self.state_id, self.action_id, self.index)
        if self.params:
            try:
                self.machine.set_action_params(self.state_id, self.at, self.params)
            except ModelError:
                self.machine.remove_action(self.state_id, self.at)
                raise

    def revert(self) -> None:
        self.machine.remove_action(self.state_id, self.at)

    def change(self) -> Change:
        return Change(content={self.state_id})


class RemoveActionCommand(EditCommand):
    def __init__(self, document: Document, state_id: str, index: int) -> None:
        super().__init__(document, f"Remove action from {state_id}")
        self.state_id, self.index = state_id, index
        self.action_id = ""
        self.params: list[Param] = []

    def apply(self) -> None:
        removed = self.machine.remove_action(self.state_id, self.index)
        self.action_id, self.params = removed.id, removed.params

    def revert(self) -> None:
        at = self.machine.add_action(self.state_id, self.action_id, self.index)
        self.machine.set_action_params(self.state_id, at, self.params)  # its arguments too

    def change(self) -> Change:
        return Change(content={self.state_id})


class MoveActionCommand(EditCommand):
    def __init__(self, document: Document, state_id: str, old_index: int,
                 new_index: int) -> None:
        super().__init__(document, f"Reorder actions of {state_id}")
        self.state_id, self.old_index, self.new_index = state_id, old_index, new_index

    def apply(self) -> None:
        self.machine.move_action(self.state_id, self.old_index, self.new_index)

    def revert(self) -> None:
        self.machine.move_action(self.state_id, self.new_index, self.old_index)

    def change(self) -> Change:
        return Change(content={self.state_id})


class SetActionParamsCommand(EditCommand):
    """Give the action at ``index`` of a state these arguments (SPEC section 8.2)."""

    def __init__(self, document: Document, state_id: str, index: int,
                 params: list[Param]) -> None:
        super().__init__(document, f"Set arguments of an action of {state_id}")
        self.state_id, self.index = state_id, index
        self.params = [Param(p.name, p.expr) for p in params]
        self.old: list[Param] = []

    def apply(self) -> None:
        self.old = self.machine.set_action_params(self.state_id, self.index, self.params)

    def revert(self) -> None:
        self.machine.set_action_params(self.state_id, self.index, self.old)

    def change(self) -> Change:
        return Change(content={self.state_id})


class SetStateSrcCommand(EditCommand):
    """Make a state reuse a design file (SPEC section 8.3), or a plain state again (None)."""

    def __init__(self, document: Document, state_id: str, src: str | None) -> None:
        super().__init__(document, f"Reuse a design as {state_id}" if src
                         else f"Make {state_id} a plain state")
        self.state_id, self.src = state_id, src
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_state_src(self.state_id, self.src)

    def revert(self) -> None:
        self.machine.set_state_src(self.state_id, self.old)

    def change(self) -> Change:
        return Change(geometry={self.state_id}, content={self.state_id})


class SetStateEndCommand(EditCommand):
    """Mark a state as a target or aborted end of its design (None: unmark), which the
    transitions of the states above it read as state.done / state.aborted."""

    def __init__(self, document: Document, state_id: str, end: str | None) -> None:
        super().__init__(document, f"Mark {state_id} as {end}" if end
                         else f"Unmark {state_id}")
        self.state_id, self.end = state_id, end
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_state_end(self.state_id, self.end)

    def revert(self) -> None:
        self.machine.set_state_end(self.state_id, self.old)

    def change(self) -> Change:
        return Change(content={self.state_id})


class SetOverrideCommand(EditCommand):
    """Override (or, with None, stop overriding) a constant of the design a state reuses."""

    def __init__(self, document: Document, state_id: str, name: str, expr: str | None) -> None:
        super().__init__(document, f"Override {name} in {state_id}")
        self.state_id, self.name, self.expr = state_id, name, expr
        self.old: str | None = None
        self.at = 0

    def apply(self) -> None:
        names = [p.name for p in self.machine.state(self.state_id).overrides]
        self.at = names.index(self.name) if self.name in names else len(names)
        self.old = self.machine.set_override(self.state_id, self.name, self.expr)

    def revert(self) -> None:
        self.machine.set_override(self.state_id, self.name, self.old)
        overrides = self.machine.state(self.state_id).overrides
        if self.old is not None:  # back where it was in the file's order
            mine = next(p for p in overrides if p.name == self.name)
            overrides.remove(mine)
            overrides.insert(self.at, mine)

    def change(self) -> Change:
        return Change(content={self.state_id})


# ---- view data: colours, collapsed composites, notes ---------------------------------------


class SetStateColorCommand(EditCommand):
    """Draw states in a colour (None: the default colours), one undo step for all of them."""

    def __init__(self, document: Document, state_ids: list[str], color: str | None) -> None:
        super().__init__(document, "Reset colour" if color is None else
                         f"Colour {state_ids[0]}" if len(state_ids) == 1
                         else f"Colour {len(state_ids)} states")
        self.state_ids, self.color = list(state_ids), color
        self.old: dict[str, str | None] = {}

    def apply(self) -> None:
        old: dict[str, str | None] = {}
        try:
            for state_id in self.state_ids:
                old[state_id] = self.machine.set_state_color(state_id, self.color)
        except ModelError:
            for state_id, color in old.items():
                self.machine.set_state_color(state_id, color)
            raise
        self.old = old

    def revert(self) -> None:
        for state_id, color in self.old.items():
            self.machine.set_state_color(state_id, color)

    def change(self) -> Change:
        return Change(view=set(self.state_ids))


class SetCollapsedCommand(EditCommand):
    """Draw a composite closed (its children hidden) or open again."""

    def __init__(self, document: Document, state_id: str, collapsed: bool) -> None:
        super().__init__(document, f"{'Collapse' if collapsed else 'Expand'} {state_id}")
        self.state_id, self.collapsed = state_id, collapsed
        self.old = False

    def apply(self) -> None:
        self.old = self.machine.set_collapsed(self.state_id, self.collapsed)

    def revert(self) -> None:
        self.machine.set_collapsed(self.state_id, self.old)

    def change(self) -> Change:
        return Change(view={self.state_id})


class AddNoteCommand(EditCommand):
    def __init__(self, document: Document, note: Note) -> None:
        super().__init__(document, "Add note")
        self.note = note

    def apply(self) -> None:
        self.machine.add_note(self.note)

    def revert(self) -> None:
        self.machine.remove_note(self.note.id)

    def change(self) -> Change:
        return Change(view={self.note.id})


class RemoveNoteCommand(EditCommand):
    def __init__(self, document: Document, note_id: str) -> None:
        super().__init__(document, "Delete note")
        self.note_id = note_id
        self.removed: tuple[int, Note] | None = None

    def apply(self) -> None:
        self.removed = self.machine.remove_note(self.note_id)

    def revert(self) -> None:
        assert self.removed is not None
        index, note = self.removed
        self.machine.add_note(note, index)

    def change(self) -> Change:
        return Change(view={self.note_id})


class SetNoteTextCommand(EditCommand):
    def __init__(self, document: Document, note_id: str, text: str) -> None:
        super().__init__(document, "Edit note")
        self.note_id, self.new_text = note_id, text
        self.old = ""

    def apply(self) -> None:
        self.old = self.machine.set_note_text(self.note_id, self.new_text)

    def revert(self) -> None:
        self.machine.set_note_text(self.note_id, self.old)

    def change(self) -> Change:
        return Change(view={self.note_id})


class SetNoteBoxCommand(EditCommand):
    """Move or resize a note; one drag (one ``merge_key``) is one undo step."""

    ID = 1003

    def __init__(self, document: Document, note_id: str,
                 box: tuple[float, float, float, float], text: str = "Move note",
                 merge_key: object = None) -> None:
        super().__init__(document, text)
        self.note_id, self.box, self.merge_key = note_id, box, merge_key
        self.old: tuple[float, float, float, float] | None = None

    def apply(self) -> None:
        old = self.machine.set_note_box(self.note_id, *self.box)
        if self.old is None:
            self.old = old

    def revert(self) -> None:
        assert self.old is not None
        self.machine.set_note_box(self.note_id, *self.old)

    def change(self) -> Change:
        return Change(view={self.note_id})

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        if (not isinstance(other, SetNoteBoxCommand) or self.merge_key is None
                or other.merge_key != self.merge_key or other.note_id != self.note_id):
            return False
        self.box = other.box
        return True


# ---- the machine -------------------------------------------------------------------------


class SetOrderCommand(EditCommand):
    """The machine's step order (SPEC section 8.4); None: not written, act-decide."""

    def __init__(self, document: Document, order: str | None) -> None:
        super().__init__(document, "Set step order")
        self.order = order
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_order(self.order)

    def revert(self) -> None:
        self.machine.set_order(self.old)

    def change(self) -> Change:
        return Change(content={""})


class SetMachineNameCommand(EditCommand):
    def __init__(self, document: Document, name: str) -> None:
        super().__init__(document, "Rename machine")
        self.name = name
        self.old = ""

    def apply(self) -> None:
        self.old = self.machine.set_name(self.name)

    def revert(self) -> None:
        self.machine.set_name(self.old)

    def change(self) -> Change:
        return Change(content={""})


class SetPlatformCommand(EditCommand):
    def __init__(self, document: Document, platform: str | None) -> None:
        super().__init__(document, "Set platform")
        self.platform = platform
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_platform(self.platform)
        self.document._reload_profile()

    def revert(self) -> None:
        self.machine.set_platform(self.old)
        self.document._reload_profile()

    def change(self) -> Change:
        return Change(content={""})


class SetConstantCommand(EditCommand):
    def __init__(self, document: Document, constant_id: str, expr: str) -> None:
        super().__init__(document, f"Set constant {constant_id}")
        self.constant_id, self.expr = constant_id, expr
        self.old: str | None = None

    def apply(self) -> None:
        self.old = self.machine.set_constant(self.constant_id, self.expr)

    def revert(self) -> None:
        if self.old is None:
            self.machine.remove_constant(self.constant_id)
        else:
            self.machine.set_constant(self.constant_id, self.old)

    def change(self) -> Change:
        return Change(content={""})


class RemoveConstantCommand(EditCommand):
    def __init__(self, document: Document, constant_id: str) -> None:
        super().__init__(document, f"Remove constant {constant_id}")
        self.constant_id = constant_id
        self.record: tuple[int, Constant] | None = None

    def apply(self) -> None:
        self.record = self.machine.remove_constant(self.constant_id)

    def revert(self) -> None:
        assert self.record is not None  # the undo stack applies before it reverts
        index, constant = self.record
        self.machine.constants.insert(index, constant)

    def change(self) -> Change:
        return Change(content={""})
