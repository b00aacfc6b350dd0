"""The view model of the ``cabsl`` target: a design written back as a CABSL option.

The cpp and python targets flatten a design into leaves; a CABSL option keeps the structure the
behaviour author wrote, so this view is built from the design *as written* (an include stays a
state that calls the included design's option):

* the option head: ``option(Name, args((type)(default) NAME, ...))`` from the design's
  constants (each overridable by a caller, as a CABSL argument with a default is);
* one state macro per top-level state in document order: ``initial_state`` for the initial
  one, ``target_state`` / ``aborted_state`` for states marked ``fsc:end``, ``state`` otherwise;
* transitions in priority order, one ``if(...) goto ...;`` each (a ``goto`` leaves the
  decision, so the order is the priority); a prefix that every state shares exactly becomes the
  ``common_transition`` (tried first in CABSL, as the import inlined it);
* the action block: each action a call (``Name({.param = value})``) or, for an action whose
  profile description is an assignment (``theX.y = value``), that assignment; an include's call
  of its option last, with its constant overrides as arguments (``action_done`` reads the last
  option called);
* names spelt as C++: a robot field or constant whose profile description is a C++ spelling
  (the CABSL import writes them there: ``theBall.distance``, ``GameState::playing``) gets it;
  ``state.time`` is ``state_time`` in milliseconds, ``state.done`` / ``state.aborted`` are
  ``action_done`` / ``action_aborted``; raw ``lang="cabsl"`` conditions pass through as they
  are.

What CABSL cannot say is a :class:`CodegenError` naming the element: a composite state that is
not an include (an option has no nested states), ``state.steps``, a targetless transition, a
raw condition in another language, a state both initial and marked as an end.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from fsc.codegen.targets import CodegenError, Target
from fsc.codegen.viewmodel import header_line, label
from fsc.conditions.nodes import COMPARISON, LOGICAL, Binary, Expr, Literal, Name, Unary
from fsc.diagnostics import error
from fsc.model import END_ABORTED, END_TARGET, Machine, State, Transition

RAW_LANG = "cabsl"

CPP_SPELLING = re.compile(r"(?:[A-Za-z_]\w*(?:::|\.|->))*[A-Za-z_]\w*(?:\(\))?\Z")
"""A profile description that is a C++ spelling (a member chain, a scoped enum value, a
getter call) rather than prose: only such text is ever written into the option."""

ASSIGNMENT = re.compile(r"((?:[A-Za-z_]\w*(?:::|\.|->))*[A-Za-z_]\w*) = value\Z")
"""An action's profile description ``theX.y = value``: the action is that assignment."""

OPTION_CALL = re.compile(r"option ([A-Za-z_]\w*)\Z")
"""An action's profile description ``option NAME``: a call of that option."""

_PREC = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY, _ATOM = 7, 9
_FUNCTIONS = {"abs": "std::abs", "min": "std::min", "max": "std::max", "sqrt": "std::sqrt",
              "floor": "std::floor", "ceil": "std::ceil", "sin": "std::sin", "cos": "std::cos",
              "atan2": "std::atan2", "hypot": "std::hypot"}
_TYPES = {bool: "bool", int: "int", float: "float"}


def _problem(message: str, element: str | None = None, source=None) -> CodegenError:
    where = {}
    if source is not None:
        where = {"line": source.line, "column": source.column}
    return CodegenError(message, [error(message, element=element, **where)])


