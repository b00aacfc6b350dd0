"""CABSL behaviours (B-Human's C++ option macros) into ``.fsc`` designs (docs/import.md).

One option becomes one design with ``order="decide-act"`` (CABSL decides, then acts on the new
state in the same cycle). The file is read with Lark (``cabsl.lark``): its C++ tokens, grouped by
their brackets; the option structure (head, ``common_transition``, states, ``transition`` and
``action`` blocks) and the statements inside (``if``/``else`` trees, ``goto``, calls,
assignments, declarations) are read from those groups here, and each C++ expression is parsed
again with the grammar's ``expression`` rule. A ``transition`` tree becomes ordered guarded
transitions: each ``goto`` gets the conjunction of the conditions on its path (an ``else``
adds the negation of its ``if`` only when the ``if`` branch may end without a ``goto``); a ``goto``
to the state itself stops the decision, so later transitions exclude its path. The
``common_transition`` comes before every state's own. Option calls in an action become an
included sub-design (the last one called, whose target/aborted state ``action_done`` reads)
or actions with arguments; ``args``/``defs``/``load`` become constants overridable per
include. What the condition language cannot say (method calls with arguments, locals computed
by C++ code, ``option_time``, ``vars``, lambdas, side effects) stays raw: a ``lang="cabsl"``
transition with the original condition, or a note beside the state with the original
statement; each is reported once with its line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from lark import Lark, Token, Tree
from lark.exceptions import LarkError, UnexpectedCharacters
from lark.tree import Meta

from fsc.diagnostics import Diagnostic, error, note, warning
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
from fsc.model import (
    END_ABORTED,
    END_TARGET,
    Action,
    Constant,
    Machine,
    Param,
    State,
    Transition,
)

RAW_LANG = "cabsl"
SUFFIXES = (".cpp", ".h", ".hpp", ".cc", ".cabsl")
STATE_MACROS = ("initial_state", "state", "target_state", "aborted_state")
_HEAD_CLAUSES = ("args", "defs", "load", "vars")
_BOOL_TYPES = {"bool"}
_INT_TYPES = {"int", "unsigned", "short", "long", "char", "size_t", "int8_t", "int16_t",
              "int32_t", "int64_t", "uint8_t", "uint16_t", "uint32_t", "uint64_t",
              "unsigned int"}
_FLOAT_TYPES = {"float", "double", "Angle"}
_FUNCTIONS = {"abs": 1, "std::abs": 1, "fabs": 1, "std::fabs": 1, "min": 2, "std::min": 2,
              "max": 2, "std::max": 2}
_UNITS = {"deg": math.pi / 180, "rad": 1.0, "mm": 1.0, "ms": 1.0, "s": 1.0, "percent": 0.01}
_DEFAULTS = {"bool": "false", "int": "0", "float": "0.0"}
_MAX_EXPRESSION_DEPTH = 60  # below the condition language's own depth limit
_BOOLEAN_OPS = ("&&", "||", "==", "!=", "<", "<=", ">", ">=")


@cache
def _parser() -> Lark:
    """The expression parser (LALR, positions kept for reports)."""
    grammar = (Path(__file__).with_name("cabsl.lark")).read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", start="expression", propagate_positions=True,
                maybe_placeholders=False)


@cache
def _lexer() -> Lark:
    """The same grammar's tokens for whole files (a file is read as groups of them)."""
    grammar = (Path(__file__).with_name("cabsl.lark")).read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", lexer="basic", start="tokens")


class NotPortable(Exception):
    """A C++ construct without a meaning in the condition language (its name for reports)."""

    def __init__(self, construct: str) -> None:
        super().__init__(construct)
        self.construct = construct


Piece = Tree | Token


@dataclass
class SourceFile:
    path: Path
    text: str
    unit: Tree


@dataclass
class Decl:
    """One entry of ``args``/``defs``/``load``/``vars``: ``(TYPE)(DEFAULT) NAME``."""

    kind: str
    type: str
    name: str
    default: list[Piece] | None
    line: int | None
    file: SourceFile | None = None  # where the default is written (a declaration's file)


@dataclass
class Option:
    name: str
    file: SourceFile
    line: int | None
    decls: list[Decl] = field(default_factory=list)
    body: list[Piece] | None = None  # the pieces of its { } (None: declared only)

    def decl(self, name: str) -> Decl | None:
        return next((d for d in self.decls if d.name == name), None)

    @property
    def args(self) -> list[Decl]:
        return [d for d in self.decls if d.kind == "args"]


@dataclass
class Stmt:
    """A statement of an option body, read from the token groups."""

    kind: str  # if | block | goto | simple | state | common | transition | action | other
    pieces: list[Piece]
    line: int | None
    cond: list[Piece] | None = None
    then: Stmt | None = None
    otherwise: Stmt | None = None
    body: list[Stmt] = field(default_factory=list)
    name: str = ""  # goto target, state name, state macro


@dataclass
class CabslImport(BehaviourImport):
    """An XABSL-like import result, and what an action block became."""

    actions: int = 0  # calls and assignments in action blocks that became actions or includes
    statements: int = 0  # statements in action blocks
    actions_with_arguments: int = 0  # of the actions and includes: those given arguments
    actions_fully_mapped: int = 0  # ... and of these, those with every argument mapped
    locals: int = 0  # declarations in action blocks (read where arguments use them)


# ---- reading files ----------------------------------------------------------------------------

def parse_file(path: Path) -> SourceFile:
    """Parse one CABSL file into token groups; unbalanced brackets or a character C++ has no
    use for are a DesignLoadError at their line and column."""
    text = read_source(path)
    try:
        unit = _groups(_lexer().lex(text), path)
    except UnexpectedCharacters as exc:
        found = text[exc.pos_in_stream or 0]
        raise DesignLoadError(f"CABSL syntax error: unexpected character {found!r}",
                              file=str(path), line=exc.line, column=exc.column) from None
    except LarkError as exc:
        raise DesignLoadError(f"CABSL syntax error: {exc}", file=str(path)) from None
    return SourceFile(path, text, unit)


_CLOSERS = {"(": (")", "paren"), "{": ("}", "brace"), "[": ("]", "bracket")}


def _groups(tokens, path: Path) -> Tree:
    """The tokens of a file as nested groups: Tree("paren"|"brace"|"bracket") per pair of
    brackets (its meta spans both), the file a Tree("unit"). A bracket without its partner
    is a DesignLoadError at the place that shows it."""
    stack: list[tuple[Token | None, list[Piece]]] = [(None, [])]
    last: Token | None = None
    for token in tokens:
        last = token
        value = str(token)
        if value in _CLOSERS:
            if len(stack) > MAX_NESTING:
                raise DesignLoadError(f"CABSL brackets nested deeper than {MAX_NESTING}",
                                      file=str(path), line=token.line, column=token.column)
            stack.append((token, []))
        elif value in (")", "}", "]"):
            opener, children = stack.pop() if len(stack) > 1 else (None, [])
            if opener is None or _CLOSERS[str(opener)][0] != value:
                raise DesignLoadError(f"CABSL syntax error: unexpected {value!r}"
                                      + (f" (the {str(opener)!r} at line {opener.line} is "
                                         "not closed)" if opener is not None else ""),
                                      file=str(path), line=token.line, column=token.column)
            meta = Meta()
            meta.empty = False
            meta.line, meta.column = opener.line or 0, opener.column or 0
            meta.start_pos, meta.end_pos = opener.start_pos or 0, token.end_pos or 0
            meta.end_line, meta.end_column = token.end_line or 0, token.end_column or 0
            stack[-1][1].append(Tree(_CLOSERS[str(opener)][1], children, meta))
        else:
            stack[-1][1].append(token)
    if len(stack) > 1:
        opener = stack[-1][0]
        assert opener is not None
        raise DesignLoadError(f"CABSL syntax error: unexpected end of file (the "
                              f"{str(opener)!r} at line {opener.line} is not closed)",
                              file=str(path), line=last.end_line if last else None,
                              column=last.end_column if last else None)
    return Tree("unit", stack[0][1])


