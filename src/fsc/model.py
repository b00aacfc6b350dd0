"""The design model (SPEC section 1): plain dataclasses, no Qt, no I/O.

A :class:`Machine` holds top-level :class:`State` objects; a state holds its :class:`Action`
references, its outgoing :class:`Transition` objects (priority = list order) and, when composite,
child states. Every reader produces this model and every writer, the engine, the code generators
and the designer consume it.

The editing operations the designer calls are methods of :class:`Machine`. Each one validates
first and changes nothing when it refuses (raising :class:`~fsc.errors.ModelError`), and each
destructive one returns what is needed to undo it exactly. Readers build the dataclasses
directly, so a file with errors still loads and the checker can report them.

Source positions (``Source``) are kept for diagnostics but never take part in equality: a design
read back from what we wrote equals the original.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field

from fsc.errors import ModelError
from fsc.quoting import brief

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def is_identifier(text: str) -> bool:
    return bool(IDENTIFIER.match(text))


def is_full_id(text: str) -> bool:
    """An id as back ends see it after includes are resolved: identifiers joined by dots
    (``Recover.Stand``, SPEC section 8.3); a design's own ids are identifiers."""
    return all(IDENTIFIER.match(part) for part in text.split("."))


def require_identifier(text: str, what: str) -> None:
    if not is_identifier(text):
        raise ModelError(
            f"{what} {text!r} is not a valid identifier: use letters, digits and '_', "
            "not starting with a digit"
        )


# An entity or character reference inside an XML attribute value (`&lt;`, `&#10;`, `&#x3c;`).
# The reader repairs a bare `&` that does not start one, so offsets agree with this pattern.
ENTITY_REFERENCE = re.compile(r"&(?:#[0-9]+|#x[0-9A-Fa-f]+|[A-Za-z_][A-Za-z0-9_.-]*);")


@dataclass
class Source:
    """Where an element stands in the file it was read from (1-based line and column)."""

    line: int
    column: int = 1
    attributes: dict[str, tuple[int, int]] = field(default_factory=dict)
    """Attribute name -> (line, column) of the attribute's value (first character inside
    the quotes), so a condition diagnostic can add its offset."""
    raw: dict[str, str] = field(default_factory=dict)
    """Attribute name -> the value's text as written in the file (entity references not yet
    decoded, line ends normalised to ``\\n``), for :meth:`locate`."""
    file: str | None = None
    """The file the element was read from when it is not the design's own: set on the
    elements an include brought in (:mod:`fsc.includes`); None: the design's file."""

    def of(self, attribute: str) -> tuple[int, int]:
        return self.attributes.get(attribute, (self.line, self.column))

    def locate(self, attribute: str, offset: int) -> tuple[int, int]:
        """(line, column) in the file of character ``offset`` (0-based) of the *decoded*
        value of ``attribute``.

        Each entity reference (``&lt;``, ``&#10;``) stands for one decoded character, and a
        newline written inside the value moves to the next line. An offset at or past the end
        gives the position just after the value; without the raw text (a design not read from
        a file) the offset is added to the value's column.
        """
        line, column = self.of(attribute)
        raw = self.raw.get(attribute)
        if raw is None:
            return line, column + max(offset, 0)
        i = 0
        for _ in range(max(offset, 0)):
            if i >= len(raw):
                break
            m = ENTITY_REFERENCE.match(raw, i) if raw[i] == "&" else None
            end = m.end() if m else i + 1
            for ch in raw[i:end]:
                if ch == "\n":
                    line, column = line + 1, 1
                else:
                    column += 1
            i = end
        return line, column


def _source_field():
    return field(default=None, compare=False, repr=False)


@dataclass
class Param:
    """``<param name="x" expr="robot.ball.x"/>``: an action's argument (an expression of the
    condition language, evaluated just before the action runs, SPEC section 8.2), or, inside
    an including state, a constant override of the sub-design (``expr`` is a literal)."""

    name: str
    expr: str
    source: Source | None = _source_field()