def build_cabsl_view(machine: Machine, target: Target, *, profile=None,
                     design_path: Path | None, outdir: Path, namespace: str | None = None
                     ) -> dict:
    """The template variables of one CABSL option for ``machine`` (as written)."""
    del outdir, namespace  # one self-contained file: no paths or namespaces to compute
    if not machine.states:
        raise CodegenError("the design has no states: nothing to generate")
    _require_names(machine)
    from fsc.conditions import ConditionContext

    context = ConditionContext.for_design(machine, profile)
    spell = _Speller(machine, profile, context)
    name = _option_name(machine, design_path)
    states = [_state(machine, s, spell, design_path) for s in machine.states]
    common = _common_prefix(states)
    for s in states:
        s["transitions"] = s["transitions"][len(common):]
    design_name = label(design_path.name if design_path else f"{machine.name or name}.fsc")
    head, code = _option_code(machine)
    loose = []
    by_name = {s["id"]: s for s in states}
    for note in machine.notes:  # a note of the import about a state goes into that state
        if _is_option_note(note):
            continue
        about = re.match(r"CABSL code not mapped \((\w+)\):", note.text.strip())
        if about and about.group(1) in by_name:
            by_name[about.group(1)]["comments"].extend(_comment_lines(note.text))
        else:
            loose.append(note)
    args = [f"({a['type']})({a['default']}) {a['name']}" for a in spell.args()]
    clauses = []
    for clause in head:  # the kept ones: arguments of class types join the args list
        inner = re.match(r"args\s*\((.*)\)\Z", clause)
        if inner:
            args.append(inner.group(1))
        else:
            clauses.append(clause)
    codegen = getattr(profile, "codegen", None) or {}
    behaviour_class = codegen.get("cabsl_class")
    if behaviour_class is not None and not re.fullmatch(r"[A-Za-z_]\w*", str(behaviour_class)):
        raise CodegenError(f"[codegen] cabsl_class {label(str(behaviour_class))!r} is not a "
                           "C++ class name")
    return {
        "header": header_line(design_name),
        "design_file": design_name,
        "option": {"name": name, "cls": behaviour_class, "args": args, "clauses": clauses,
                   "code": code},
        "common": common,
        "states": states,
        "notes": [{"lines": _comment_lines(note.text)} for note in loose],
        "machine": {"name": label(machine.name or name)},
        "program": name,
        "target": {"name": label(target.name), "description": label(target.description)},
        "templates": dict(target.templates),
    }


def _require_names(machine: Machine) -> None:
    """Every name the option spells must be a C++ identifier: state ids (labels), actions
    (calls), parameters and overrides (designated initialisers), constants (arguments)."""
    from fsc.model import is_identifier

    names = [("constant", c.id, c.source) for c in machine.constants]
    for s in machine.states:
        names.append(("state", s.id, s.source))
        names += [("override", p.name, p.source) for p in s.overrides]
        for a in s.actions:
            names.append(("action", a.id, a.source))
            names += [("parameter", p.name, p.source) for p in a.params]
    for what, ident, source in names:
        if not is_identifier(ident):
            raise _problem(f"{what} {label(ident)!r} is not an identifier "
                           "([A-Za-z_][A-Za-z0-9_]*): it cannot become a name in CABSL", None,
                           source)


def _option_name(machine: Machine, design_path: Path | None) -> str:
    for candidate in (machine.name, design_path.stem if design_path else None):
        if candidate and re.fullmatch(r"[A-Za-z_]\w*", candidate):
            return candidate
    raise CodegenError(f"the design's name {label(machine.name or '')!r} is not a C++ "
                       "identifier, which a CABSL option's name must be: rename the design")


def _state(machine: Machine, s: State, spell: _Speller, design_path: Path | None) -> dict:
    if s.children and s.src is None:
        raise _problem(f"state {s.id}: a composite state cannot be exported to CABSL (an "
                       "option has no nested states): make it a design of its own and include "
                       "it (src=)", s.id, s.source)
    initial = machine.initial_state is s
    if initial and s.end is not None:
        raise _problem(f"state {s.id}: the initial state is also marked {s.end}: CABSL's "
                       "initial_state cannot be a target or aborted state", s.id, s.source)
    macro = "initial_state" if initial else {END_TARGET: "target_state",
                                             END_ABORTED: "aborted_state"}.get(s.end or "",
                                                                               "state")
    transitions = [_transition(s, t, spell) for t in s.transitions]
    calls = [spell.action(s, a) for a in s.actions]
    if s.src is not None:
        calls.append(spell.include_call(s, design_path))
    return {"id": cpp_name(s.id), "macro": macro, "transitions": transitions, "calls": calls,
            "comments": []}