def looks_like_cabsl(text: str) -> bool:
    """C++ with CABSL options: an ``option(`` head and a state macro or a declaration."""
    return bool(re.search(r"^\s*option\s*\(", text, re.M)) and (
        bool(re.search(r"\b(initial_state|common_transition)\b", text))
        or bool(re.search(r"^\s*option\s*\([^;{]*\)\s*;", text, re.M)))


def collect_files(source: Path) -> list[Path]:
    """A folder: every C++ file under it that holds an option; a file: that file."""
    if not source.is_dir():
        return [source]
    found = []
    for path in sorted(source.rglob("*")):
        if path.suffix in SUFFIXES and path.is_file():
            try:
                head = path.read_text(encoding="utf-8", errors="replace")
            except OSError:
                continue
            if re.search(r"^\s*option\s*\(", head, re.M):
                found.append(path)
    return found


def _is(piece: Piece, *values: str) -> bool:
    return isinstance(piece, Token) and str(piece) in values


def _group(piece: Piece | None, kind: str) -> bool:
    return isinstance(piece, Tree) and piece.data == kind


def _line(piece: Piece | None) -> int | None:
    if piece is None:
        return None
    if isinstance(piece, Token):
        return piece.line
    return getattr(piece.meta, "line", None)


def _start(piece: Piece) -> int:
    return piece.start_pos if isinstance(piece, Token) else piece.meta.start_pos  # type: ignore


def _end(piece: Piece) -> int:
    return piece.end_pos if isinstance(piece, Token) else piece.meta.end_pos  # type: ignore


def _span(pieces: list[Piece], f: SourceFile) -> str:
    """The source text of some pieces on one line: comments left out (a // comment would
    swallow the rest), white space folded."""
    if not pieces:
        return ""
    text = _COMMENT_OR_STRING.sub(lambda m: m.group(0) if m.group(0)[0] in "\"'" else " ",
                                  f.text[_start(pieces[0]):_end(pieces[-1])])
    return " ".join(text.split())


_COMMENT_OR_STRING = re.compile(r'"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'|//[^\n]*|/\*.*?\*/',
                                re.S)


def _inner(group: Tree) -> list[Piece]:
    return list(group.children)


def _split(pieces: list[Piece], sep: str = ",") -> list[list[Piece]]:
    parts: list[list[Piece]] = [[]]
    for p in pieces:
        if _is(p, sep):
            parts.append([])
        else:
            parts[-1].append(p)
    return [p for p in parts if p] if any(parts) else []


def _read_decls(kind: str, pieces: list[Piece], f: SourceFile) -> list[Decl]:
    decls = []
    for part in _split(pieces):
        groups = [p for p in part if _group(p, "paren")]
        names = [p for p in part if isinstance(p, Token) and p.type == "NAME"]
        if not groups or not names:
            continue
        type_ = _span(_inner(groups[0]), f) if isinstance(groups[0], Tree) else ""
        default = _inner(groups[1]) if len(groups) > 1 and isinstance(groups[1], Tree) else None
        decls.append(Decl(kind, type_, str(names[-1]), default, _line(part[0]), f))
    return decls


def read_options(f: SourceFile) -> list[Option]:
    """Every ``option(...)`` head with its ``{ body }`` (or ``;`` for a declaration)."""
    pieces = list(f.unit.children)
    found = []
    for i, piece in enumerate(pieces[:-1]):
        if not (_is(piece, "option") and _group(pieces[i + 1], "paren")):
            continue
        head = _inner(pieces[i + 1])  # type: ignore[arg-type]
        parts = _split(head)
        if not parts:
            continue
        names = [p for p in parts[0] if isinstance(p, Token) and p.type == "NAME"]
        if not names:
            continue
        option = Option(str(names[-1]), f, _line(piece))
        for part in parts[1:]:
            if len(part) == 2 and isinstance(part[0], Token) and str(part[0]) in _HEAD_CLAUSES \
                    and _group(part[1], "paren"):
                option.decls += _read_decls(str(part[0]), _inner(part[1]), f)  # type: ignore
        after = pieces[i + 2] if i + 2 < len(pieces) else None
        if after is not None and _group(after, "brace"):
            option.body = _inner(after)  # type: ignore[arg-type]
        found.append(option)
    return found


MAX_NESTING = 100
"""Brackets and statements nest at most this deep in a file the import reads (deeper is an
error at the place, never a crash of the reader)."""


class TooDeep(DesignLoadError):
    """Statements nested deeper than MAX_NESTING."""


def read_statements(pieces: list[Piece], depth: int = 0) -> list[Stmt]:
    """The statements in a run of pieces: C++'s statement shapes, CABSL's macros."""
    out: list[Stmt] = []
    i = 0
    while i < len(pieces):
        stmt, i = _statement(pieces, i, depth)
        if stmt is not None:
            out.append(stmt)
    return out


def _statement(pieces: list[Piece], i: int, depth: int) -> tuple[Stmt | None, int]:
    p = pieces[i]
    if depth > MAX_NESTING:
        raise TooDeep(f"CABSL statements nested deeper than {MAX_NESTING}", line=_line(p))
    depth += 1
    nxt = pieces[i + 1] if i + 1 < len(pieces) else None
    if _is(p, ";"):
        return None, i + 1
    if _group(p, "brace"):
        return Stmt("block", [p], _line(p), body=read_statements(_inner(p), depth)), i + 1  # type: ignore
    if isinstance(p, Token) and p.type == "NAME":
        word = str(p)
        if word in STATE_MACROS and _group(nxt, "paren") and i + 2 < len(pieces) \
                and _group(pieces[i + 2], "brace"):
            names = [t for t in _inner(nxt) if isinstance(t, Token)]  # type: ignore[arg-type]
            body = read_statements(_inner(pieces[i + 2]), depth)  # type: ignore[arg-type]
            return Stmt("state", pieces[i:i + 3], _line(p), body=body,
                        name=str(names[0]) if names else "", cond=[p]), i + 3
        if word in ("common_transition", "transition", "action") and _group(nxt, "brace"):
            kind = "common" if word == "common_transition" else word
            return Stmt(kind, [p, nxt], _line(p),  # type: ignore[list-item]
                        body=read_statements(_inner(nxt), depth)), i + 2  # type: ignore[arg-type]
        if word == "if" and _group(nxt, "paren"):
            then, j = _statement(pieces, i + 2, depth) if i + 2 < len(pieces) else (None, i + 2)
            otherwise = None
            if j < len(pieces) and _is(pieces[j], "else"):
                otherwise, j = (_statement(pieces, j + 1, depth) if j + 1 < len(pieces)
                                else (None, j + 1))
            return Stmt("if", pieces[i:j], _line(p), cond=_inner(nxt),  # type: ignore
                        then=then, otherwise=otherwise), j
        if word == "goto" and isinstance(nxt, Token) and nxt.type == "NAME":
            j = i + 2
            if j < len(pieces) and _is(pieces[j], ";"):
                j += 1
            return Stmt("goto", pieces[i:j], _line(p), name=str(nxt)), j
        if word in ("for", "while", "switch") and _group(nxt, "paren"):
            inner, j = _statement(pieces, i + 2, depth) if i + 2 < len(pieces) else (None, i + 2)
            return Stmt("other", pieces[i:j], _line(p), name=word), j
        if word == "do":
            inner, j = _statement(pieces, i + 1, depth) if i + 1 < len(pieces) else (None, i + 1)
            while j < len(pieces) and not _is(pieces[j], ";"):
                j += 1
            return Stmt("other", pieces[i:j + 1], _line(p), name=word), j + 1
    j = i
    while j < len(pieces) and not _is(pieces[j], ";"):
        j += 1
    return Stmt("simple", pieces[i:j], _line(p)), j + 1