@dataclass
class Action:
    """A reference, by id, to a behaviour the platform provides; runs for one planner step."""

    id: str
    params: list[Param] = field(default_factory=list)
    """Arguments in document order (SPEC section 8.2); empty: none given."""
    source: Source | None = _source_field()

    def param(self, name: str) -> Param | None:
        return next((p for p in self.params if p.name == name), None)


@dataclass
class Transition:
    """An outgoing transition of the state that holds it; priority is its list position."""

    id: str
    target: str | None = None
    """Target state id; None: a targetless transition (taken, it leaves the state as it is)."""
    cond: str = ""
    """Condition text as written in the design (SPEC section 4); empty: always true."""
    lang: str | None = None
    """When set (e.g. ``"cpp"``), ``cond`` is raw code for that target, passed verbatim."""
    source: Source | None = _source_field()


@dataclass
class State:
    id: str
    x: float = 0.0
    y: float = 0.0
    """Centre of the state's box on the canvas, in scene units (absolute, also for children)."""
    w: float | None = None
    h: float | None = None
    """Size of a composite state's container; None: default size."""
    actions: list[Action] = field(default_factory=list)
    transitions: list[Transition] = field(default_factory=list)
    children: list[State] = field(default_factory=list)
    initial: str | None = None
    """Initial child id of a composite state; None: its first child."""
    src: str | None = None
    """A design reused as this state (SPEC section 8.3): a ``.fsc`` path relative to the
    including file. Such a state has no children of its own in the file; its contents come
    from the sub-design (:mod:`fsc.includes` resolves them)."""
    end: str | None = None
    """``"target"`` or ``"aborted"``: reaching this state ends the design it is part of, as
    CABSL's ``target_state`` / ``aborted_state``; the state holding it reads that as
    ``state.done`` / ``state.aborted`` (:mod:`fsc.ends`). None: an ordinary state."""
    overrides: list[Param] = field(default_factory=list)
    """Constant overrides of the included sub-design (``expr`` a literal), document order."""
    color: str | None = None
    """The colour its box is drawn in, ``#rrggbb`` (designer view data, written in the
    designer's namespace); None: the default colours."""
    collapsed: bool = False
    """A composite drawn as a closed box, its children hidden (designer view data)."""
    source: Source | None = _source_field()

    @property
    def is_composite(self) -> bool:
        return bool(self.children)

    @property
    def is_include(self) -> bool:
        return self.src is not None

    @property
    def initial_child(self) -> State | None:
        """The child entered when this state is entered (SPEC section 2), if composite."""
        if not self.children:
            return None
        if self.initial is not None:
            for child in self.children:
                if child.id == self.initial:
                    return child
        return self.children[0]

    def walk(self) -> Iterator[State]:
        """This state and all its descendants, depth first, in document order."""
        return _depth_first([self])


def _depth_first(states: list[State]) -> Iterator[State]:
    # An explicit stack, not nested generators: the checker walks the whole tree several
    # times per check, and a generator per level made each walk several times slower.
    stack = states[::-1]
    while stack:
        state = stack.pop()
        yield state
        if state.children:
            stack.extend(reversed(state.children))


COLOR = re.compile(r"#[0-9a-f]{6}\Z")
"""A state's colour as the file holds it: ``#rrggbb``, lower case."""


def normal_color(text: str) -> str:
    """``text`` as a state colour (``#RRGGBB`` or ``#rrggbb``, lower-cased); ModelError
    for anything else."""
    color = text.strip().lower()
    if not COLOR.match(color):
        raise ModelError(f"colour {brief(text)!r} is not of the form #rrggbb")
    return color


@dataclass
class Note:
    """A text box on the canvas: a remark for the people reading the design, no part of the
    behaviour (designer view data, written in the designer's namespace). ``x``, ``y`` is its
    centre, as for a state."""

    id: str
    text: str = ""
    x: float = 0.0
    y: float = 0.0
    w: float = 200.0
    h: float = 80.0
    source: Source | None = _source_field()