def _transition(s: State, t: Transition, spell: _Speller) -> dict:
    if t.target is None:
        raise _problem(f"transition {t.id} of state {s.id} has no target: a CABSL transition "
                       "always goes to a state (give it one)", t.id, t.source)
    if t.lang is not None:
        if t.lang != RAW_LANG:
            raise _problem(f"transition {t.id}: its condition is raw {t.lang} code; only "
                           f"lang=\"{RAW_LANG}\" code passes into a CABSL option", t.id,
                           t.source)
        code = _unwrap(" ".join(t.cond.split()))
    else:
        code = spell.condition(s, t)
    return {"id": t.id, "target": cpp_name(t.target), "code": code, "key": (code, t.target)}


def cpp_name(ident: str) -> str:
    """The C++ name of a state or constant: its id, without the ``_`` that the import adds to
    a name another back end reserves (``raise_``) when C++ itself does not reserve it."""
    from fsc.reserved import CPP_KEYWORDS, reserved_in

    bare = ident[:-1]
    if ident.endswith("_") and bare and reserved_in(bare) and bare not in CPP_KEYWORDS:
        return bare
    return ident


OPTION_NOTE = "CABSL code not mapped (every state):"
"""The first line of the note in which the CABSL import keeps the option's own code that the
design cannot hold (``vars``, arguments of class types, code before the states), one
``LINE: TEXT`` a line: written back verbatim, into the head or before the first state."""


def _comment_lines(text: str) -> list[str]:
    """A note's text as ``//`` comment lines (one line each, nothing that ends a comment)."""
    return [label(line) for line in text.splitlines() if line.strip()]


def _is_option_note(note) -> bool:
    return note.text.lstrip().startswith(OPTION_NOTE)


def _option_code(machine: Machine) -> tuple[list[str], list[str]]:
    """(head clauses, code before the states) from the import's option note."""
    head: list[str] = []
    body: list[str] = []
    for note in machine.notes:
        lines = note.text.splitlines()
        if not lines or lines[0].strip() != OPTION_NOTE:
            continue
        for line in lines[1:]:
            found = re.match(r"\s*\d+: (.*\S)\s*\Z", line)
            if found is None:
                continue
            code = found.group(1)
            (head if re.match(r"(vars|args|defs|load)\s*\(", code) else body).append(code)
    return head, body


def _unwrap(text: str) -> str:
    """``(c)`` as ``c`` when the parentheses hold the whole text (``if((c))`` reads badly and
    would import back with a second pair)."""
    if not (text.startswith("(") and text.endswith(")")):
        return text or "true"
    depth = 0
    for i, c in enumerate(text):
        depth += c == "("
        depth -= c == ")"
        if depth == 0 and i < len(text) - 1:
            return text
    return text[1:-1]


def _common_prefix(states: list[dict]) -> list[dict]:
    """The transitions every state (two or more) starts with, same condition and target."""
    if len(states) < 2:
        return []
    first = states[0]["transitions"]
    n = 0
    while n < len(first) and all(len(s["transitions"]) > n and
                                 s["transitions"][n]["key"] == first[n]["key"]
                                 for s in states[1:]):
        n += 1
    return first[:n]


