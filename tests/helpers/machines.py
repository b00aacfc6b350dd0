"""Random designs for differential and round-trip tests.

- :func:`random_machine` builds a *valid* design (the checker finds no errors) from a
  ``random.Random``: the same seed gives the same machine, so a failing differential test
  (engine vs generated Python/C++ vs SCXML) can be replayed from its seed. It has unique ids,
  actions, and transitions of every kind SPEC section 2 covers: targetless ones, unconditional
  ones, into and out of composite states, self loops and transitions to an ancestor.
- :func:`machines` is a Hypothesis strategy for round-trip tests; by default its conditions
  are valid condition-language text, and ``text=`` swaps in any strategy (e.g.
  :func:`xml_text` for arbitrary strings an XML file can hold).
"""

from __future__ import annotations

import random
from collections.abc import Callable

from hypothesis import strategies as st

from fsc.io.fsc_format import is_xml_char
from fsc.model import Action, Constant, Machine, State, Transition

ACTIONS = ("SearchObject", "GoToPose", "Kick", "TurnHead", "Wait")
BOOL_FIELDS = tuple(f"robot.b{i}" for i in range(4))


def simple_condition(rng: random.Random) -> str:
    """``robot.b0 && !robot.b1``-style text over the bool fields ``robot.b0``..``robot.b3``."""
    parts = []
    for _ in range(rng.randint(1, 3)):
        name = rng.choice(BOOL_FIELDS)
        parts.append(f"!{name}" if rng.random() < 0.4 else name)
    text = parts[0]
    for part in parts[1:]:
        text = f"{text} {rng.choice(('&&', '||'))} {part}"
    return text


def random_machine(rng: random.Random, *, n_states: int = 6, nested: bool = True,
                   condition: Callable[[random.Random], str] | None = None,
                   max_depth: int = 3, p_unconditional: float = 0.15,
                   p_targetless: float = 0.1) -> Machine:
    """A valid design with ``n_states`` states in all (nested ones included)."""
    if n_states < 1:
        raise ValueError("a machine needs at least one state")
    condition = condition or simple_condition
    machine = Machine(name=f"Random{rng.randrange(1000)}")
    chain: dict[str, list[str]] = {}  # state id -> ancestor ids, outermost first, itself last
    states: list[State] = []
    parents: list[State] = []  # states that may still take children (not too deep)
    for i in range(n_states):
        state = State(f"S{i}", x=rng.randrange(0, 2000), y=rng.randrange(0, 2000))
        if rng.random() < 0.2:
            state.x += 0.5  # not every coordinate is integral
        if nested and parents and rng.random() < 0.45:
            parent = rng.choice(parents)
            parent.children.append(state)
            chain[state.id] = chain[parent.id] + [state.id]
        else:
            machine.states.append(state)
            chain[state.id] = [state.id]
        if len(chain[state.id]) < max_depth:
            parents.append(state)
        states.append(state)
        state.actions = [Action(rng.choice(ACTIONS)) for _ in range(rng.randint(0, 2))]
    for state in states:
        if state.children:
            state.w, state.h = 300.0 + rng.randrange(200), 200.0 + rng.randrange(200)
            if rng.random() < 0.6:
                state.initial = rng.choice(state.children).id
    ids = [s.id for s in states]
    n_transitions = 0
    for state in states:
        ancestors = chain[state.id]
        for _ in range(rng.randint(0, 3)):
            r = rng.random()
            if r < p_targetless:
                target = None
            elif r < p_targetless + 0.1:
                target = state.id  # self loop
            elif r < p_targetless + 0.2:
                target = rng.choice(ancestors)  # to an ancestor (or itself at top level)
            else:
                target = rng.choice(ids)  # anywhere: into, out of and across composites
            cond = "" if rng.random() < p_unconditional else condition(rng)
            state.transitions.append(Transition(f"T{n_transitions}", target, cond))
            n_transitions += 1
    if rng.random() < 0.5:
        machine.initial = rng.choice(machine.states).id
    if rng.random() < 0.5:
        machine.constants = [Constant("k0", "0.5"), Constant("flag", "true")]
    return machine


# ---- Hypothesis --------------------------------------------------------------------------------


def xml_text(max_size: int = 30) -> st.SearchStrategy[str]:
    """Any text an XML attribute can hold: markup characters, newlines, tabs, Unicode."""
    return st.text(
        st.one_of(st.sampled_from('<>&"\'\n\t\r ;#'), st.characters(codec="utf-8")
                  .filter(is_xml_char)),
        max_size=max_size)


identifiers = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True)
coordinates = st.one_of(
    st.integers(-5000, 5000).map(float),
    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
)


@st.composite
def valid_conditions(draw) -> str:
    """Condition-language text over ``robot.b*``, as :func:`simple_condition` writes it."""
    return simple_condition(random.Random(draw(st.integers(0, 2**32))))


@st.composite
def machines(draw, *, nested: bool = True, max_states: int = 8,
             text: st.SearchStrategy[str] | None = None) -> Machine:
    """Machines with unique identifier ids; ``text`` draws conditions (default: valid ones)
    and, when given, also names, platforms and constant expressions."""
    conditions = text if text is not None else valid_conditions()
    ids = draw(st.lists(identifiers, min_size=1, max_size=max_states, unique=True))
    transition_ids = iter(draw(st.lists(identifiers, min_size=40, max_size=40, unique=True)))
    machine = Machine(
        name=draw(text if text is not None else identifiers),
        platform=draw(st.none() | (text if text is not None else identifiers)),
    )
    states: list[State] = []
    for state_id in ids:
        state = State(state_id, draw(coordinates), draw(coordinates))
        parent_index = draw(st.integers(-1, len(states) - 1)) if nested and states else -1
        if parent_index >= 0:
            states[parent_index].children.append(state)
        else:
            machine.states.append(state)
        state.actions = [Action(a) for a in draw(st.lists(identifiers, max_size=2))]
        states.append(state)
    all_ids = [s.id for s in states]
    for state in states:
        if state.children:
            if draw(st.booleans()):
                state.w, state.h = draw(coordinates), draw(coordinates)
            state.initial = draw(st.none() | st.sampled_from([c.id for c in state.children]))
        for _ in range(draw(st.integers(0, 3))):
            tid = next(transition_ids, None)
            if tid is None:
                break
            state.transitions.append(Transition(
                tid,
                draw(st.none() | st.sampled_from(all_ids)),
                draw(st.just("") | conditions),
                draw(st.none() | st.just("cpp")),
            ))
    machine.initial = draw(st.none() | st.sampled_from([s.id for s in machine.states]))
    machine.constants = [
        Constant(c, draw(text) if text is not None else draw(st.sampled_from(
            ["0.3", "5", "true", "false", "-2"])))
        for c in draw(st.lists(identifiers, max_size=3, unique=True))
    ]
    return machine