NOTE_MIN = (60.0, 30.0)
"""The smallest size of a note's box."""


@dataclass
class Constant:
    """A design-level constant: ``<data id="threshold" expr="0.3"/>``."""

    id: str
    expr: str
    """A literal as written: a number, ``true`` or ``false``."""
    source: Source | None = _source_field()

    @property
    def value(self) -> bool | int | float:
        """The literal's value; raises ModelError when ``expr`` is not a literal."""
        return parse_literal(self.expr)


# The literals every back end reads the same way: Python's int()/float() would also take
# "1_000", "007", "nan" or non-ASCII digits, which C++ and ECMAScript read otherwise or refuse.
_INT_LITERAL = re.compile(r"[+-]?(?:0|[1-9][0-9]*)\Z", re.ASCII)
_FLOAT_LITERAL = re.compile(
    r"[+-]?(?:(?:0|[1-9][0-9]*)(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z", re.ASCII)


MAX_STATE_DEPTH = 250
"""How deep states may nest. The ``.fsc`` and SCXML readers stop at 256 nested XML elements, and
below a state sit up to four more levels (SCXML's ``onentry``/``send``/``param``, an action's
``param``): a design at most this deep is saved, exported and read back alike."""


def nesting_depth(states: list[State]) -> int:
    """How many levels ``states`` and their descendants span (0 for none); no recursion."""
    deepest, level = 0, list(states)
    while level:
        deepest += 1
        level = [c for s in level for c in s.children]
    return deepest


def require_shallow(machine: Machine) -> None:
    """ModelError when the states nest deeper than MAX_STATE_DEPTH."""
    depth = nesting_depth(machine.states)
    if depth > MAX_STATE_DEPTH:
        raise ModelError(f"states nest {depth} deep; at most {MAX_STATE_DEPTH} levels can be "
                         "saved and read back: move some states up a level")


def parse_literal(text: str) -> bool | int | float:
    t = text.strip()
    if t == "true":
        return True
    if t == "false":
        return False
    if _INT_LITERAL.match(t):
        # ints are 64-bit in every back end (a bigger one ran as a Python big int and broke
        # the C++ build); the length check comes first: int() of 5,000 digits refuses itself
        whole = int(t) if len(t) <= 21 else None
        if whole is None or not -(2**63) <= whole < 2**63:
            raise ModelError(f"{brief(t)} does not fit a 64-bit int (from -2**63 to "
                             "2**63 - 1)")
        return whole
    if not _FLOAT_LITERAL.match(t):
        raise ModelError(f"{brief(text)} is not a literal (a number such as 3 or -0.25, true "
                         "or false)")
    value = float(t)
    if value in (float("inf"), float("-inf")):
        raise ModelError(f"{brief(text)} is not a finite number")
    return value


def _set_param(params: list[Param], name: str, expr: str | None) -> str | None:
    for i, p in enumerate(params):
        if p.name == name:
            old = p.expr
            if expr is None:
                del params[i]
            else:
                p.expr = expr
            return old
    if expr is not None:
        params.append(Param(name, expr))
    return None


@dataclass
class RemovedState:
    """Everything :meth:`Machine.remove_state` took away, for :meth:`Machine.restore_state`."""

    state: State
    parent_id: str | None
    index: int
    incoming: list[tuple[str, int, Transition]]
    """(source state id, index in its list, transition) of each transition that pointed into
    the removed subtree from outside it, in the order they were removed."""
    was_initial: bool
    parent_initial: str | None


ACT_DECIDE = "act-decide"
DECIDE_ACT = "decide-act"
STEP_ORDERS = (ACT_DECIDE, DECIDE_ACT)
"""The values of the root attribute ``order`` (SPEC section 8.4); the first is the default."""

END_TARGET = "target"
END_ABORTED = "aborted"
ENDS = (END_TARGET, END_ABORTED)
"""The values of a state's ``end`` marking (``fsc:end`` in the file)."""