# ---- the importer -----------------------------------------------------------------------------

@dataclass
class _Local:
    """A local declared with an initialiser (``const float d = ...;``): the initialiser,
    read where a condition uses the local (the local stands for it), or why it cannot be."""

    value: Piece | None
    why: str = ""
    lambda_: bool = False  # a lambda without parameters returning ``value``


@dataclass
class _Scope:
    option: Option
    state: State | None = None
    includes: bool = False  # the state includes an option: action_done has a meaning
    locals: dict[str, _Local] = field(default_factory=dict)


class _Importer:
    def __init__(self, files: list[SourceFile], name: str, period: float | None) -> None:
        self.name = name
        self.period = period
        self.diagnostics: list[Diagnostic] = []
        self.options: dict[str, Option] = {}
        self.fields: dict[str, tuple[str, str]] = {}  # key -> (type, C++ spelling)
        self.enums: dict[str, list[str]] = {}  # "A::B" scope -> values in order met
        self.actions: dict[str, tuple[str, dict[str, str]]] = {}  # id -> (spelling, params)
        self.counts = dict.fromkeys(("portable", "transitions", "mapped", "arguments", "actions",
                                     "statements", "with_arguments", "all_mapped", "locals"), 0)
        self.raw: dict[str, int] = {}
        self.reported: set[int] = set()
        self.stateful: dict[str, bool] = {}
        self.depth = 0  # of the expression being translated
        for f in files:
            for option in read_options(f):
                self.add_option(option)

    def add_option(self, option: Option) -> None:
        known = self.options.get(option.name)
        if known is None:
            self.options[option.name] = option
            return
        # a declaration (defaults of args) and a definition (the body) of one option
        if known.body is not None and option.body is not None:
            self.report(warning, f"option {option.name} defined twice: the first is kept",
                        option.file, option.line)
            return
        body, decls = (known, option) if known.body is not None else (option, known)
        defaults = {d.name: d for d in decls.decls if d.default is not None}
        for d in body.decls:
            if d.default is None and d.name in defaults:
                d.default, d.file = defaults[d.name].default, defaults[d.name].file
        if not body.decls:
            body.decls = decls.decls
        self.options[option.name] = body

    def report(self, make, message: str, f: SourceFile, line: int | None,
               code: str = "cabsl-import") -> None:
        self.diagnostics.append(make(message, file=str(f.path), line=line, code=code))

    def count_raw(self, construct: str) -> None:
        self.raw[construct] = self.raw.get(construct, 0) + 1

    def has_states(self, name: str) -> bool:
        if name not in self.stateful:
            option = self.options.get(name)
            try:
                self.stateful[name] = option is not None and option.body is not None and any(
                    s.kind == "state" for s in read_statements(option.body))
            except TooDeep:
                self.stateful[name] = True  # reported where the option is imported
        return self.stateful[name]

    # -- expressions ----------------------------------------------------------------------------
    def parse_expr(self, pieces: list[Piece], f: SourceFile) -> Piece:
        text = f.text[_start(pieces[0]):_end(pieces[-1])] if pieces else ""
        if re.search(r"\[[^\]]*\]\s*(\([^)]*\))?\s*(mutable\s*)?\{", text):
            raise NotPortable("lambda")
        try:
            return _parser().parse(text).children[0]
        except LarkError:
            raise NotPortable(_why_not(text)) from None

    def expr(self, node: Piece, scope: _Scope, want: str | None = None) -> str:
        """The condition-language text of a C++ expression; ``want`` is the type the place
        needs (``bool`` for conditions), which types the fields read there."""
        self.depth += 1
        try:
            if self.depth > _MAX_EXPRESSION_DEPTH:
                raise NotPortable("expression nested too deeply")
            return self.translate(node, scope, want)
        finally:
            self.depth -= 1

    def translate(self, node: Piece, scope: _Scope, want: str | None) -> str:
        if isinstance(node, Token):
            raise NotPortable(f"token {node.type}")
        kind, kids = node.data, node.children
        if want == "bool" and (kind == "number" or _names(node, "state_time") or (
                kind == "binary" and str(kids[1]) in ("+", "-", "*", "/", "%"))):
            return f"{self.group(node, scope, 'float')} != 0"  # C++: a number as a truth
        if kind == "number":
            return _number(str(kids[0]))
        if kind in ("true", "false"):
            return kind
        if kind == "name":
            return self.name_expr(_qualified(kids[0]), scope, want)
        if kind == "unary":
            op = str(kids[0])
            return f"{op}{self.group(kids[1], scope, 'bool' if op == '!' else 'float')}"
        if kind == "binary":
            left, op_token, right = kids
            op = str(op_token)
            if op in ("<", "<=", ">", ">=") and _names(left, "state_time") and \
                    isinstance(right, Tree) and right.data == "number":
                return f"state.time {op} {_seconds(_number(str(right.children[0])))}"
            if op in ("&&", "||"):
                sides = [self.expr(k, scope, "bool") if _binary(k, op) else
                         self.group(k, scope, "bool") for k in (left, right)]
                return f" {op} ".join(sides)
            if op in ("==", "!="):
                side = "int" if _scoped(left) or _scoped(right) else \
                    "bool" if _boolish(left) or _boolish(right) else "float"
                return f"{self.group(left, scope, side)} {op} {self.group(right, scope, side)}"
            return f"{self.group(left, scope, 'float')} {op} {self.group(right, scope, 'float')}"
        if kind == "member":
            return self.field(node, scope, want)
        if kind == "call":
            target = kids[0]
            args = [a for a in kids[1:] if isinstance(a, Tree) and a.data == "arguments"]
            values = list(args[0].children) if args else []
            if isinstance(target, Tree) and target.data == "name":
                fname = _qualified(target.children[0])
                if fname in _FUNCTIONS and len(values) == _FUNCTIONS[fname]:
                    short = fname.split("::")[-1].replace("fabs", "abs")
                    inner = ", ".join(self.expr(v, scope, "float") for v in values)
                    return f"{short}({inner})"
                local = scope.locals.get(fname)
                if local is not None and local.lambda_ and local.value is not None and \
                        not values:
                    try:
                        return f"({self.expr(local.value, scope, want)})"
                    except NotPortable as exc:
                        raise NotPortable("lambda computed by C++ code") from exc
                if values or "::" in fname or fname in scope.locals or fname in self.options:
                    raise NotPortable("lambda" if fname in scope.locals else "function call")
                # a query of the behaviour without arguments, as theX.isY(): a value
                return self.robot_field(fname, fname + "()", want)
            if values:
                raise NotPortable("method call with arguments")
            return self.field(target, scope, want, call=True)
        if kind == "index":
            raise NotPortable("array index")
        if kind == "ternary":
            raise NotPortable("conditional expression ?:")
        if kind in ("designated", "braced"):
            raise NotPortable("braced initialiser")
        raise NotPortable(kind)

    def group(self, node: Piece, scope: _Scope, want: str | None = None) -> str:
        text = self.expr(node, scope, want)
        simple = isinstance(node, Tree) and node.data in ("number", "true", "false", "name",
                                                           "member", "call", "unary")
        return text if simple else f"({text})"

    def name_expr(self, name: str, scope: _Scope, want: str | None) -> str:
        option = scope.option
        if name == "state_time":
            return "(state.time * 1000)"
        if name in ("option_time",):
            raise NotPortable("option_time")
        if name in ("action_done", "action_aborted"):
            if not scope.includes:
                raise NotPortable(f"{name} without an option call")
            return "state.done" if name == "action_done" else "state.aborted"
        if name in scope.locals:
            local = scope.locals[name]
            if local.value is None:
                raise NotPortable(local.why)
            try:
                return f"({self.expr(local.value, scope, want)})"
            except NotPortable as exc:
                raise NotPortable("local computed by C++ code") from exc
        decl = option.decl(name)
        if decl is not None:
            if decl.kind == "vars":
                raise NotPortable("option variable (vars)")
            if _plain_type(decl.type) is None:
                raise NotPortable("argument of a C++ class type")
            return mangle(name)
        if "::" in name:
            return self.enum_constant(name)
        if re.fullmatch(r"the[A-Z]\w*", name):
            raise NotPortable("a whole representation")
        return self.robot_field(name, name, want)

    def enum_constant(self, name: str) -> str:
        scope, _, value = name.rpartition("::")
        values = self.enums.setdefault(scope, [])
        if value not in values:
            values.append(value)
        return mangle(name.replace("::", "_"))

    def field(self, node: Tree, scope: _Scope, want: str | None, call: bool = False) -> str:
        """A member chain on a representation (``theGameState.isPlaying()``, a zero-argument
        query counts as a value) becomes the robot field ``gameState.isPlaying``."""
        parts: list[str] = []
        cur: Piece = node
        while isinstance(cur, Tree) and cur.data == "member":
            parts.insert(0, str(cur.children[-1]))
            cur = cur.children[0]
        if isinstance(cur, Tree) and cur.data == "call" and len(cur.children) == 1:
            raise NotPortable("member of a call result")
        if isinstance(cur, Tree) and cur.data == "index":
            raise NotPortable("array index")
        if not (isinstance(cur, Tree) and cur.data == "name"):
            raise NotPortable("member of an expression")
        base = _qualified(cur.children[0])
        if base in scope.locals or scope.option.decl(base) is not None:
            local = scope.locals.get(base)
            decl = scope.option.decl(base)
            if decl is not None and decl.kind == "vars":
                raise NotPortable("option variable (vars)")
            raise NotPortable(local.why if local is not None and local.value is None
                              else "member of a local or argument")
        if base == "this" or "::" in base:
            raise NotPortable("member of a class or this")
        spelling = ".".join([base, *parts]) + ("()" if call else "")
        head = re.sub(r"^the([A-Z])", lambda m: m.group(1).lower(), base)
        return self.robot_field(".".join([head, *parts]), spelling, want)

    def robot_field(self, dotted: str, spelling: str, want: str | None) -> str:
        key = field_key(dotted)
        type_ = want if want in ("bool", "int", "float") else "float"
        known = self.fields.get(key)
        if known is not None and known[0] != type_:
            # a number wins over bool, int over float (compared with enum values)
            type_ = "int" if "int" in (known[0], type_) else "float"
        self.fields[key] = (type_, spelling)
        # the final type is known at the end (a number wins): _finish spells a read in a
        # bool place of a field that became a number as a comparison with 0
        return f"\0{'b' if want == 'bool' else 'n'}{key}\0"

    def guess(self, node: Piece, scope: _Scope) -> str:
        """The type of an argument value, as far as the source tells (float when not)."""
        if _boolish(node):
            return "bool"
        if _scoped(node):
            return "int"
        if isinstance(node, Tree) and node.data == "name":
            decl = scope.option.decl(_qualified(node.children[0]))
            if decl is not None:
                return _plain_type(decl.type) or "float"
        return "float"

    def condition(self, pieces: list[Piece], scope: _Scope) -> str:
        return self.expr(self.parse_expr(pieces, scope.option.file), scope, "bool")

    def local(self, stmt: Stmt, scope: _Scope) -> bool:
        """Read ``TYPE NAME = EXPR;`` / ``TYPE NAME(EXPR);`` into the scope; False: not one."""
        pieces = stmt.pieces
        eq = next((k for k, p in enumerate(pieces) if _is(p, "=")), None)
        if eq is not None and eq >= 2 and isinstance(pieces[eq - 1], Token) and \
                pieces[eq - 1].type == "NAME" and all(  # type: ignore[union-attr]
                    isinstance(p, Token) and (p.type in ("NAME", "SCOPE", "LT", "GT", "COMMA")
                                              or str(p) in ("&", "*")) for p in pieces[:eq - 1]):
            name = str(pieces[eq - 1])
            value = pieces[eq + 1:]
        elif len(pieces) >= 3 and _group(pieces[-1], "paren") and isinstance(pieces[-2], Token) \
                and pieces[-2].type == "NAME" and all(  # type: ignore[union-attr]
                    isinstance(p, Token) and p.type in ("NAME", "SCOPE") for p in pieces[:-2]):
            name = str(pieces[-2])
            value = _inner(pieces[-1])  # type: ignore[arg-type]
        else:
            return False
        body = _lambda_result(value)
        if body is not None:  # [&] { return EXPR; } : a call of it reads EXPR
            try:
                scope.locals[name] = _Local(self.parse_expr(body, scope.option.file), lambda_=True)
            except NotPortable:
                scope.locals[name] = _Local(None, "lambda")
            return True
        type_words = [str(p) for p in (pieces[:eq - 1] if eq is not None else pieces[:-2])
                      if str(p) not in ("const", "constexpr", "static", "&", "*")]
        type_ = " ".join(type_words)
        if not value:
            scope.locals[name] = _Local(None, "local computed by C++ code")
        elif type_ != "auto" and _plain_type(type_) is None:
            scope.locals[name] = _Local(None, "local of a C++ class type")
        else:
            try:
                scope.locals[name] = _Local(self.parse_expr(value, scope.option.file))
            except NotPortable as exc:
                scope.locals[name] = _Local(None, "local computed by C++ code"
                                            if exc.construct != "lambda" else "lambda")
        return True

    # -- options --------------------------------------------------------------------------------
    def machine(self, option: Option) -> Machine:
        f = option.file
        machine = Machine(name=option.name, order="decide-act",
                          platform=f"{self.name}.platform.toml")
        scope = _Scope(option)
        for d in option.decls:
            # what a design cannot hold stays in the option's note as written, for the raw
            # code that reads it (a writer puts these lines back into the option head)
            head = f"{d.kind}(({d.type})" + (f"({_span(d.default, d.file or f)})"
                                             if d.default else "") + f" {d.name})"
            if d.kind == "vars":
                self.report(note, f"option {option.name}: variable {d.name} ({d.type}) is "
                            "not a design element: a design has no variables (conditions "
                            "reading it are raw code)", f, d.line)
                self.raw_note(machine, None, head, d.line)
                continue
            ptype = _plain_type(d.type)
            if ptype is None:
                self.report(note, f"option {option.name}: {d.kind} {d.name} of type {d.type} "
                            "is not a constant (only bool, int and float are): reading it "
                            "is raw code", f, d.line)
                self.raw_note(machine, None, head, d.line)
                continue
            value = self.literal(d.default, d.file or f, ptype)
            if d.kind == "load":
                self.report(note, f"option {option.name}: {d.name} is loaded from a "
                            f"configuration file in CABSL: the constant starts as {value}", f,
                            d.line)
            machine.constants.append(Constant(mangle(d.name), value))
        statements = read_statements(option.body or [])
        common = next((s for s in statements if s.kind == "common"), None)
        states = [s for s in statements if s.kind == "state"]
        # code before the states runs in every cycle, whatever the state: its output
        # assignments and calls become the first actions of every state
        prelude = State(machine.name)
        for s in statements:
            if s.kind in ("state", "common"):
                continue
            if s.kind == "simple" and self.local(s, scope):
                # conditions read it inlined; raw code reads it by name
                self.raw_note(machine, None, _span(s.pieces, f) + ";", s.line)
                continue
            if s.kind == "simple" and _call_name(s) not in (None, "select_option") and \
                    not self.has_states(_call_name(s) or "") and \
                    self.call(machine, prelude, s, scope):
                continue
            if s.kind == "simple" and self.assignment(machine, prelude, s, scope):
                continue
            self.raw_statement(machine, None, s, f, "C++ code run before the states")
        if prelude.actions:
            self.report(note, f"option {option.name}: the code before its states runs in "
                        "every cycle: its actions come first in every state (after the "
                        "decision, where CABSL runs it before)", f, option.line)
        names = {s.name for s in states}
        for s in states:
            state = State(mangle(s.name))
            macro = str(s.cond[0]) if s.cond else "state"
            if macro == "initial_state" and machine.initial is None:
                machine.initial = state.id
            if macro == "target_state":
                state.end = END_TARGET
            elif macro == "aborted_state":
                state.end = END_ABORTED
            machine.states.append(state)
            state.actions = [Action(a.id, [Param(p.name, p.expr) for p in a.params])
                             for a in prelude.actions]
            own = next((b for b in s.body if b.kind == "transition"), None)
            action = next((b for b in s.body if b.kind == "action"), None)
            for other in s.body:
                if other.kind not in ("transition", "action"):
                    self.raw_statement(machine, state, other, f, "code outside transition "
                                       "and action")
            state_scope = _Scope(option, state, locals=dict(scope.locals))
            if action is not None:
                # the include is known before the transitions: action_done reads it
                state_scope.includes = self.include_of(action) is not None
            self.transitions(machine, state, s.name, common, own, names, state_scope)
            if action is not None:
                self.action_block(machine, state, action, _Scope(
                    option, state, state_scope.includes, dict(scope.locals)))
        if states and machine.initial is None:
            self.report(warning, f"option {option.name} has no initial_state: the first "
                        "state is initial", f, option.line)
            machine.initial = machine.states[0].id
        return machine

    def literal(self, pieces: list[Piece] | None, f: SourceFile, ptype: str) -> str:
        default = _DEFAULTS[ptype]
        if not pieces:
            return default
        try:
            node = self.parse_expr(pieces, f)
        except NotPortable:
            return default
        text = _literal(node, self)
        if text is None:
            return default
        if ptype == "float" and re.fullmatch(r"-?\d+", text):
            return text + ".0"
        return text

    def include_of(self, action: Stmt) -> Stmt | None:
        """The last unconditional call of an option with states in an action block: the
        included sub-design (CABSL's action_done reads the last option called)."""
        calls = [s for s in action.body if s.kind == "simple" and _call_name(s) is not None
                 and self.has_states(_call_name(s) or "")]
        return calls[-1] if calls else None

    # -- transitions ----------------------------------------------------------------------------
    def transitions(self, machine: Machine, state: State, name: str, common: Stmt | None,
                    own: Stmt | None, names: set[str], scope: _Scope) -> None:
        f = scope.option.file
        walk_order = []
        leftovers: list[tuple[Stmt, bool]] = []
        for block in (common, own):
            if block is not None:
                walk = _Walk(self, scope, name)
                walk.run(block.body, [], [])
                walk_order.extend(walk.leaves)
                leftovers += [(stmt, block is common) for stmt in walk.leftovers]
        taken: set[str] = set()
        stops = []
        for path, target, effects, line in walk_order:
            if target is None:
                stops.append(path)
                continue
            if target not in names:
                self.report(error, f"state {name}: goto {target}: no such state in option "
                            f"{scope.option.name}", f, line)
                continue
            tid = mangle(f"{name}_to_{target}")
            base, n = tid, 2
            while tid in taken:
                tid, n = f"{base}_{n}", n + 1
            taken.add(tid)
            self.counts["transitions"] += 1
            try:
                if effects:
                    raise NotPortable("side effect in a transition")
                cond = self.guard(path, stops, scope)
                state.transitions.append(Transition(tid, mangle(target), cond))
                self.counts["portable"] += 1
            except NotPortable as exc:
                self.count_raw(exc.construct)
                raw = self.raw_guard(path, stops, effects, f)
                state.transitions.append(Transition(tid, mangle(target), raw, lang=RAW_LANG))
                where = _line(path[-1][0][0]) if path and path[-1][0] else line
                self.report(warning, f"state {name}: condition of goto {target} kept as raw "
                            f"CABSL code ({exc.construct}): {raw}", f, where, code="raw-code")
        for leftover, in_common in leftovers:
            if in_common and id(leftover) in self.reported:
                continue  # a common_transition's: once, in a note of its own
            self.reported.add(id(leftover))
            self.raw_statement(machine, None if in_common else state, leftover, f,
                               "statement in a transition",
                               about="common_transition" if in_common else None)

    def guard(self, path: list[tuple[list[Piece], bool]],
              stops: list[list[tuple[list[Piece], bool]]], scope: _Scope) -> str:
        texts = []
        for stop in stops:
            inner = " && ".join(self.part(c, positive, scope) for c, positive in stop)
            texts.append(f"!({inner})" if len(stop) > 1 else
                         self.part(stop[0][0], not stop[0][1], scope) if stop else "false")
        texts += [self.part(c, positive, scope) for c, positive in path]
        # a stop's negation may repeat a conjunct of the path's own
        texts = list(dict.fromkeys(c for t in texts for c in _conjuncts(t)))
        if len(texts) == 1 and texts[0].startswith("(") and _balanced(texts[0][1:-1]):
            return texts[0][1:-1]
        return " && ".join(texts) if texts else "true"

    def part(self, cond: list[Piece], positive: bool, scope: _Scope) -> str:
        node = self.parse_expr(cond, scope.option.file)
        if positive and _binary(node, "&&"):
            return self.expr(node, scope, "bool")  # joined by && anyway
        if not positive and isinstance(node, Tree) and node.data == "unary" and \
                str(node.children[0]) == "!":
            text = self.expr(node.children[1], scope, "bool")
            inner = node.children[1]
            return text if _simple(inner) else f"({text})"
        if not positive and isinstance(node, Tree) and node.data == "binary" and \
                str(node.children[1]) in ("==", "!="):
            flipped = Tree("binary", [node.children[0], Token("EQOP", "!=" if str(
                node.children[1]) == "==" else "=="), node.children[2]], node.meta)
            return f"({self.expr(flipped, scope, 'bool')})"
        text = self.expr(node, scope, "bool")
        wrapped = text if _simple(node) else f"({text})"
        return wrapped if positive else f"!{wrapped}"

    def raw_guard(self, path: list[tuple[list[Piece], bool]],
                  stops: list[list[tuple[list[Piece], bool]]], effects: list[Stmt],
                  f: SourceFile) -> str:
        def one(c: list[Piece], positive: bool) -> str:
            t = f"({_span(c, f)})"
            return t if positive else "!" + t
        texts = ["!(" + (" && ".join(one(c, p) for c, p in stop) or "true") + ")"
                 for stop in stops]
        texts += [one(c, p) for c, p in path]
        texts += [f"(({_span(e.pieces, f)}), true)" for e in effects]
        return " && ".join(texts) if texts else "true"

    # -- actions --------------------------------------------------------------------------------
    def action_block(self, machine: Machine, state: State, block: Stmt, scope: _Scope) -> None:
        include = self.include_of(block)
        for stmt in block.body:
            self.counts["statements"] += 1
            given, mapped = self.counts["arguments"], self.counts["mapped"]
            self.statement_in_action(machine, state, stmt, stmt is include, scope)
            if self.counts["arguments"] > given:
                self.counts["with_arguments"] += 1
                if self.counts["mapped"] - mapped == self.counts["arguments"] - given:
                    self.counts["all_mapped"] += 1

    def statement_in_action(self, machine: Machine, state: State, stmt: Stmt, include: bool,
                            scope: _Scope) -> None:
        f = scope.option.file
        if stmt.kind == "simple" and include:
            self.include(machine, state, stmt, scope)
            self.counts["actions"] += 1
        elif stmt.kind == "simple" and _call_name(stmt) == "select_option":
            self.raw_statement(machine, state, stmt, f, "select_option")
        elif stmt.kind == "simple" and _call_name(stmt) is not None and \
                self.call(machine, state, stmt, scope):
            self.counts["actions"] += 1
        elif stmt.kind == "simple" and self.assignment(machine, state, stmt, scope):
            self.counts["actions"] += 1
        elif stmt.kind == "simple" and self.local(stmt, scope):
            self.counts["locals"] += 1  # read where an argument uses it
        else:
            construct = {"if": "conditional action (if in an action block)",
                         "block": "block in an action", "goto": "goto in an action",
                         "other": f"{stmt.name} loop in an action"}.get(
                             stmt.kind, "C++ statement in an action")
            self.raw_statement(machine, state, stmt, f, construct)

    def arguments(self, stmt: Stmt, callee: Option | None) -> list[tuple[str, list[Piece]]]:
        """(name, value pieces) per argument of ``Name({.a = x, ...})`` or
        ``Name(x, y)`` (positional: named after the callee's args)."""
        paren = stmt.pieces[1]
        inner = _inner(paren) if isinstance(paren, Tree) else []
        if len(inner) == 1 and _group(inner[0], "brace"):
            out: list[tuple[str, list[Piece]]] = []
            for part in _split(_inner(inner[0])):  # type: ignore[arg-type]
                if len(part) >= 3 and _is(part[0], ".") and _is(part[2], "="):
                    out.append((str(part[1]), part[3:]))
                else:
                    out.append(("", part))
            return out
        names = [d.name for d in callee.args] if callee is not None else []
        return [(names[k] if k < len(names) else "", part)
                for k, part in enumerate(_split(inner))]

    def call(self, machine: Machine, state: State, stmt: Stmt, scope: _Scope) -> bool:
        """An option or skill call -> an action with its arguments; False for a call of
        something not known as an option with positional arguments (a C++ function)."""
        f = scope.option.file
        name = _call_name(stmt) or ""
        callee = self.options.get(name)
        if callee is None and any(not arg for arg, _ in self.arguments(stmt, None)):
            return False
        action = Action(mangle(name))
        spelling, declared = self.actions.setdefault(action.id, (f"option {name}", {}))
        if callee is not None:
            for d in callee.args:
                ptype = _plain_type(d.type)
                if ptype is not None:
                    declared.setdefault(mangle(d.name), ptype + "=" + self.literal(
                        d.default, d.file or callee.file, ptype))
        for arg, value in self.arguments(stmt, callee):
            self.counts["arguments"] += 1
            text = _span(value or [], f)
            if not arg:
                self.count_raw("positional argument of an unknown option")
                self.raw_note(machine, state, f"{name}: argument {text}", stmt.line)
                self.report(warning, f"state {state.id}: argument {text} of {name} kept as raw "
                            "code (positional, the option's arguments are unknown)", f,
                            stmt.line, code="raw-code")
                continue
            decl = callee.decl(arg) if callee is not None else None
            ptype = _plain_type(decl.type) if decl is not None else None
            try:
                if decl is not None and ptype is None:
                    raise NotPortable("argument of a C++ class type")
                node = self.parse_expr(value or [], f)
                guess = ptype or self.guess(node, scope)
                expr = self.expr(node, scope, guess)
            except NotPortable as exc:
                self.count_raw(exc.construct)
                self.raw_note(machine, state, f"{name}: .{arg} = {text}", stmt.line)
                self.report(warning, f"state {state.id}: argument {arg} of {name} kept as raw "
                            f"CABSL code ({exc.construct}): {text}", f, stmt.line,
                            code="raw-code")
                continue
            pname = mangle(arg)
            declared.setdefault(pname, f"{guess}={_DEFAULTS[guess]}")
            action.params.append(Param(pname, expr))
            self.counts["mapped"] += 1
        state.actions.append(action)
        return True

    def include(self, machine: Machine, state: State, stmt: Stmt, scope: _Scope) -> None:
        f = scope.option.file
        name = _call_name(stmt) or ""
        callee = self.options[name]
        state.src = f"{mangle(name)}.fsc"
        for arg, value in self.arguments(stmt, callee):
            self.counts["arguments"] += 1
            text = _span(value or [], f)
            decl = callee.decl(arg)
            ptype = _plain_type(decl.type) if decl is not None else None
            literal = None
            if ptype is not None and value:
                try:
                    literal = _literal(self.parse_expr(value, f), self)
                except NotPortable:
                    literal = None
            if literal is None:
                self.count_raw("option argument not a literal")
                self.raw_note(machine, state, f"{name}: .{arg} = {text}", stmt.line)
                self.report(warning, f"state {state.id}: argument {arg} = {text} of option "
                            f"{name} kept as raw code (an include overrides constants with "
                            "literals only)", f, stmt.line, code="raw-code")
                continue
            if ptype == "float" and re.fullmatch(r"-?\d+", literal):
                literal += ".0"
            state.overrides.append(Param(mangle(arg), literal))
            self.counts["mapped"] += 1

    def assignment(self, machine: Machine, state: State, stmt: Stmt, scope: _Scope) -> bool:
        """``theMotionRequest.motion = EXPR;`` -> the action ``set_motionRequest_motion``
        with ``value``; False when the statement is no plain assignment to a member."""
        pieces = stmt.pieces
        eq = next((k for k, p in enumerate(pieces) if _is(p, "=")), None)
        if eq is None or eq == 0 or not all(isinstance(p, Token) and (
                p.type == "NAME" or str(p) == ".") for p in pieces[:eq]):
            return False
        target = "".join(str(p) for p in pieces[:eq])
        if "." not in target:
            return False
        f = scope.option.file
        head = re.sub(r"^the([A-Z])", lambda m: m.group(1).lower(), target)
        action = Action(mangle("set_" + head.replace(".", "_")))
        spelling, declared = self.actions.setdefault(action.id, (f"{target} = value", {}))
        self.counts["arguments"] += 1
        value = pieces[eq + 1:]
        try:
            node = self.parse_expr(value, f)
            ptype = self.guess(node, scope)
            action.params.append(Param("value", self.expr(node, scope, ptype)))
            declared.setdefault("value", f"{ptype}={_DEFAULTS[ptype]}")
            self.counts["mapped"] += 1
        except NotPortable as exc:
            self.count_raw(exc.construct)
            self.raw_note(machine, state, _span(pieces, f), stmt.line)
            self.report(warning, f"state {state.id}: {target} = {_span(value, f)} kept as raw "
                        f"CABSL code ({exc.construct}): the action {action.id} has no value", f,
                        stmt.line, code="raw-code")
        state.actions.append(action)
        return True

    def raw_statement(self, machine: Machine, state: State | None, stmt: Stmt, f: SourceFile,
                      construct: str, about: str | None = None) -> None:
        text = _span(stmt.pieces, f)
        if stmt.kind == "simple":
            text += ";"
        self.count_raw(construct)
        self.raw_note(machine, state, text, stmt.line, about)
        where = f"state {state.id}" if state is not None else f"option {machine.name}"
        self.report(warning, f"{where}: {construct} kept as raw CABSL code: {_brief(text)}", f,
                    stmt.line, code="raw-code")

    def raw_note(self, machine: Machine, state: State | None, text: str, line: int | None,
                 about: str | None = None) -> None:
        """Unmapped code goes into one note per state, per option (run in every state) or
        ``about`` another part (``common_transition``), each line with its source line."""
        if state is not None:
            keep_in_note(machine, state.id, "CABSL", text, line)
        else:  # the option's own notes: run in every state, or about a part of it
            keep_in_note(machine, machine.name + (f"_{about}" if about else ""), "CABSL",
                         text, line, title=about or "every state")

    # -- profile --------------------------------------------------------------------------------
    def profile(self) -> str:
        lines = [f"# Platform generated by fsc import from the CABSL behaviour {self.name}:",
                 "# the representations its options read (description: the C++ spelling),",
                 "# enum values as constants, the options and outputs it calls as actions.",
                 f"name = {toml_string(self.name)}",
                 f"description = {toml_string('Imported from CABSL: ' + self.name)}"]
        if self.period is not None:
            lines.append(f"period = {self.period!r}")
        lines += ["", "[robot]"]
        keys = set(self.fields)
        for key, (type_, spelling) in sorted(self.fields.items()):
            if any(k.startswith(key + ".") for k in keys):
                continue  # renamed to KEY.self by _self_fields
            lines.append(f'{key} = {{ type = "{type_}", description = {toml_string(spelling)} }}')
        lines += ["", "[constants]"]
        for scope, values in sorted(self.enums.items()):
            for index, value in enumerate(values):
                spelling = f"{scope}::{value}"
                lines.append(f'{mangle(spelling.replace("::", "_"))} = {{ type = "int", '
                             f'value = {index}, description = {toml_string(spelling)} }}')
        lines += ["", "[actions]"]
        for name, (spelling, params) in sorted(self.actions.items()):
            lines.append(f"[actions.{name}]")
            lines.append(f"description = {toml_string(spelling)}")
            for pname, spec in params.items():
                ptype, _, default = spec.partition("=")
                lines.append(f'params.{pname} = {{ type = "{ptype}", default = {default} }}')
        return "\n".join(lines) + "\n"

    def self_fields(self) -> dict[str, str]:
        """Field keys that are also groups (``a.b`` and ``a.b.c``): the value becomes
        ``a.b.self`` (a profile key is a value or a group, not both)."""
        keys = set(self.fields)
        renamed = {k: k + ".self" for k in keys if any(o.startswith(k + ".") for o in keys)}
        for old, new in renamed.items():
            self.fields[new] = self.fields.pop(old)
        return renamed


