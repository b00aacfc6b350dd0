"""Random well-typed conditions and robot values, for differential tests of every back end.

``random_condition(rng, fields, constants)`` builds a bool expression over typed robot fields
(``{"ball.distance": "float", ...}``) and constants, using every operator, both spellings of
``!``/``&&``/``||``, calls of ``abs``/``min``/``max`` and every precedence level, and prints it
with as few parentheses as C precedence allows (so that the parser's precedence matters).
``random_robot(rng, fields)`` gives matching values (a dict by dotted name; ``robot_object``
makes the nested attribute object the translated Python reads). Hypothesis strategies:
``conditions(...)`` and ``robots(...)``.

Values stay small and every ``/`` and ``%`` divides by something that cannot be zero
(``abs(x) + 1``, a positive literal), so no expression depends on division by zero, overflow
or huge ints, and Python, C++ and ECMAScript must all agree on it.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from types import SimpleNamespace

from hypothesis import strategies as st

FIELDS = {
    "ballknown": "bool", "fallen": "bool", "ball.distance": "float", "ball.angle": "float",
    "pose.x": "float", "count": "int", "team.size": "int",
}
CONSTANTS = {"threshold": 0.3, "limit": 3, "enabled": True, "gain": -1.5}

# C precedence, weakest first; 9: atoms.
_PREC = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY, _ATOM = 7, 9
_SPELLINGS = {"||": ("||", "or"), "&&": ("&&", "and"), "!": ("!", "not")}
_FLOAT_LITERALS = ("0.5", "0.3", "1.25", "2.0", "0.1", "3.75", ".5", "1e-3", "2.5e1", "10.0")


class _Chooser:
    """What the generator needs from its source of randomness."""

    def __init__(self, choice, randint, chance) -> None:
        self.choice, self.randint, self.chance = choice, randint, chance


def _from_random(rng: random.Random) -> _Chooser:
    return _Chooser(lambda seq: seq[rng.randrange(len(seq))], rng.randint,
                    lambda p: rng.random() < p)


@dataclass(frozen=True)
class Generated:
    text: str
    """Minimal parentheses, mixed operator spellings."""
    full: str
    """Every operation parenthesised, C spellings: the same tree, written unambiguously."""


class _Gen:
    def __init__(self, ch: _Chooser, fields: dict[str, str], constants: dict) -> None:
        self.ch = ch
        self.by_type = {t: [f"robot.{n}" for n, ft in sorted(fields.items()) if ft == t]
                        for t in ("bool", "int", "float")}
        for name, value in sorted(constants.items()):
            t = ("bool" if isinstance(value, bool) else
                 "int" if isinstance(value, int) else "float")
            self.by_type[t].append(name)

    # A node is (text_min, text_full, prec).
    def atom(self, text: str):
        return text, text, _ATOM

    def leaf(self, t: str):
        names = self.by_type[t]
        if names and self.ch.chance(0.7):
            return self.atom(self.ch.choice(names))
        if t == "bool":
            return self.atom(self.ch.choice(("true", "false", "True", "False")))
        if t == "int":
            return self.atom(str(self.ch.randint(0, 9)))
        return self.atom(self.ch.choice(_FLOAT_LITERALS))

    def unary(self, op: str, child):
        text, full, prec = child
        spelled = self.ch.choice(_SPELLINGS[op]) if op == "!" else op
        # Python-style `not` before a word needs a space; `- -x` must not read as `--x`.
        sep = " " if spelled == "not" or text.startswith(("-", "+")) else ""
        if prec < _UNARY:
            text = f"({text})"
            sep = "" if spelled != "not" else " "
        return f"{spelled}{sep}{text}", f"({op}{'' if op == '!' else ' '}{full})", _UNARY

    def binary(self, op: str, left, right):
        prec = _PREC[op]
        lt, lf, lp = left
        rt, rf, rp = right
        if lp < prec:
            lt = f"({lt})"
        if rp <= prec:
            rt = f"({rt})"
        spelled = self.ch.choice(_SPELLINGS[op]) if op in _SPELLINGS else op
        return f"{lt} {spelled} {rt}", f"({lf} {op} {rf})", prec

    def call(self, func: str, *args):
        return (f"{func}({', '.join(a[0] for a in args)})",
                f"{func}({', '.join(a[1] for a in args)})", _ATOM)

    def paren(self, node):
        # Redundant parentheses now and then: they must not change anything.
        text, full, _ = node
        return f"({text})", full, _ATOM

    def nonzero(self, t: str, depth: int):
        """An expression of type t that is never zero (and never tiny)."""
        if self.ch.chance(0.5):
            return self.atom(str(self.ch.randint(1, 9)) if t == "int"
                             else self.ch.choice(("0.5", "2.0", "1.5", "4.0")))
        inner = self.num(t, depth - 1)
        one = self.atom("1" if t == "int" else "0.5")
        return self.binary("+", self.call("abs", inner), one)

    def num(self, t: str, depth: int):
        if depth <= 0 or self.ch.chance(0.25):
            return self.leaf(t)
        kind = self.ch.randint(0, 7)
        if kind == 0:
            return self.unary("-", self.num(t, depth - 1))
        if kind == 1:
            op = self.ch.choice(("+", "-", "*"))
            if t == "float" and self.ch.chance(0.5):  # mix int and float operands
                left, right = self.num("int", depth - 1), self.num("float", depth - 1)
                if self.ch.chance(0.5):
                    left, right = right, left
                return self.binary(op, left, right)
            return self.binary(op, self.num(t, depth - 1), self.num(t, depth - 1))
        if kind == 2:
            return self.binary("%", self.num(t, depth - 1), self.nonzero(t, depth - 1))
        if kind == 3 and t == "float":
            top = self.num(self.ch.choice(("int", "float")), depth - 1)
            return self.binary("/", top, self.nonzero(self.ch.choice(("int", "float")),
                                                      depth - 1))
        if kind == 4:
            return self.call("abs", self.num(t, depth - 1))
        if kind == 5:
            func = self.ch.choice(("min", "max"))
            if t == "float":
                a = self.num(self.ch.choice(("int", "float")), depth - 1)
                return self.call(func, a, self.num("float", depth - 1))
            return self.call(func, self.num("int", depth - 1), self.num("int", depth - 1))
        if kind == 6:
            return self.paren(self.num(t, depth - 1))
        return self.leaf(t)

    def boolean(self, depth: int, top: bool = False):
        # The top is always an operator (&&, ||, a comparison): fewer trivial conditions.
        if not top and (depth <= 0 or self.ch.chance(0.15)):
            return self.leaf("bool")
        kind = self.ch.randint(1, 4) if top else self.ch.randint(0, 6)
        if kind == 0:
            return self.unary("!", self.boolean(depth - 1))
        if kind in (1, 2):
            op = "&&" if kind == 1 else "||"
            return self.binary(op, self.boolean(depth - 1), self.boolean(depth - 1))
        if kind == 3:
            op = self.ch.choice(("<", "<=", ">", ">=", "==", "!="))
            lt, rt = self.ch.choice(("int", "float")), self.ch.choice(("int", "float"))
            return self.binary(op, self.num(lt, depth - 1), self.num(rt, depth - 1))
        if kind == 4:
            return self.binary(self.ch.choice(("==", "!=")), self.boolean(depth - 1),
                               self.boolean(depth - 1))
        if kind == 5:
            return self.paren(self.boolean(depth - 1))
        return self.leaf("bool")


def generate(ch: _Chooser, fields=None, constants=None, max_depth: int = 4) -> Generated:
    gen = _Gen(ch, FIELDS if fields is None else fields,
               CONSTANTS if constants is None else constants)
    text, full, _ = gen.boolean(max_depth, top=True)
    return Generated(text, full)


def random_condition(rng: random.Random, fields=None, constants=None,
                     max_depth: int = 4) -> str:
    """A well-typed bool condition (text with minimal parentheses)."""
    return generate(_from_random(rng), fields, constants, max_depth).text


def random_robot(rng: random.Random, fields=None) -> dict[str, bool | int | float]:
    """Values for every field, by dotted name (small, some exactly on typical thresholds)."""
    out: dict[str, bool | int | float] = {}
    for name, t in sorted((FIELDS if fields is None else fields).items()):
        if t == "bool":
            out[name] = rng.random() < 0.5
        elif t == "int":
            out[name] = rng.randint(-20, 20)
        elif rng.random() < 0.3:
            out[name] = rng.choice((0.0, 0.3, -0.3, 0.5, 1.0, -1.5, 3.0))
        else:
            out[name] = round(rng.uniform(-20.0, 20.0), rng.choice((1, 2, 3)))
    return out


def robot_object(values: dict[str, object]) -> SimpleNamespace:
    """Nested attribute object for dotted values: ``robot.ball.distance``."""
    root = SimpleNamespace()
    for name, value in values.items():
        node = root
        *groups, last = name.split(".")
        for group in groups:
            if not hasattr(node, group):
                setattr(node, group, SimpleNamespace())
            node = getattr(node, group)
        setattr(node, last, value)
    return root


@st.composite
def generated(draw, fields=None, constants=None, max_depth: int = 4) -> Generated:
    """Hypothesis strategy of :class:`Generated` (both texts of one random condition)."""
    ch = _Chooser(lambda seq: draw(st.sampled_from(list(seq))),
                  lambda a, b: draw(st.integers(a, b)),
                  # Hypothesis favours small integers: make small mean "go on", so that
                  # the trees are not mostly single leaves (depth is capped anyway).
                  lambda p: draw(st.integers(0, 999)) >= 1000 - int(p * 1000))
    return generate(ch, fields, constants, max_depth)


def conditions(fields=None, constants=None, max_depth: int = 4):
    """Hypothesis strategy of condition texts."""
    return generated(fields, constants, max_depth).map(lambda g: g.text)


def robots(fields=None):
    """Hypothesis strategy of robot values (dict by dotted name) for ``fields``."""
    values = {"bool": st.booleans(), "int": st.integers(-20, 20),
              "float": st.one_of(st.sampled_from((0.0, 0.3, -0.3, 0.5, 1.0, -1.5)),
                                 st.floats(-20, 20, allow_nan=False).map(lambda x: round(x, 3)))}
    return st.fixed_dictionaries({name: values[t] for name, t in
                                  sorted((FIELDS if fields is None else fields).items())})