@dataclass
class Machine:
    """A finite state controller: the whole design."""

    name: str = ""
    states: list[State] = field(default_factory=list)
    initial: str | None = None
    """Initial top-level state id; None: the first state."""
    platform: str | None = None
    """Built-in profile name or a path relative to the design file."""
    constants: list[Constant] = field(default_factory=list)
    order: str | None = None
    """Step order as written (``act-decide`` or ``decide-act``); None: not written, the
    default act-decide. Kept as written so a file reads and writes back unchanged."""
    notes: list[Note] = field(default_factory=list)
    """Text boxes on the canvas (no part of the behaviour), drawing order."""
    source: Source | None = _source_field()

    # ---- queries -------------------------------------------------------------------------

    @property
    def initial_state(self) -> State | None:
        if self.initial is not None:
            for state in self.states:
                if state.id == self.initial:
                    return state
            return None
        return self.states[0] if self.states else None

    @property
    def step_order(self) -> str:
        """The effective step order: ``decide-act`` only when the design says so."""
        return DECIDE_ACT if self.order == DECIDE_ACT else ACT_DECIDE

    def all_states(self) -> Iterator[State]:
        """Every state, nested ones included, depth first in document order."""
        return _depth_first(self.states)

    def includes(self) -> Iterator[State]:
        """The states that reuse another design (``src=``), document order."""
        return (s for s in self.all_states() if s.src is not None)

    def uses_behaviour_v2(self) -> bool:
        """True when the design uses a SPEC section 8 feature in its own file: a step order,
        an action parameter or an include (``state.time`` in a condition is not looked for
        here; the condition analysis sees it)."""
        return self.order is not None or any(
            s.src is not None or any(a.params for a in s.actions) for s in self.all_states())

    def all_transitions(self) -> Iterator[tuple[State, Transition]]:
        for state in self.all_states():
            for transition in state.transitions:
                yield state, transition

    def find_state(self, state_id: str) -> State | None:
        for state in self.all_states():
            if state.id == state_id:
                return state
        return None

    def state(self, state_id: str) -> State:
        found = self.find_state(state_id)
        if found is None:
            raise ModelError(f"no state {state_id!r}")
        return found

    def find_transition(self, transition_id: str) -> tuple[State, Transition] | None:
        for state, transition in self.all_transitions():
            if transition.id == transition_id:
                return state, transition
        return None

    def transition(self, transition_id: str) -> tuple[State, Transition]:
        found = self.find_transition(transition_id)
        if found is None:
            raise ModelError(f"no transition {transition_id!r}")
        return found

    def parent_of(self, state_id: str) -> State | None:
        """The composite state that directly contains ``state_id``; None for top level."""
        # one depth-first walk that stops at the state (not a look at every state's
        # children: a drop into a composite asks this a few times per state dropped)
        def visit(states: list[State], parent: State | None) -> tuple[bool, State | None]:
            for state in states:
                if state.id == state_id:
                    return True, parent
                if state.children:
                    found = visit(state.children, state)
                    if found[0]:
                        return found
            return False, None

        return visit(self.states, None)[1]

    def siblings_of(self, parent_id: str | None) -> list[State]:
        return self.states if parent_id is None else self.state(parent_id).children

    def ancestors(self, state_id: str) -> list[State]:
        """The chain from the top-level state down to ``state_id`` itself, outermost first."""
        chain: list[State] = []

        def visit(states: list[State]) -> bool:
            for state in states:
                chain.append(state)
                if state.id == state_id or visit(state.children):
                    return True
                chain.pop()
            return False

        if not visit(self.states):
            raise ModelError(f"no state {state_id!r}")
        return chain

    def state_ids(self) -> set[str]:
        return {state.id for state in self.all_states()}

    def transition_ids(self) -> set[str]:
        return {transition.id for _, transition in self.all_transitions()}

    def note_ids(self) -> set[str]:
        return {note.id for note in self.notes}

    def find_note(self, note_id: str) -> Note | None:
        return next((n for n in self.notes if n.id == note_id), None)

    def note(self, note_id: str) -> Note:
        note = self.find_note(note_id)
        if note is None:
            raise ModelError(f"no note {note_id!r}")
        return note

    def unique_id(self, prefix: str, taken: set[str] | None = None) -> str:
        """A fresh id ``prefix``, ``prefix1``, ``prefix2``... unused by states, transitions
        and notes."""
        used = self.state_ids() | self.transition_ids() | self.note_ids() | (taken or set())
        if prefix not in used:
            return prefix
        n = 1
        while f"{prefix}{n}" in used:
            n += 1
        return f"{prefix}{n}"

    # ---- editing: states -----------------------------------------------------------------

    def _require_new_state_ids(self, state: State) -> None:
        existing = self.state_ids()
        seen: set[str] = set()
        for s in state.walk():
            require_identifier(s.id, "state id")
            if s.id in existing or s.id in seen:
                raise ModelError(f"a state with id {s.id!r} already exists")
            seen.add(s.id)
        transition_ids = self.transition_ids()
        for s in state.walk():
            for t in s.transitions:
                require_identifier(t.id, "transition id")
                if t.id in transition_ids:
                    raise ModelError(f"a transition with id {t.id!r} already exists")
                transition_ids.add(t.id)

    def _require_room(self, parent_id: str | None, state: State) -> None:
        """ModelError when ``state``'s subtree under ``parent_id`` would nest too deep."""
        above = 0 if parent_id is None else len(self.ancestors(parent_id))
        if above + nesting_depth([state]) > MAX_STATE_DEPTH:
            raise ModelError(f"states may nest at most {MAX_STATE_DEPTH} deep (files deeper "
                             "than that cannot be read back)")

    def add_state(self, state: State, parent_id: str | None = None,
                  index: int | None = None) -> State:
        """Insert ``state`` (with its subtree) at top level or into ``parent_id``."""
        self._require_new_state_ids(state)
        self._require_room(parent_id, state)
        siblings = self.siblings_of(parent_id)
        siblings.insert(len(siblings) if index is None else index, state)
        return state

    def remove_state(self, state_id: str) -> RemovedState:
        """Remove a state and its subtree, and every transition into it from outside."""
        state = self.state(state_id)
        parent = self.parent_of(state_id)
        siblings = self.siblings_of(parent.id if parent else None)
        index = siblings.index(state)
        removed_ids = {s.id for s in state.walk()}
        incoming: list[tuple[str, int, Transition]] = []
        for source in list(self.all_states()):
            if source.id in removed_ids:
                continue
            for i in range(len(source.transitions) - 1, -1, -1):
                t = source.transitions[i]
                if t.target in removed_ids:
                    incoming.append((source.id, i, t))
                    del source.transitions[i]
        record = RemovedState(
            state=state,
            parent_id=parent.id if parent else None,
            index=index,
            incoming=incoming,
            was_initial=(self.initial == state_id),
            parent_initial=parent.initial if parent else None,
        )
        del siblings[index]
        if self.initial == state_id:
            self.initial = None
        if parent is not None and parent.initial == state_id:
            parent.initial = None
        return record

    def restore_state(self, record: RemovedState) -> None:
        """Undo :meth:`remove_state` exactly."""
        self.siblings_of(record.parent_id).insert(record.index, record.state)
        for source_id, i, t in reversed(record.incoming):
            self.state(source_id).transitions.insert(i, t)
        if record.was_initial:
            self.initial = record.state.id
        if record.parent_id is not None:
            self.state(record.parent_id).initial = record.parent_initial

    def rename_state(self, old_id: str, new_id: str) -> None:
        """Rename a state; every transition into it and every ``initial`` follow."""
        state = self.state(old_id)
        if new_id == old_id:
            return
        require_identifier(new_id, "state id")
        if self.find_state(new_id) is not None:
            raise ModelError(f"a state with id {new_id!r} already exists")
        state.id = new_id
        for _, t in self.all_transitions():
            if t.target == old_id:
                t.target = new_id
        if self.initial == old_id:
            self.initial = new_id
        for s in self.all_states():
            if s.initial == old_id:
                s.initial = new_id

    def move_state(self, state_id: str, x: float, y: float) -> tuple[float, float]:
        """Move a state (its children move with it); returns the old position."""
        state = self.state(state_id)
        old = (state.x, state.y)
        dx, dy = x - state.x, y - state.y
        for s in state.walk():
            s.x += dx
            s.y += dy
        return old

    def resize_state(self, state_id: str, w: float | None, h: float | None
                     ) -> tuple[float | None, float | None]:
        state = self.state(state_id)
        old = (state.w, state.h)
        state.w, state.h = w, h
        return old

    def reparent_state(self, state_id: str, new_parent_id: str | None,
                       index: int | None = None) -> tuple[str | None, int]:
        """Move a state into a composite state (or to top level); returns (old parent, index).

        Transitions keep their targets: ids are unique machine-wide, so nothing dangles.
        """
        state = self.state(state_id)
        if new_parent_id is not None:
            new_parent = self.state(new_parent_id)
            if any(s.id == new_parent_id for s in state.walk()):
                raise ModelError(f"cannot move {state_id!r} into itself or its own descendant")
        self._require_room(new_parent_id, state)
        old_parent = self.parent_of(state_id)
        old_siblings = self.siblings_of(old_parent.id if old_parent else None)
        old_index = old_siblings.index(state)
        del old_siblings[old_index]
        new_siblings = self.states if new_parent_id is None else new_parent.children
        new_siblings.insert(len(new_siblings) if index is None else index, state)
        if self.initial == state_id and new_parent_id is not None:
            self.initial = None
        if old_parent is not None and old_parent.initial == state_id:
            old_parent.initial = None
        return (old_parent.id if old_parent else None), old_index

    def set_initial(self, state_id: str | None, parent_id: str | None = None) -> str | None:
        """Make ``state_id`` the initial state of the machine or of ``parent_id``; returns the
        previous value. ``state_id`` None means "the first one"."""
        if state_id is not None:
            parent = self.parent_of(state_id)
            self.state(state_id)
            actual_parent = parent.id if parent else None
            if parent_id is None:
                parent_id = actual_parent
            elif parent_id != actual_parent:
                raise ModelError(f"{state_id!r} is not a child of {parent_id!r}")
        if parent_id is None:
            old, self.initial = self.initial, state_id
        else:
            parent_state = self.state(parent_id)
            old, parent_state.initial = parent_state.initial, state_id
        return old

    # ---- editing: transitions ------------------------------------------------------------

    def add_transition(self, source_id: str, transition: Transition,
                       index: int | None = None) -> Transition:
        """Add an outgoing transition; by default it goes last (lowest priority)."""
        source = self.state(source_id)
        require_identifier(transition.id, "transition id")
        if self.find_transition(transition.id) is not None:
            raise ModelError(f"a transition with id {transition.id!r} already exists")
        if transition.target is not None:
            self.state(transition.target)
        source.transitions.insert(len(source.transitions) if index is None else index,
                                  transition)
        return transition

    def remove_transition(self, transition_id: str) -> tuple[str, int, Transition]:
        """Remove a transition; returns (source id, index, transition) for undo."""
        source, transition = self.transition(transition_id)
        index = source.transitions.index(transition)
        del source.transitions[index]
        return source.id, index, transition

    def rename_transition(self, old_id: str, new_id: str) -> None:
        _, transition = self.transition(old_id)
        if new_id == old_id:
            return
        require_identifier(new_id, "transition id")
        if self.find_transition(new_id) is not None:
            raise ModelError(f"a transition with id {new_id!r} already exists")
        transition.id = new_id

    def move_transition(self, transition_id: str, new_index: int) -> int:
        """Change a transition's priority (its index in the source's list); returns the old."""
        source, transition = self.transition(transition_id)
        if not 0 <= new_index < len(source.transitions):
            raise ModelError(
                f"priority {new_index + 1} is out of range 1..{len(source.transitions)}")
        old = source.transitions.index(transition)
        source.transitions.insert(new_index, source.transitions.pop(old))
        return old

    def set_transition_target(self, transition_id: str, target: str | None) -> str | None:
        _, transition = self.transition(transition_id)
        if target is not None:
            self.state(target)
        old, transition.target = transition.target, target
        return old

    def set_condition(self, transition_id: str, cond: str, lang: str | None = None
                      ) -> tuple[str, str | None]:
        """Set a transition's condition text (checked elsewhere); returns the old (cond, lang)."""
        _, transition = self.transition(transition_id)
        old = (transition.cond, transition.lang)
        transition.cond, transition.lang = cond, lang
        return old

    # ---- editing: actions ----------------------------------------------------------------

    def add_action(self, state_id: str, action_id: str, index: int | None = None) -> int:
        """Append (or insert) an action reference; returns its index."""
        require_identifier(action_id, "action id")
        actions = self.state(state_id).actions
        i = len(actions) if index is None else min(max(index, 0), len(actions))
        actions.insert(i, Action(action_id))
        return i

    def set_action(self, state_id: str, index: int, action_id: str) -> str:
        """Replace the action at ``index`` by ``action_id``; returns the old id."""
        require_identifier(action_id, "action id")
        actions = self.state(state_id).actions
        if not 0 <= index < len(actions):
            raise ModelError(f"state {state_id!r} has no action at position {index + 1}")
        old, actions[index].id = actions[index].id, action_id
        return old

    def _action_at(self, state_id: str, index: int) -> Action:
        actions = self.state(state_id).actions
        if not 0 <= index < len(actions):
            raise ModelError(f"state {state_id!r} has no action at position {index + 1}")
        return actions[index]

    def set_action_param(self, state_id: str, index: int, name: str, expr: str | None
                         ) -> str | None:
        """Give (or change, or with None remove) parameter ``name`` of the action at
        ``index``; a new one goes last. Returns the old expr (None: there was none). The
        expression is checked elsewhere (the checker), as conditions are."""
        require_identifier(name, "parameter name")
        return _set_param(self._action_at(state_id, index).params, name, expr)

    def set_action_params(self, state_id: str, index: int, params: list[Param]
                          ) -> list[Param]:
        """Replace all parameters of the action at ``index``; returns the old list."""
        for p in params:
            require_identifier(p.name, "parameter name")
        action = self._action_at(state_id, index)
        old, action.params = action.params, list(params)
        return old

    def remove_action(self, state_id: str, index: int) -> Action:
        actions = self.state(state_id).actions
        if not 0 <= index < len(actions):
            raise ModelError(f"state {state_id!r} has no action at position {index + 1}")
        return actions.pop(index)

    def move_action(self, state_id: str, old_index: int, new_index: int) -> None:
        actions = self.state(state_id).actions
        if not (0 <= old_index < len(actions) and 0 <= new_index < len(actions)):
            raise ModelError(f"action position out of range 1..{len(actions)}")
        actions.insert(new_index, actions.pop(old_index))

    # ---- editing: the machine -----------------------------------------------------------

    def set_name(self, name: str) -> str:
        """Rename the machine (free text, e.g. "Striker"); returns the old name."""
        old, self.name = self.name, name
        return old

    def set_order(self, order: str | None) -> str | None:
        """Set the step order (None: unset, the default act-decide); returns the old one."""
        if order is not None and order not in STEP_ORDERS:
            raise ModelError(f"step order {order!r} is not one of {', '.join(STEP_ORDERS)}")
        old, self.order = self.order, order
        return old

    def set_state_end(self, state_id: str, end: str | None) -> str | None:
        """Mark a state as a target or aborted end of its design (None: unmark); returns
        the old marking."""
        if end is not None and end not in ENDS:
            raise ModelError(f"end {end!r} is not one of {', '.join(ENDS)}")
        state = self.state(state_id)
        old, state.end = state.end, end
        return old

    def set_state_src(self, state_id: str, src: str | None) -> str | None:
        """Make a state reuse the design at ``src`` (relative to this design's file), or with
        None a plain state again; returns the old src. A state with children cannot."""
        state = self.state(state_id)
        if src is not None:
            if not src.strip():
                raise ModelError("an include path cannot be blank (use None for none)")
            if state.children:
                raise ModelError(f"state {state_id!r} has child states: a state that reuses "
                                 "a design takes its contents from that design")
        old, state.src = state.src, src
        return old

    def set_override(self, state_id: str, name: str, expr: str | None) -> str | None:
        """Override (or with None stop overriding) constant ``name`` of the design included
        by ``state_id``; returns the old expr (None: there was none)."""
        require_identifier(name, "constant id")
        if expr is not None:
            parse_literal(expr)
        return _set_param(self.state(state_id).overrides, name, expr)

    def set_state_color(self, state_id: str, color: str | None) -> str | None:
        """Draw a state in ``color`` (``#rrggbb``; None: the default colours); returns the
        old colour."""
        state = self.state(state_id)
        old, state.color = state.color, None if color is None else normal_color(color)
        return old

    def set_collapsed(self, state_id: str, collapsed: bool) -> bool:
        """Draw a composite state closed (its children hidden) or open; returns the old
        flag. Only a composite can be collapsed."""
        state = self.state(state_id)
        if collapsed and not state.children:
            raise ModelError(f"state {state_id!r} has no child states to hide")
        old, state.collapsed = state.collapsed, bool(collapsed)
        return old

    def set_platform(self, platform: str | None) -> str | None:
        """Name the platform profile (built-in name or relative path); returns the old one."""
        if platform is not None and not platform.strip():
            raise ModelError("a platform reference cannot be blank (use None for no platform)")
        old, self.platform = self.platform, platform
        return old

    # ---- editing: constants --------------------------------------------------------------

    def set_constant(self, constant_id: str, expr: str) -> str | None:
        """Add or change a design constant; returns the old expr (None: it was new)."""
        require_identifier(constant_id, "constant id")
        parse_literal(expr)
        for c in self.constants:
            if c.id == constant_id:
                old, c.expr = c.expr, expr
                return old
        self.constants.append(Constant(constant_id, expr))
        return None

    def remove_constant(self, constant_id: str) -> tuple[int, Constant]:
        for i, c in enumerate(self.constants):
            if c.id == constant_id:
                return i, self.constants.pop(i)
        raise ModelError(f"no constant {constant_id!r}")

    # ---- editing: notes ------------------------------------------------------------------

    def add_note(self, note: Note, index: int | None = None) -> Note:
        """Put a note on the canvas (its id unused by any state, transition or note)."""
        require_identifier(note.id, "note id")
        if note.id in self.note_ids() | self.state_ids() | self.transition_ids():
            raise ModelError(f"the id {note.id!r} is already used")
        _require_note_box(note.w, note.h)
        self.notes.insert(len(self.notes) if index is None else index, note)
        return note

    def remove_note(self, note_id: str) -> tuple[int, Note]:
        """Take a note off the canvas; returns (its index, the note) for add_note."""
        note = self.note(note_id)
        index = self.notes.index(note)
        return index, self.notes.pop(index)

    def set_note_text(self, note_id: str, text: str) -> str:
        """Change a note's text; returns the old text."""
        note = self.note(note_id)
        old, note.text = note.text, text
        return old

    def set_note_box(self, note_id: str, x: float, y: float, w: float, h: float
                     ) -> tuple[float, float, float, float]:
        """Move or resize a note (centre and size); returns the old (x, y, w, h)."""
        note = self.note(note_id)
        _require_note_box(w, h)
        old = (note.x, note.y, note.w, note.h)
        note.x, note.y, note.w, note.h = float(x), float(y), float(w), float(h)
        return old


def _require_note_box(w: float, h: float) -> None:
    if not (w >= NOTE_MIN[0] and h >= NOTE_MIN[1]):
        raise ModelError(f"a note is at least {NOTE_MIN[0]:g} x {NOTE_MIN[1]:g}")