class _Walk:
    """The leaves of a transition block in source order: (path, target or None for a stop,
    side effects before the goto, line). A path is a list of (condition pieces, holds);
    ``leftovers`` are statements no goto follows (a FAIL, a log line)."""

    def __init__(self, importer: _Importer, scope: _Scope, here: str) -> None:
        self.importer = importer
        self.scope = scope
        self.here = here
        self.leaves: list[tuple[list[tuple[list[Piece], bool]], str | None, list[Stmt],
                                int | None]] = []
        self.leftovers: list[Stmt] = []

    def run(self, body: list[Stmt], path: list[tuple[list[Piece], bool]],
            before: list[Stmt]) -> bool:
        """Walk statements; True when every way through them ends in a goto. Transitions
        are tried in order, so a branch after one that always ends needs no negation."""
        mine: list[Stmt] = []
        for stmt in body:
            if stmt.kind == "goto":
                self.leaves.append((path, None if stmt.name == self.here else stmt.name,
                                    before + mine, stmt.line))
                return True
            if stmt.kind == "block":
                if self.run(stmt.body, path, before + mine):
                    return True
            elif stmt.kind == "if" and stmt.cond is not None:
                cond = stmt.cond
                then_ends = self.run([stmt.then] if stmt.then else [], path + [(cond, True)],
                                     before + mine)
                else_path = path if then_ends else path + [(cond, False)]
                else_ends = stmt.otherwise is not None and self.run(
                    [stmt.otherwise], else_path, before + mine)
                if then_ends and else_ends:
                    return True
                if else_ends:
                    path = path + [(cond, True)]  # only a fall-through of the then branch
            elif stmt.kind == "simple" and self.importer.local(stmt, self.scope):
                continue
            else:
                mine.append(stmt)
        self.leftovers += mine
        return False