class _Speller:
    """Conditions, arguments and actions of the design spelt as CABSL's C++."""

    def __init__(self, machine: Machine, profile, context) -> None:
        self.machine = machine
        self.profile = profile
        self.context = context
        fields = getattr(profile, "fields", None) or {}
        self.fields = {name: f.description for name, f in fields.items()
                       if CPP_SPELLING.match(getattr(f, "description", "") or "")}
        constants = getattr(profile, "constants", None) or {}
        self.constants = {name: c.description for name, c in constants.items()
                          if CPP_SPELLING.match(getattr(c, "description", "") or "")}
        self.own = {c.id for c in machine.constants}
        self.types: dict[int, str | None] = {}

    # -- the option head ---------------------------------------------------------------
    def args(self) -> list[dict]:
        from fsc.model import parse_literal

        out = []
        for c in self.machine.constants:
            try:
                value = parse_literal(c.expr)
            except Exception as exc:  # the checker reports it; here it cannot be written
                raise _problem(f"constant {c.id}: {exc}", c.id, c.source) from None
            out.append({"name": cpp_name(c.id), "type": _TYPES[type(value)],
                        "default": self.literal(value)})
        return out

    # -- actions ------------------------------------------------------------------------
    def action(self, s: State, action) -> str:
        decl = (getattr(self.profile, "actions", None) or {}).get(action.id)
        description = getattr(decl, "description", "") or ""
        assignment = ASSIGNMENT.match(description)
        if assignment:
            value = next((p for p in action.params if p.name == "value"), None)
            if value is None:  # the import kept the C++ value in a note: said beside it
                return f"// {assignment.group(1)} = (its value was not mapped at import)"
            return f"{assignment.group(1)} = {self.expression(s, value.expr, action)}"
        called = OPTION_CALL.match(description)
        name = called.group(1) if called else action.id
        if not action.params:
            return f"{name}()"
        args = ", ".join(f".{p.name} = {self.expression(s, p.expr, action)}"
                         for p in action.params)
        return f"{name}({{{args}}})"

    def include_call(self, s: State, design_path: Path | None) -> str:
        assert s.src is not None
        name = _included_name(s.src, design_path)
        if not s.overrides:
            return f"{name}()"
        args = ", ".join(f".{p.name} = {self.expression(s, p.expr, None)}" for p in s.overrides)
        return f"{name}({{{args}}})"

    # -- expressions ---------------------------------------------------------------------
    def condition(self, s: State, t: Transition) -> str:
        from fsc.conditions import analyse_condition

        analysis = analyse_condition(t.cond, context=self.context)
        if analysis.errors:
            raise _problem(f"transition {t.id}: {analysis.errors[0].message}", t.id, t.source)
        if analysis.expr is None:
            return "true"
        return self.emit_tree(analysis.expr, t.id, t.source)

    def expression(self, s: State, text: str, action) -> str:
        from fsc.conditions.analysis import analyse_expression

        analysis = analyse_expression(text, context=self.context)
        if analysis.expr is None or analysis.errors:
            message = analysis.errors[0].message if analysis.errors else "no expression"
            raise _problem(f"state {s.id}: {text!r}: {message}", s.id,
                           getattr(action, "source", None) or s.source)
        return self.emit_tree(analysis.expr, s.id, getattr(action, "source", None))

    def emit_tree(self, expr: Expr, element: str, source) -> str:
        from fsc.conditions.analysis import infer_types

        try:
            self.types = infer_types(expr, self.context, condition=False)
        except Exception:  # a type the checker reports; spell the names as they are
            self.types = {}
        self.element, self.source = element, source
        return self.emit(expr)[0]

    def emit(self, node: Expr) -> tuple[str, int]:
        if isinstance(node, Literal):
            return self.literal(node.value), _ATOM
        if isinstance(node, Name):
            return self.name(node), _ATOM
        if isinstance(node, Unary):
            text, prec = self.emit(node.operand)
            if prec < _UNARY:
                text = f"({text})"
            return f"{node.op}{text}", _UNARY
        if isinstance(node, Binary):
            return self.binary(node)
        func = _FUNCTIONS.get(node.func, node.func)
        if node.func in ("min", "max") and {self.types.get(id(a)) for a in node.args} != {"int"}:
            func += "<float>"  # std::min(float, int) deduces no type; the language's is mixed
        return f"{func}({', '.join(self.emit(a)[0] for a in node.args)})", _ATOM

    def binary(self, node: Binary) -> tuple[str, int]:
        op = node.op
        if op == "*" and _is_state_time(node.left) and _is_literal(node.right, 1000):
            return "state_time", _ATOM  # the CABSL import's spelling of state_time
        if op in COMPARISON:
            ms = _milliseconds(node)
            if ms is not None:
                return ms, _PREC[op]
        prec = _PREC[op]
        left, lp = self.emit(node.left)
        right, rp = self.emit(node.right)
        if lp < prec or (op not in LOGICAL and op in COMPARISON and lp == prec):
            left = f"({left})"
        if rp <= prec:
            right = f"({right})"
        if op == "||":  # a && inside || is clear only in parentheses (g++ -Wparentheses)
            if _is_op(node.left, "&&"):
                left = f"({left})"
            if _is_op(node.right, "&&"):
                right = f"({right})"
        if op == "/" and self.types.get(id(node.left)) == "int" and \
                self.types.get(id(node.right)) == "int":
            left = f"static_cast<float>({left})"  # the language's / is real division
        if op == "%" and "float" in (self.types.get(id(node.left)),
                                     self.types.get(id(node.right))):
            return f"std::fmod({left}, {right})", _ATOM
        return f"{left} {op} {right}", prec

    def name(self, node: Name) -> str:
        if node.parts[0] == "state" and len(node.parts) == 2:
            which = node.parts[1]
            if which == "time":
                return "(state_time / 1000.f)"
            if which == "done":
                return "action_done"
            if which == "aborted":
                return "action_aborted"
            raise _problem(f"{self.element}: state.{which} has no CABSL equivalent (CABSL "
                           "counts time in a state, not steps): use state.time", self.element,
                           self.source)
        if node.is_robot:
            return self.fields.get(node.field, node.field)
        if node.dotted in self.own:
            return cpp_name(node.dotted)
        return self.constants.get(node.dotted, node.dotted.replace(".", "::"))

    @staticmethod
    def literal(value: Any) -> str:
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, int):
            return str(value)
        text = repr(float(value))
        if "e" in text or "inf" in text or "nan" in text:
            return text + ("" if "." in text or "e" in text else ".f")
        return (text[:-2] + ".f") if text.endswith(".0") else text + "f"


