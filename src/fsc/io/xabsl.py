"""XABSL behaviours into ``.fsc`` designs (docs/import.md lists every construct).

One option becomes one design with ``order="decide-act"`` (XABSL decides, then acts). Decision
trees are flattened into ordered guarded transitions: each ``goto`` leaf gets the conjunction of
the conditions on its path, and an ``else`` adds the negation of its ``if`` only when that branch
can end without a transition (``stay``, a ``goto`` to the state itself, an ``if`` without
``else``): the transitions are tried in order, so the branches that always leave need no
negation. ``common decision`` comes before every state's own. Options called in an action
become included sub-designs (SPEC section 8.3) with their parameters as constant overrides.
Symbols (inputs, outputs, internals) become robot fields of a generated platform profile, enum
values its int constants, output assignments ``set_NAME(value)`` actions. ``target state`` /
``aborted state`` are marked ``fsc:end`` (:mod:`fsc.ends`), and ``action_done`` /
``action_aborted`` in a state that calls an option read that option's end: ``state.done`` /
``state.aborted`` of the including state. What has no portable meaning (``action_done`` where
no option is called, ``option_time``, ``?:``, input symbols with parameters other than
abs/min/max) keeps its source text as raw ``lang="xabsl"`` code and is reported once, with its
line; nothing is dropped without a diagnostic.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from lark import Lark, Token, Tree
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput

from fsc.diagnostics import Diagnostic, error, warning
from fsc.errors import DesignLoadError
from fsc.io.imported import (
    BehaviourImport,
    field_key,
    keep_in_note,
    mangle,
    read_source,
    toml_string,
)
from fsc.io.imported import write_import as write_import  # this module's writer too
from fsc.model import ENDS, Action, Constant, Machine, Param, State, Transition

RAW_LANG = "xabsl"
SUFFIX = ".xabsl"
_BUILTIN_CALLS = {"abs": 1, "min": 2, "max": 2}


@cache
def _parser() -> Lark:
    grammar = (Path(__file__).with_name("xabsl.lark")).read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", propagate_positions=True, maybe_placeholders=False)


class NotPortable(Exception):
    """An XABSL construct without a meaning in the condition language (its name for reports)."""

    def __init__(self, construct: str) -> None:
        super().__init__(construct)
        self.construct = construct


@dataclass
class Symbol:
    name: str
    type: str  # bool | float | enum
    role: str  # input | output | internal
    enum: str | None = None
    low: float | None = None
    high: float | None = None
    unit: str | None = None
    params: list[str] = field(default_factory=list)


@dataclass
class SourceFile:
    path: Path
    text: str
    tree: Tree


@dataclass
class Option:
    name: str
    file: SourceFile
    tree: Tree
    params: dict[str, str]  # @name -> bool | float | enum type name


class XabslImport(BehaviourImport):
    """Designs (option name -> machine), the generated profile text and every diagnostic."""


def parse_file(path: Path) -> SourceFile:
    """Parse one XABSL file; a syntax error is a DesignLoadError at its line and column."""
    text = read_source(path)
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        found = (f"character {text[exc.pos_in_stream or 0]!r}"
                 if isinstance(exc, UnexpectedCharacters) else f"'{getattr(exc, 'token', '')}'")
        raise DesignLoadError(f"XABSL syntax error: unexpected {found}", file=str(path),
                              line=exc.line, column=exc.column) from None
    except LarkError as exc:
        raise DesignLoadError(f"XABSL syntax error: {exc}", file=str(path)) from None
    return SourceFile(path, text, tree)


def looks_like_xabsl(text: str) -> bool:
    return bool(re.search(r"^\s*(option|namespace|agent|include)\b", text, re.M)) and \
        "#include" not in text


def collect_files(source: Path) -> list[Path]:
    """A folder: every .xabsl under it; a file: it and what its include statements name."""
    if source.is_dir():
        return sorted(p for p in source.rglob("*" + SUFFIX) if p.is_file())
    seen: list[Path] = []
    pending = [source]
    while pending:
        path = pending.pop(0)
        if path in seen:
            continue
        seen.append(path)
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        for m in re.finditer(r'^\s*include\s+"([^"]+)"\s*;', text, re.M):
            included = (path.parent / m.group(1))
            if included.is_file():
                pending.append(included)
    return seen


def _range(token: str | None, symbol: Symbol) -> None:
    if not token:
        return
    inner = token[1:-1].strip()
    m = re.fullmatch(r"(-?[0-9.]+)\s*\.\.\s*(-?[0-9.]+)", inner)
    if m:
        symbol.low, symbol.high = float(m.group(1)), float(m.group(2))
    elif inner and not inner.startswith("..") and inner not in ("decimal", "bool"):
        symbol.unit = inner


def _text(tree: Tree | Token, source: SourceFile) -> str:
    if isinstance(tree, Token):
        return str(tree)
    return " ".join(source.text[tree.meta.start_pos:tree.meta.end_pos].split())


def _line(tree: Tree | Token) -> int | None:
    if isinstance(tree, Token):
        return tree.line
    return getattr(tree.meta, "line", None)


class _Importer:
    def __init__(self, files: list[SourceFile], name: str, period: float | None) -> None:
        self.files = files
        self.name = name
        self.period = period
        self.symbols: dict[str, Symbol] = {}
        self.enums: dict[str, list[str]] = {}
        self.options: dict[str, Option] = {}
        self.diagnostics: list[Diagnostic] = []
        self.used_fields: dict[str, Symbol] = {}
        self.used_constants: dict[str, int] = {}
        self.actions: dict[str, dict[str, str]] = {}  # action -> param -> type
        self.result_counts = {"portable": 0, "transitions": 0, "mapped": 0, "arguments": 0}
        self.raw: dict[str, int] = {}
        self.current = Machine()  # the design being built
        self.calls_option = False
        """The state whose decisions are read calls an option (its action_done is that
        option's end)."""
        for f in files:
            self.declarations(f)
        # a symbol that is also the group of others ("game.state", "game.state.time") is
        # the field "game.state.self" (a profile field is a value or a group, not both)
        self.groups = {s.rsplit(".", i)[0] for s in self.symbols
                       for i in range(1, s.count(".") + 1)}

    def key(self, symbol: str) -> str:
        key = field_key(symbol)
        return key + ".self" if symbol in self.groups else key

    # -- declarations -------------------------------------------------------------------
    def declarations(self, f: SourceFile) -> None:
        for item in f.tree.children:
            if not isinstance(item, Tree):
                continue
            if item.data == "namespace":
                for sym in item.children[2:]:
                    if isinstance(sym, Tree):
                        self.symbol(sym)
            elif item.data == "option":
                name = str(item.children[0])
                params = {str(p.children[1]): self.type_of(p.children[0])
                          for p in item.children[1:]
                          if isinstance(p, Tree) and p.data == "param_decl"}
                if name in self.options:
                    self.report(warning, f"option {name} defined twice: the first is kept",
                                f, item)
                else:
                    self.options[name] = Option(name, f, item, params)

    def type_of(self, t: Tree) -> str:
        first = t.children[0]
        return str(first) if str(first) in ("float", "bool") else "enum:" + str(first)

    def symbol(self, sym: Tree) -> None:
        kids = sym.children
        if sym.data == "enum_def":
            values = [str(v) for v in kids[1:] if isinstance(v, Token) and v.type == "DOTNAME"]
            self.enums[str(kids[0])] = values
            return
        if sym.data == "enum_symbol":
            enum, role, name = str(kids[0]), kids[1], str(kids[2])
            symbol = Symbol(name, "enum", str(role.children[0]), enum=enum)
            rest = kids[3:]
        elif sym.data == "symbol_decl":
            type_, role, name = str(kids[0].children[0]), kids[1], str(kids[2])
            symbol = Symbol(name, type_, str(role.children[0]))
            rest = kids[3:]
        else:
            return  # constants and basic behaviour declarations: read where they are used
        for r in rest:
            if isinstance(r, Token) and r.type == "RANGE":
                _range(str(r), symbol)
            elif isinstance(r, Tree) and r.data == "unit":
                symbol.unit = str(r.children[0]).strip('"') or symbol.unit
            elif isinstance(r, Tree) and r.data == "sym_params":
                symbol.params = [str(p.children[-1]) for p in r.children
                                 if isinstance(p, Tree)]
        self.symbols[name] = symbol

    def report(self, make, message: str, f: SourceFile, where: Tree | Token | None,
               code: str = "xabsl-import") -> None:
        self.diagnostics.append(make(message, file=str(f.path), line=_line(where)
                                     if where is not None else None, code=code))

    # -- expressions --------------------------------------------------------------------
    def field(self, name: str, type_: str = "float") -> str:
        symbol = self.symbols.get(name)
        if symbol is None:
            symbol = self.symbols[name] = Symbol(name, type_, "input")
        if symbol.params:
            raise NotPortable("input symbol with parameters")
        self.used_fields[name] = symbol
        return "robot." + self.key(name)

    def enum_constant(self, enum: str, value: str) -> str:
        values = self.enums.setdefault(enum, [])
        if value not in values:
            values.append(value)
        name = mangle(f"{enum}_{value}")
        self.used_constants[name] = values.index(value)
        return name

    def enum_of(self, node: Tree | Token) -> str | None:
        if isinstance(node, Tree) and node.data == "name":
            symbol = self.symbols.get(str(node.children[0]))
            if symbol is not None and symbol.type == "enum":
                return symbol.enum
        return None

    def expr(self, node: Tree | Token, option: Option, enum: str | None = None) -> str:
        if isinstance(node, Token):
            raise NotPortable(f"token {node.type}")
        kind = node.data
        kids = node.children
        if kind == "number":
            return str(kids[0])
        if kind in ("true", "false"):
            return kind
        if kind == "param":
            name = str(kids[0])
            if name not in option.params:
                raise NotPortable("unknown option parameter")
            return mangle(name)
        if kind == "name":
            name = str(kids[0])
            if name == "state_time":
                return "(state.time * 1000)"
            if name in ("action_done", "action_aborted") and self.calls_option:
                # the option this state calls, included here: its end, read through it
                return "state.done" if name == "action_done" else "state.aborted"
            if name in ("option_time", "action_done", "action_aborted"):
                raise NotPortable(name)
            if enum is not None and name not in self.symbols:
                return self.enum_constant(enum, name)
            return self.field(name)
        if kind == "unary":
            return f"{kids[0]}{self.group(kids[1], option)}"
        if kind == "binary":
            left, op, right = kids
            op = str(op)
            if op in ("==", "!="):
                enum = self.enum_of(left) or self.enum_of(right)
                if enum is None and _bare(left) and _bare(right):
                    # no symbol file: the left name is an enum input, the right one its value
                    enum = str(left.children[0])
                    symbol = self.symbols.setdefault(enum, Symbol(enum, "enum", "input",
                                                                  enum=enum))
                    symbol.enum = symbol.enum or enum
                    symbol.type = "enum"
                    self.enums.setdefault(enum, [])
                return (f"{self.group(left, option, enum)} {op} "
                        f"{self.group(right, option, enum)}")
            if op in ("<", "<=", ">", ">=") and _is_name(left, "state_time") and \
                    isinstance(right, Tree) and right.data == "number":
                return f"state.time {op} {_seconds(str(right.children[0]))}"
            if op in ("||", "&&"):
                self.mark_bool(left)
                self.mark_bool(right)
            return f"{self.group(left, option)} {op} {self.group(right, option)}"
        if kind == "conditional":
            raise NotPortable("conditional expression ?:")
        if kind == "call":
            name = str(kids[0])
            args = [a for a in kids[1:] if isinstance(a, Tree)]
            if name in _BUILTIN_CALLS and len(args) == _BUILTIN_CALLS[name]:
                return f"{name}({', '.join(self.expr(a.children[1], option) for a in args)})"
            raise NotPortable("input symbol with parameters")
        raise NotPortable(kind)

    def mark_bool(self, node: Tree | Token) -> None:
        if isinstance(node, Tree) and node.data == "name":
            name = str(node.children[0])
            if name not in self.symbols and name not in ("state_time",):
                self.symbols[name] = Symbol(name, "bool", "input")
        elif isinstance(node, Tree) and node.data == "unary" and str(node.children[0]) == "!":
            self.mark_bool(node.children[1])

    def group(self, node: Tree | Token, option: Option, enum: str | None = None) -> str:
        text = self.expr(node, option, enum)
        simple = isinstance(node, Tree) and node.data in ("number", "true", "false", "name",
                                                           "param", "call")
        return text if simple else f"({text})"

    def condition(self, node: Tree, option: Option) -> str:
        self.mark_bool(node)
        return self.expr(node, option)

    # -- options ------------------------------------------------------------------------
    def machine(self, option: Option) -> Machine:
        f = option.file
        tree = option.tree
        machine = Machine(name=option.name, order="decide-act",
                          platform=f"{self.name}.platform.toml")
        self.current = machine  # unmapped arguments are kept in its notes
        for pname, ptype in option.params.items():
            default = "false" if ptype == "bool" else "0" if ptype.startswith("enum") else "0.0"
            machine.constants.append(Constant(mangle(pname), default))
        common: Tree | None = None
        states: list[Tree] = []
        for kid in tree.children[1:]:
            if isinstance(kid, Tree) and kid.data == "common_decision":
                common = kid.children[0] if kid.children else None
            elif isinstance(kid, Tree) and kid.data == "state":
                states.append(kid)
        names = {self.state_name(s) for s in states}
        for s in states:
            name = self.state_name(s)
            marks = {str(m.children[0]) for m in s.children if isinstance(m, Tree)
                     and m.data == "state_mark"}
            state = State(mangle(name))
            if "initial" in marks and machine.initial is None:
                machine.initial = state.id
            for mark in sorted(marks & set(ENDS)):
                state.end = mark  # a caller's action_done / action_aborted reads it
            machine.states.append(state)
            decision = next((k for k in s.children if isinstance(k, Tree)
                             and k.data == "decision"), None)
            own = decision.children[0] if decision is not None and decision.children else None
            block = next((k for k in s.children if isinstance(k, Tree)
                          and k.data == "action_block"), None)
            self.calls_option = block is not None and _calls_option(block, self.options)
            self.transitions(state, name, common, own, names, option)
            self.calls_option = False
            if block is not None:
                self.action_block(state, block, option)
        if machine.initial is None and machine.states:
            self.report(warning, f"option {option.name} has no initial state: the first is",
                        f, tree)
            machine.initial = machine.states[0].id
        return machine

    @staticmethod
    def state_name(s: Tree) -> str:
        return str(next(k for k in s.children if isinstance(k, Token) and k.type == "DOTNAME"))

    def transitions(self, state: State, name: str, common: Tree | None, own: Tree | None,
                    names: set[str], option: Option) -> None:
        leaves: list[tuple[list[tuple[Tree, bool]], str, bool]] = []
        stays: list[list[tuple[Tree, bool]]] = []
        if common is not None:
            for path, leaf in _leaves(common, [], name):
                if leaf is None:
                    stays.append(path)
                elif leaf != "":
                    leaves.append((path, leaf, False))
        if own is not None:
            for path, leaf in _leaves(own, [], name):
                if leaf:
                    leaves.append((path, leaf, True))
        taken: set[str] = set()
        for path, target, is_own in leaves:
            if target not in names:
                self.report(error, f"state {name}: goto {target}: no such state in option "
                            f"{option.name}", option.file, path[-1][0] if path else None)
                continue
            excluded = stays if is_own else []
            parts = [(c, positive) for c, positive in path]
            tid = mangle(f"{name}_to_{target}")
            base, n = tid, 2
            while tid in taken:
                tid, n = f"{base}_{n}", n + 1
            taken.add(tid)
            self.result_counts["transitions"] += 1
            try:
                cond = self.guard(parts, option, excluded)
                state.transitions.append(Transition(tid, mangle(target), cond))
                self.result_counts["portable"] += 1
            except NotPortable as exc:
                self.raw[exc.construct] = self.raw.get(exc.construct, 0) + 1
                raw = self.raw_guard(parts, option, excluded)
                state.transitions.append(Transition(tid, mangle(target), raw, lang=RAW_LANG))
                self.report(warning, f"state {name}: condition of goto {target} kept as raw "
                            f"XABSL code ({exc.construct}): {raw}", option.file,
                            path[-1][0] if path else None, code="raw-code")

    def guard(self, parts: list[tuple[Tree, bool]], option: Option,
              excluded: list[list[tuple[Tree, bool]]]) -> str:
        texts = [self.part(c, positive, option) for c, positive in parts]
        for path in excluded:
            if len(path) == 1:
                texts.insert(0, self.part(path[0][0], not path[0][1], option))
                continue
            inner = " && ".join(self.part(c, positive, option) for c, positive in path)
            texts.insert(0, f"!({inner})" if inner else "false")
        return " && ".join(texts) if texts else "true"

    def part(self, cond: Tree, positive: bool, option: Option) -> str:
        if not positive and cond.data == "unary" and str(cond.children[0]) == "!":
            return self.part(cond.children[1], True, option)
        text = self.condition(cond, option)
        simple = isinstance(cond, Tree) and cond.data in ("name", "call", "true", "false",
                                                           "unary")
        wrapped = text if simple else f"({text})"
        return wrapped if positive else f"!{wrapped}"

    def raw_guard(self, parts: list[tuple[Tree, bool]], option: Option,
                  excluded: list[list[tuple[Tree, bool]]]) -> str:
        def one(c: Tree, positive: bool) -> str:
            t = f"({_text(c, option.file)})"
            return t if positive else "!" + t
        texts = [one(c, p) for c, p in parts]
        for path in excluded:
            texts.insert(0, "!(" + (" && ".join(one(c, p) for c, p in path) or "true") + ")")
        return " && ".join(texts) if texts else "true"

    def action_block(self, state: State, block: Tree, option: Option) -> None:
        for stmt in block.children:
            if not isinstance(stmt, Tree):
                continue
            if stmt.data == "call_statement":
                self.call(state, stmt.children[0], option)
            elif stmt.data == "assignment":
                target, value = str(stmt.children[0]), stmt.children[1]
                self.assignment(state, target, value, option, stmt)

    def call(self, state: State, call: Tree, option: Option) -> None:
        name = str(call.children[0])
        args = [(str(a.children[0]), a.children[1]) for a in call.children[1:]
                if isinstance(a, Tree)]
        if name in self.options and state.src is None:
            state.src = f"{name}.fsc"
            callee = self.options[name]
            for arg, value in args:
                self.result_counts["arguments"] += 1
                literal = _literal(value)
                key = arg if arg.startswith("@") else "@" + arg
                if literal is not None and key in callee.params:
                    state.overrides.append(Param(mangle(arg), literal))
                    self.result_counts["mapped"] += 1
                else:
                    self.count_raw("option argument not a literal")
                    self.keep(state, f"{name}: {arg} = {_text(value, option.file)}", call)
                    self.report(warning, f"state {state.id}: argument {arg} = "
                                f"{_text(value, option.file)} of option {name} kept as raw "
                                "code (an include overrides constants with literals only)",
                                option.file, call, code="raw-code")
            return
        if name in self.options:
            self.count_raw("second option call in a state")
            self.keep(state, _text(call, option.file) + ";", call)
            self.report(warning, f"state {state.id}: a second option call {name}(...) in one "
                        f"state kept as raw code: {_text(call, option.file)}", option.file,
                        call, code="raw-code")
            return
        action = Action(mangle(name))
        declared = self.actions.setdefault(action.id, {})
        for arg, value in args:
            self.result_counts["arguments"] += 1
            pname = mangle(arg)
            try:
                expr = self.expr(value, option)
            except NotPortable as exc:
                self.count_raw(exc.construct)
                self.keep(state, f"{name}: {arg} = {_text(value, option.file)}", value)
                self.report(warning, f"state {state.id}: argument {arg} of {name} kept as raw "
                            f"XABSL code ({exc.construct}): {_text(value, option.file)}",
                            option.file, value, code="raw-code")
                declared.setdefault(pname, "float")
                continue
            declared.setdefault(pname, "bool" if _is_bool(value, self.symbols) else "float")
            action.params.append(Param(pname, expr))
            self.result_counts["mapped"] += 1
        state.actions.append(action)

    def assignment(self, state: State, target: str, value: Tree, option: Option,
                   stmt: Tree) -> None:
        self.result_counts["arguments"] += 1
        symbol = self.symbols.get(target)
        if symbol is None:
            symbol = self.symbols[target] = Symbol(target, "bool" if _is_bool(value, {})
                                                   else "float", "output")
            if _bare(value):
                symbol.type, symbol.enum = "enum", target
        action = Action(mangle("set_" + target))
        ptype = "int" if symbol.type == "enum" else symbol.type
        self.actions.setdefault(action.id, {})["value"] = ptype
        try:
            expr = self.expr(value, option, symbol.enum if symbol.type == "enum" else None)
        except NotPortable as exc:
            self.count_raw(exc.construct)
            self.keep(state, f"{target} = {_text(value, option.file)};", stmt)
            self.report(warning, f"state {state.id}: {target} = {_text(value, option.file)} "
                        f"kept as raw XABSL code ({exc.construct}): the action "
                        f"{action.id} has no value", option.file, stmt, code="raw-code")
            self.actions[action.id]["value"] = ptype + "?"
            state.actions.append(action)
            return
        action.params.append(Param("value", expr))
        self.result_counts["mapped"] += 1
        state.actions.append(action)

    def keep(self, state: State, text: str, where: Tree | Token) -> None:
        """What a design has no place for, kept as written in the note beside the state."""
        keep_in_note(self.current, state.id, "XABSL", text, _line(where))

    def count_raw(self, construct: str) -> None:
        self.raw[construct] = self.raw.get(construct, 0) + 1

    # -- profile ------------------------------------------------------------------------
    def profile(self) -> str:
        lines = [f"# Platform generated by fsc import from the XABSL behaviour {self.name}:",
                 "# the symbols its options read, enum values as constants, its actions.",
                 f"name = {toml_string(self.name)}",
                 f"description = {toml_string('Imported from XABSL: ' + self.name)}"]
        if self.period is not None:
            lines.append(f"period = {self.period!r}")
        lines += ["", "[robot]"]
        fields = sorted(self.used_fields.values(), key=lambda s: s.name)
        keys = {self.key(s.name) for s in fields}
        for s in fields:
            key = self.key(s.name)
            if any(k.startswith(key + ".") for k in keys):
                self.diagnostics.append(warning(f"symbol {s.name} is also a group of symbols: "
                                                "left out of the profile", code="xabsl-import"))
                continue
            spec = [f'type = "{"int" if s.type == "enum" else s.type}"']
            if s.type == "float" and s.low is not None and s.high is not None:
                spec += [f"min = {s.low!r}", f"max = {s.high!r}"]
            if s.unit:
                spec.append(f"unit = {toml_string(s.unit)}")
            spec.append(f"description = {toml_string(s.role + ' symbol ' + s.name)}")
            lines.append(f"{key} = {{ {', '.join(spec)} }}")
        lines += ["", "[constants]"]
        for name, value in sorted(self.used_constants.items()):
            lines.append(f"{name} = {value}")
        lines += ["", "[actions]"]
        for name, params in sorted(self.actions.items()):
            lines.append(f"[actions.{name}]")
            lines.append(f"description = {toml_string('XABSL ' + name)}")
            for pname, ptype in params.items():
                base = ptype.rstrip("?")
                default = {"bool": "false", "int": "0", "float": "0.0"}[base]
                lines.append(f'params.{pname} = {{ type = "{base}", default = {default} }}')
        return "\n".join(lines) + "\n"


def _seconds(ms: str) -> str:
    value = float(ms) / 1000
    return repr(value)


def _calls_option(block: Tree, options: dict) -> bool:
    """An action block calls an option (which the import makes the state's include)."""
    return any(isinstance(stmt, Tree) and stmt.data == "call_statement"
               and str(stmt.children[0].children[0]) in options for stmt in block.children)


def _bare(node: Tree | Token) -> bool:
    return isinstance(node, Tree) and node.data == "name" and "." not in str(node.children[0]) \
        and str(node.children[0]) not in ("state_time", "option_time", "action_done",
                                          "action_aborted")


def _is_name(node: Tree | Token, name: str) -> bool:
    return isinstance(node, Tree) and node.data == "name" and str(node.children[0]) == name


def _is_bool(node: Tree | Token, symbols: dict[str, Symbol]) -> bool:
    if isinstance(node, Tree):
        if node.data in ("true", "false"):
            return True
        if node.data == "binary":
            return str(node.children[1]) in ("==", "!=", "<", "<=", ">", ">=", "&&", "||")
        if node.data == "unary":
            return str(node.children[0]) == "!"
        if node.data == "name":
            s = symbols.get(str(node.children[0]))
            return s is not None and s.type == "bool"
    return False


def _literal(node: Tree | Token) -> str | None:
    if isinstance(node, Tree):
        if node.data == "number":
            return str(node.children[0])
        if node.data in ("true", "false"):
            return node.data
        if node.data == "unary" and str(node.children[0]) == "-":
            inner = _literal(node.children[1])
            return None if inner is None else "-" + inner
    return None


def _contains(tree: Tree, node: Tree) -> bool:
    return any(sub is node for sub in tree.iter_subtrees())


def _leaves(node: Tree, path: list[tuple[Tree, bool]], here: str):
    """(path, target) per leaf in order: target None for a stay (or a goto here), "" where an
    if without else falls through."""
    if node.data == "goto":
        target = str(node.children[0])
        yield path, (None if target == here else target)
    elif node.data == "stay":
        yield path, None
    elif node.data == "else_only":
        yield from _leaves(node.children[0], path, here)
    elif node.data == "if_chain":
        cond, then = node.children[0], node.children[1]
        yield from _leaves(then, path + [(cond, True)], here)
        negate = _can_stay(then, here)
        rest = path + ([(cond, False)] if negate else [])
        if len(node.children) > 2:
            yield from _leaves(node.children[2], rest, here)
        else:
            yield rest, ""


def _can_stay(node: Tree, here: str) -> bool:
    if node.data == "goto":
        return str(node.children[0]) == here
    if node.data == "stay":
        return True
    if node.data == "else_only":
        return _can_stay(node.children[0], here)
    return len(node.children) < 3 or _can_stay(node.children[1], here) or \
        _can_stay(node.children[2], here)


def import_xabsl(source: str | Path, name: str | None = None, *,
                 period: float | None = None) -> XabslImport:
    """Import an XABSL option file, an agent root (follows include) or a folder of them.

    ``period``: the robot's cycle in seconds, written into the profile (default: the
    profile default)."""
    source = Path(source)
    files = [parse_file(p) for p in collect_files(source)]
    behaviour = mangle(name or (source.name if source.is_dir() else source.stem))
    importer = _Importer(files, behaviour, period)
    own = {p.resolve() for p in ([source] if source.is_file() and not _is_root(files[0])
                                 else collect_files(source))}
    designs: dict[str, Machine] = {}
    for option in importer.options.values():
        if option.file.path.resolve() in own:
            designs[mangle(option.name)] = importer.machine(option)
    if not designs:
        importer.diagnostics.append(error(f"{source}: no XABSL option found", file=str(source),
                                          code="xabsl-import"))
    counts = importer.result_counts
    return XabslImport(designs, behaviour, importer.profile(), importer.diagnostics,
                       counts["portable"], counts["transitions"], counts["mapped"],
                       counts["arguments"], importer.raw)


def _is_root(f: SourceFile) -> bool:
    return any(isinstance(i, Tree) and i.data in ("include", "agent") for i in f.tree.children)