# ---- helpers ----------------------------------------------------------------------------------

def _lambda_result(value: list[Piece]) -> list[Piece] | None:
    """The EXPR of ``[captures] () -> T { return EXPR; }`` (no parameters), else None."""
    if not value or not _group(value[0], "bracket") or not _group(value[-1], "brace"):
        return None
    middle = value[1:-1]
    if middle and _group(middle[0], "paren") and not _inner(middle[0]):  # type: ignore
        middle = middle[1:]
    if middle and _is(middle[0], "->"):  # a return type
        middle = [p for p in middle[1:] if not (isinstance(p, Token) and p.type in (
            "NAME", "SCOPE") or _is(p, "&", "*"))]
    if middle:
        return None
    inner = _inner(value[-1])  # type: ignore[arg-type]
    if len(inner) >= 3 and _is(inner[0], "return") and _is(inner[-1], ";") and \
            not any(_is(p, ";") for p in inner[1:-1]):
        return inner[1:-1]
    return None


def _call_name(stmt: Stmt) -> str | None:
    """``Name(...)`` as a whole statement: the called option or skill."""
    pieces = stmt.pieces
    if len(pieces) == 2 and isinstance(pieces[0], Token) and pieces[0].type == "NAME" and \
            _group(pieces[1], "paren") and str(pieces[0]) not in ("return", "FAIL", "ASSERT",
                                                                   "OUTPUT_TEXT", "ANNOTATION",
                                                                   "DEBUG_RESPONSE", "PLOT",
                                                                   "static_cast", "sizeof"):
        return str(pieces[0])
    return None