def _is_op(node: Expr, op: str) -> bool:
    return isinstance(node, Binary) and node.op == op


def _is_state_time(node: Expr) -> bool:
    return isinstance(node, Name) and node.parts == ("state", "time")


def _is_literal(node: Expr, value: float) -> bool:
    return isinstance(node, Literal) and not isinstance(node.value, bool) and \
        node.value == value


def _milliseconds(node: Binary) -> str | None:
    """``state.time OP seconds`` as ``state_time OP milliseconds`` (either side)."""
    def ms(literal: Literal) -> str:
        value = float(literal.value) * 1000
        return str(int(value)) if value.is_integer() else repr(value) + "f"

    if _is_state_time(node.left) and isinstance(node.right, Literal) and \
            not isinstance(node.right.value, bool):
        return f"state_time {node.op} {ms(node.right)}"
    if _is_state_time(node.right) and isinstance(node.left, Literal) and \
            not isinstance(node.left.value, bool):
        return f"{ms(node.left)} {node.op} state_time"
    return None


def _included_name(src: str, design_path: Path | None) -> str:
    """The option an include calls: the included design's name (its file's stem when the
    design cannot be read or its name is no identifier)."""
    stem = Path(src).stem
    if design_path is not None:
        from fsc.errors import FscError
        from fsc.io.fsc_format import read_fsc

        try:
            name = read_fsc(Path(design_path).parent / src).machine.name
        except (FscError, OSError):
            name = ""
        if name and re.fullmatch(r"[A-Za-z_]\w*", name):
            return name
    if not re.fullmatch(r"[A-Za-z_]\w*", stem):
        raise CodegenError(f"include {label(src)!r}: {label(stem)!r} is not a C++ identifier "
                           "for the option it calls")
    return stem