def _qualified(node: Piece) -> str:
    if isinstance(node, Token):
        return str(node)
    return "".join(str(t) for t in node.children)


def _names(node: Piece, name: str) -> bool:
    return isinstance(node, Tree) and node.data == "name" and _qualified(node.children[0]) == name


def _scoped(node: Piece) -> bool:
    return isinstance(node, Tree) and node.data == "name" and "::" in _qualified(node.children[0])


def _boolish(node: Piece) -> bool:
    if isinstance(node, Tree):
        if node.data in ("true", "false"):
            return True
        if node.data == "binary":
            return str(node.children[1]) in _BOOLEAN_OPS
        if node.data == "unary":
            return str(node.children[0]) == "!"
    return False


def _conjuncts(text: str) -> list[str]:
    """``a && (b || c) && d`` -> [a, (b || c), d]: split at the && outside parentheses
    (a text with a || outside parentheses stays whole: && binds tighter)."""
    parts, depth, start = [], 0, 0
    for k, ch in enumerate(text):
        depth += {"(": 1, ")": -1}.get(ch, 0)
        if depth == 0 and text.startswith(" || ", k):
            return [text]
        if depth == 0 and text.startswith(" && ", k):
            parts.append(text[start:k])
            start = k + 4
    parts.append(text[start:])
    return parts


def _binary(node: Piece, op: str) -> bool:
    return isinstance(node, Tree) and node.data == "binary" and str(node.children[1]) == op


def _balanced(text: str) -> bool:
    depth = 0
    for ch in text:
        depth += {"(": 1, ")": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


def _simple(node: Piece) -> bool:
    return isinstance(node, Tree) and node.data in ("name", "member", "call", "true", "false",
                                                     "unary")


def _plain_type(cpp: str) -> str | None:
    t = re.sub(r"\b(const|volatile)\b|[&]", "", cpp).strip()
    t = " ".join(t.split())
    if t in _BOOL_TYPES:
        return "bool"
    if t in _INT_TYPES:
        return "int"
    if t in _FLOAT_TYPES:
        return "float"
    if re.fullmatch(r"\w+(::\w+)*", t) and t.split("::")[-1][:1].isupper() and (
            "::" in t or t.endswith(("Type", "Precision", "Role", "Id", "Kind", "Mode"))):
        return "int"  # an enum (KickInfo::KickType, PreStepType)
    return None


def _number(text: str) -> str:
    m = re.fullmatch(r"(.*?)(?:_([A-Za-z]+))?", text)
    body, unit = (m.group(1), m.group(2)) if m else (text, None)
    body = body.replace("'", "")
    if body.lower().startswith("0x"):
        value: float = int(body.rstrip("uUlL"), 16)
        if unit is None:
            return str(int(value))
    else:
        digits = body.rstrip("fFuUlL")
        if unit is None:
            if re.fullmatch(r"\d+", digits):
                return digits
            return repr(float(digits))
        value = float(digits)
    if unit not in _UNITS:
        raise NotPortable("user-defined literal")
    return repr(float(value) * _UNITS[unit])


def _seconds(ms: str) -> str:
    return repr(float(ms) / 1000)


def _literal(node: Piece, importer: _Importer) -> str | None:
    if isinstance(node, Tree):
        if node.data == "number":
            try:
                return _number(str(node.children[0]))
            except NotPortable:
                return None
        if node.data in ("true", "false"):
            return node.data
        if node.data == "unary" and str(node.children[0]) == "-":
            inner = _literal(node.children[1], importer)
            return None if inner is None else "-" + inner
        if node.data == "name" and "::" in _qualified(node.children[0]):
            name = _qualified(node.children[0])
            importer.enum_constant(name)
            scope, _, value = name.rpartition("::")
            return str(importer.enums[scope].index(value))
    return None


def _why_not(text: str) -> str:
    if re.search(r"\b\w+\s*<[\w:\s,]+>\s*\(", text):
        return "template call"
    if re.search(r"(?<![=!<>])=(?!=)|\+\+|--|\+=|-=", text):
        return "assignment in an expression"
    if re.search(r"\b(static_cast|dynamic_cast|reinterpret_cast)\b", text):
        return "cast"
    return "C++ expression"


def _brief(text: str, limit: int = 120) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _finish(machine: Machine, fields: dict[str, tuple[str, str]],
            renamed: dict[str, str]) -> None:
    """Spell the field reads (placeholders while the types were still being learnt)."""
    def read(m: re.Match) -> str:
        key = renamed.get(m.group(2), m.group(2))
        if m.group(1) == "b" and fields.get(key, ("bool",))[0] != "bool":
            return f"(robot.{key} != 0)"
        return "robot." + key

    def fix(text: str) -> str:
        return _PLACEHOLDER.sub(read, text)

    for state in machine.all_states():
        for t in state.transitions:
            if t.lang is None:
                t.cond = fix(t.cond)
        for a in state.actions:
            for p in a.params:
                p.expr = fix(p.expr)


_PLACEHOLDER = re.compile("\0([bn])([^\0]*)\0")


def import_cabsl(source: str | Path, name: str | None = None, *,
                 period: float | None = None) -> CabslImport:
    """Import a CABSL option file or a folder of them (a behaviour's Options tree: every C++
    file under it that holds an ``option``). Declarations found there (``option(Name,
    args(...));`` in headers) give the arguments' defaults.

    ``period``: the robot's cycle in seconds, written into the profile (default: the
    profile default)."""
    source = Path(source)
    files = [parse_file(p) for p in collect_files(source)]
    behaviour = mangle(name or (source.name if source.is_dir() else source.stem))
    importer = _Importer(files, behaviour, period)
    designs: dict[str, Machine] = {}
    for option in importer.options.values():
        if option.body is None:
            continue
        if not importer.has_states(option.name):
            importer.report(note, f"option {option.name} has no states: it is the action "
                            f"{mangle(option.name)} for the options that call it, no design",
                            option.file, option.line)
            continue
        try:
            designs[mangle(option.name)] = importer.machine(option)
        except TooDeep as exc:
            importer.report(error, f"option {option.name}: {exc.message}: not imported",
                            option.file, exc.line or option.line)
    renamed = importer.self_fields()
    for machine in designs.values():
        _finish(machine, importer.fields, renamed)
    if not designs:
        importer.diagnostics.append(error(f"{source}: no CABSL option with states found",
                                          file=str(source), code="cabsl-import"))
    c = importer.counts
    return CabslImport(designs, behaviour, importer.profile(), importer.diagnostics,
                       c["portable"], c["transitions"], c["mapped"], c["arguments"],
                       importer.raw, c["actions"], c["statements"], c["with_arguments"],
                       c["all_mapped"], c["locals"])
