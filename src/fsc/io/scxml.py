"""Standard W3C SCXML 1.0 out and in (docs/scxml.md has the mapping and its caveat).

Export (:func:`export_scxml`) writes a document that any SCXML processor with the ECMAScript
data model runs with SPEC section 2's step semantics, under one fixed host contract: before each
planner step the host assigns the data model variable ``robot`` and raises the external event
``fsc.step``. Each leaf state's first transition (``fsc:role="actions"``) is taken on that
event in whatever configuration is active: it sends the actions of the whole active chain,
outermost first, as ``fsc.action.ID`` events to the host, then raises the internal event
``fsc.step.select``. The design's transitions, all on event ``fsc.step`` (which matches
``fsc.step.select`` by SCXML's prefix rule), are selected on that internal event, in SCXML's
document order with descendants first, which is SPEC section 2's priority. A transition taken
sends ``fsc.transition.ID`` so the host can write SPEC section 7's trace. Constants are
``<data>``; layout is kept twice, in our own namespace (``fsc:x``...) for a lossless round trip
and in Qt Creator's ``qt:editorinfo`` so that its editor shows the same diagram.

SPEC section 8 adds one thing to the contract: the host also assigns ``fsc_now``, the step's
time. Action arguments are ``<param>``s of the action's ``<send>``; ``state.time`` and
``state.steps`` read per-state clock variables (:class:`_Clock`) that only designs using them
get; includes are exported flattened with full ids; in decide-act order the actions run on an
internal event ``fsc.step.act`` raised after the transition (or none) was taken.

Import (:func:`import_scxml`) reads our own export back into an equal machine, and general
SCXML by taking what maps onto an FSC (states, nesting, initial states, transitions with their
conditions, constants with literal values, layout) and reporting everything else as a
diagnostic with its line. Only a file that cannot be read as SCXML at all raises
:class:`~fsc.errors.DesignLoadError`.
"""

from __future__ import annotations

import codecs
import math
import os
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from fsc.conditions.analysis import analyse_condition, analyse_expression
from fsc.conditions.context import CLOCK_NAMES, ConditionContext
from fsc.conditions.errors import ConditionError
from fsc.conditions.nodes import Name, walk
from fsc.conditions.parser import parse_condition
from fsc.conditions.translate import to_ecmascript
from fsc.diagnostics import Diagnostic, error, note, warning
from fsc.ends import ecmascript_names, ends_below, uses_ends
from fsc.errors import DesignLoadError, FscError, ModelError
from fsc.includes import resolve_includes
from fsc.io.fsc_format import FSC_NS, LoadResult, format_number
from fsc.io.xmlsafe import ParsedXml, parse_xml
from fsc.layout import apply_layout, auto_layout, design_boxes
from fsc.model import (
    DECIDE_ACT,
    ENDS,
    Action,
    Constant,
    Machine,
    Param,
    Source,
    State,
    Transition,
    is_identifier,
    parse_literal,
)
from fsc.platform.profile import DEFAULT_PERIOD

SCXML_NS = "http://www.w3.org/2005/07/scxml"
# FSC_NS, our attribute namespace: what standard SCXML has no place for (ids, positions,
# roles)
QT_NS = "http://www.qt.io/2015/02/scxml-ext"
"""Qt Creator's namespace (``qt:editorinfo``)."""

STEP_EVENT = "fsc.step"
SELECT_EVENT = "fsc.step.select"
ACT_EVENT = "fsc.step.act"
"""decide-act order: raised after the transition (or none) was taken; the actions run on it."""
ACTION_EVENT = "fsc.action."
TRANSITION_EVENT = "fsc.transition."
ROBOT = "robot"
ACTIONS_COND = f"_event.name == '{STEP_EVENT}'"
"""Guard of the actions transition: only the host's event, not our internal one."""
RAW_LANGS = ("ecmascript", "js", "javascript")
NOW = "fsc_now"
"""The step's time in seconds, assigned by the host before each step (SPEC section 8.1)."""
STEP_COUNTER = "fsc_k"
CLOCK_PREFIX = "fsc_"
"""The export's own data model variables start so; a design constant may not."""

"""Raw conditions in these languages are passed to the SCXML ``cond`` verbatim."""

# Names the ECMAScript data model or the language itself already uses: a constant with one of
# these ids would break the document.
_JS_RESERVED = frozenset("""
break case catch class const continue debugger default delete do else enum export extends
false finally for function if import in instanceof new null return super switch this throw
true try typeof var void while with yield let static implements interface package private
protected public await arguments eval undefined NaN Infinity Math In robot
""".split())


class ScxmlExportError(FscError):
    """A design that cannot be exported to SCXML (raw C++ conditions, unknown functions)."""


# ---- export ---------------------------------------------------------------------------------


_NMTOKEN = re.compile(r"[\w.:-]+")
"""What may stand in SCXML's ``name`` (an xsd:NMTOKEN; Unicode letters and digits included)."""


def _q(ns: str, name: str) -> str:
    return f"{{{ns}}}{name}"


def _num(value: float) -> str:
    return format_number(value)


def export_scxml(machine: Machine, profile=None, *,
                 design_path: str | os.PathLike[str] | None = None) -> bytes:
    """The W3C SCXML document of ``machine`` (deterministic bytes).

    ``profile`` supplies platform constants (written as ``<data>`` after the design's own),
    the functions' ECMAScript spellings, the period and the actions' parameters.
    ``design_path`` is the design's file: states that reuse a design (``src=``) are read
    relative to it and exported flattened, with full ids. Raises :class:`ScxmlExportError`
    listing every condition that cannot run in ECMAScript.
    """
    resolution = resolve_includes(machine, design_path, profile=profile)
    problems: list[str] = [f"{_where(d)}{d.message}" for d in resolution.diagnostics
                           if d.is_error]
    flat = resolution.machine
    included = {s.id: s for s in machine.includes()}
    context = ConditionContext.for_design(flat, profile)
    root = etree.Element(_q(SCXML_NS, "scxml"),
                         nsmap={None: SCXML_NS, "fsc": FSC_NS, "qt": QT_NS})
    root.set("version", "1.0")
    root.set("datamodel", "ecmascript")
    if machine.name:
        if _NMTOKEN.fullmatch(machine.name):
            root.set("name", machine.name)
        else:
            # SCXML's name is an xsd:NMTOKEN (Qt SCXML refuses a document with another): a
            # name with spaces or symbols goes, whole, into our own attribute
            root.set(_q(FSC_NS, "name"), machine.name)
    if machine.initial is not None:
        root.set("initial", machine.initial)
    if machine.platform is not None:
        root.set(_q(FSC_NS, "platform"), machine.platform)
    if machine.order is not None:
        root.set(_q(FSC_NS, "order"), machine.order)
    decide_act = flat.step_order == DECIDE_ACT

    datamodel = etree.SubElement(root, _q(SCXML_NS, "datamodel"))
    robot = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=ROBOT, expr="({})")
    robot.set(_q(FSC_NS, "role"), "robot")
    design_ids = set()
    for constant in machine.constants:
        if constant.id in _JS_RESERVED or constant.id.startswith(("_", CLOCK_PREFIX)):
            problems.append(f"constant {constant.id!r}: the name is reserved in SCXML's "
                            "ECMAScript data model; rename it")
        if constant.id in design_ids:
            problems.append(f"constant {constant.id!r} is defined twice")
        design_ids.add(constant.id)
        expr = _js_literal(constant.expr)
        data = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=constant.id, expr=expr)
        if expr != constant.expr:
            data.set(_q(FSC_NS, "expr"), constant.expr)  # as written, for the import
    if profile is not None:
        for decl in profile.constants.values():
            if decl.name in design_ids:
                continue  # the design's constant overrides the platform's
            data = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=decl.name,
                                    expr=_literal(decl.value))
            data.set(_q(FSC_NS, "role"), "platform")

    # SCXML gives states and <data> one xs:ID space: a state named like a constant (or like
    # the robot variable) would make a document that is not valid SCXML
    state_ids = flat.state_ids()
    for data_id in sorted(state_ids & {str(d.get("id")) for d in datamodel}):
        problems.append(f"state {data_id!r} has the id of a data model variable (a constant or "
                        "'robot'); SCXML gives states and data one id space: rename one")

    clock = _Clock.of(flat, context)
    if clock.used:
        root.set(_q(FSC_NS, "period"), _num(_period(profile)))
        clock.declare(datamodel, decide_act)
    boxes = design_boxes(flat)
    parents = {c.id: s for s in flat.all_states() for c in s.children}

    def descends(state_id: str | None, ancestor: State) -> bool:
        while state_id is not None and state_id in parents:
            state_id = parents[state_id].id
            if state_id == ancestor.id:
                return True
        return False

    def sends(parent: etree._Element, chain: list[State]) -> None:
        for owner in chain:
            for a in owner.actions:
                send = etree.SubElement(parent, _q(SCXML_NS, "send"),
                                        event=ACTION_EVENT + a.id)
                send.set(_q(FSC_NS, "state"), owner.id)
                _action_params(send, owner, a, profile, context, clock, problems)

    def state(parent: etree._Element, s: State, chain: list[State],
              origin: tuple[float, float]) -> None:
        e = etree.SubElement(parent, _q(SCXML_NS, "state"), id=s.id)
        if s.initial is not None:
            e.set("initial", s.initial)
        include = included.get(s.id)
        written = include or s  # an include's size as its own file gives it, if at all
        e.set(_q(FSC_NS, "x"), _num(s.x))
        e.set(_q(FSC_NS, "y"), _num(s.y))
        if s.end is not None:  # for the import: state.done reads it through In() here
            e.set(_q(FSC_NS, "end"), s.end)
        if written.w is not None:
            e.set(_q(FSC_NS, "w"), _num(written.w))
        if written.h is not None:
            e.set(_q(FSC_NS, "h"), _num(written.h))
        if include is not None:
            # the import takes the state back as the include it is, not its flattened contents
            e.set(_q(FSC_NS, "src"), str(include.src))
        box = boxes[s.id]
        # Qt Creator: item position relative to the parent item, then the box around it.
        info = etree.SubElement(e, _q(QT_NS, "editorinfo"))
        info.set("geometry", ";".join(_num(round(v, 2)) for v in (
            box.x - origin[0], box.y - origin[1], -box.w / 2, -box.h / 2, box.w, box.h)))
        info.set("scenegeometry", ";".join(_num(round(v, 2)) for v in (
            box.x, box.y, box.x - box.w / 2, box.y - box.h / 2, box.w, box.h)))
        if include is not None:
            for p in include.overrides:
                etree.SubElement(e, _q(FSC_NS, "override"), name=p.name, expr=p.expr)
        clock.on_entry(e, s, decide_act)
        chain = chain + [s]
        if not s.children:
            if decide_act:
                select = etree.SubElement(e, _q(SCXML_NS, "transition"), event=STEP_EVENT,
                                          cond=ACTIONS_COND)
                select.set(_q(FSC_NS, "role"), "select")
                clock.start_step(select, chain, decide_act)
                etree.SubElement(select, _q(SCXML_NS, "raise"), event=SELECT_EVENT)
                actions = etree.SubElement(e, _q(SCXML_NS, "transition"), event=ACT_EVENT)
                actions.set(_q(FSC_NS, "role"), "actions")
                clock.mark_entries(actions, chain)
                sends(actions, chain)
                clock.end_step(actions)
            else:
                actions = etree.SubElement(e, _q(SCXML_NS, "transition"), event=STEP_EVENT,
                                           cond=ACTIONS_COND)
                actions.set(_q(FSC_NS, "role"), "actions")
                clock.start_step(actions, chain, decide_act)
                sends(actions, chain)
                etree.SubElement(actions, _q(SCXML_NS, "raise"), event=SELECT_EVENT)
        for t in s.transitions:
            te = etree.SubElement(e, _q(SCXML_NS, "transition"), event=STEP_EVENT)
            cond = _transition_cond(s, t, context, clock, problems)
            if cond:
                te.set("cond", cond)
            if t.target is not None:
                te.set("target", t.target)
                if descends(t.target, s):
                    # SPEC section 2 keeps the source when its descendant is the target;
                    # SCXML's default (external) transition would exit and re-enter it
                    te.set("type", "internal")
            te.set(_q(FSC_NS, "id"), t.id)
            if t.cond and t.cond != cond:
                te.set(_q(FSC_NS, "cond"), t.cond)
            if t.lang is not None:
                te.set(_q(FSC_NS, "lang"), t.lang)
            etree.SubElement(te, _q(SCXML_NS, "send"), event=TRANSITION_EVENT + t.id)
            if decide_act:
                etree.SubElement(te, _q(SCXML_NS, "raise"), event=ACT_EVENT)
        if decide_act and len(chain) == 1:
            # no transition of the chain was taken: the actions run all the same
            idle = etree.SubElement(e, _q(SCXML_NS, "transition"), event=SELECT_EVENT)
            idle.set(_q(FSC_NS, "role"), "idle")
            etree.SubElement(idle, _q(SCXML_NS, "raise"), event=ACT_EVENT)
        for child in s.children:
            state(e, child, chain, (box.x, box.y))

    for s in flat.states:
        state(root, s, [], (0.0, 0.0))
    problems += _initial_problems(flat)
    if problems:
        raise ScxmlExportError("cannot export to SCXML:\n  " + "\n  ".join(problems))
    etree.indent(root, space="  ")
    return (b'<?xml version="1.0" encoding="UTF-8"?>\n'
            + etree.tostring(root, encoding="utf-8") + b"\n")


def _where(d: Diagnostic) -> str:
    return f"{d.file}:{d.line}:{d.column}: " if d.file and d.line else ""


def _period(profile) -> float:
    return profile.period if profile is not None else DEFAULT_PERIOD


def _reads_state(text: str, lang: str | None = None) -> set[str]:
    """Which of ``state.time`` / ``state.steps`` an expression reads (``time``, ``steps``)."""
    if lang is not None or not text:
        return set()
    try:
        expr = parse_condition(text)
    except ConditionError:
        return set()
    if expr is None:
        return set()
    return {n.parts[1] for n in walk(expr) if isinstance(n, Name) and len(n.parts) == 2
            and n.parts[0] == "state" and n.parts[1] in CLOCK_NAMES}


@dataclass
class _Clock:
    """SPEC section 8.1 in the data model, for the states whose conditions or parameters read
    ``state.time`` or ``state.steps``: each such state's entry step (``fsc_e_ID``, set by its
    ``<onentry>``) and, for ``state.time``, the time of that step (``fsc_t_ID``, set when that
    step begins: in act-decide order it is the step after the transition, whose time the host
    has not given yet). ``fsc_k`` counts the steps; the host gives ``fsc_now``. A design that
    reads neither gets none of this markup."""

    entry: dict[str, str] = field(default_factory=dict)
    """State id -> data id of its entry step."""
    since: dict[str, str] = field(default_factory=dict)
    """State id -> data id of its entry step's time (only states that read state.time)."""

    @classmethod
    def of(cls, machine: Machine, context: ConditionContext) -> _Clock:
        reads: dict[str, set[str]] = {}
        for s in machine.all_states():
            names: set[str] = set()
            for t in s.transitions:
                names |= _reads_state(t.cond, t.lang)
            for a in s.actions:
                for p in a.params:
                    names |= _reads_state(p.expr)
            if names:
                reads[s.id] = names
        clock = cls()
        taken: set[str] = set()
        for sid, names in reads.items():  # document order: deterministic names
            base = re.sub(r"[^A-Za-z0-9_]", "_", sid)
            name, n = base, 1
            while name in taken:
                n += 1
                name = f"{base}_{n}"
            taken.add(name)
            clock.entry[sid] = f"{CLOCK_PREFIX}e_{name}"
            if "time" in names:
                clock.since[sid] = f"{CLOCK_PREFIX}t_{name}"
        return clock

    @property
    def used(self) -> bool:
        return bool(self.entry)

    def names(self, state_id: str) -> dict[str, str]:
        """ECMAScript for ``state.time`` / ``state.steps`` of ``state_id``."""
        out = {"steps": f"{STEP_COUNTER} - {self.entry[state_id]}"} \
            if state_id in self.entry else {}
        if state_id in self.since:
            out["time"] = f"{NOW} - {self.since[state_id]}"
        return out

    def declare(self, datamodel: etree._Element, decide_act: bool) -> None:
        now = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=NOW, expr="0")
        now.set(_q(FSC_NS, "role"), "now")
        # act-decide counts each step at its start, decide-act at its end: either way the
        # counter is the step's number k while its conditions and parameters are evaluated
        counter = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=STEP_COUNTER,
                                   expr="0" if decide_act else "-1")
        counter.set(_q(FSC_NS, "role"), "step")
        for sid, data_id in self.entry.items():
            data = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=data_id, expr="0")
            data.set(_q(FSC_NS, "role"), "entry")
            data.set(_q(FSC_NS, "state"), sid)
            if sid in self.since:
                data = etree.SubElement(datamodel, _q(SCXML_NS, "data"), id=self.since[sid],
                                        expr="0")
                data.set(_q(FSC_NS, "role"), "since")
                data.set(_q(FSC_NS, "state"), sid)

    def on_entry(self, e: etree._Element, s: State, decide_act: bool) -> None:
        if s.id not in self.entry:
            return
        onentry = etree.SubElement(e, _q(SCXML_NS, "onentry"))
        onentry.set(_q(FSC_NS, "role"), "clock")
        # entered in step k: act-decide runs its actions from k + 1, decide-act at once
        etree.SubElement(onentry, _q(SCXML_NS, "assign"), location=self.entry[s.id],
                         expr=STEP_COUNTER if decide_act else f"{STEP_COUNTER} + 1")

    def start_step(self, parent: etree._Element, chain: list[State], decide_act: bool
                   ) -> None:
        if not self.used:
            return
        if not decide_act:
            etree.SubElement(parent, _q(SCXML_NS, "assign"), location=STEP_COUNTER,
                             expr=f"{STEP_COUNTER} + 1")
        self.mark_entries(parent, chain)

    def mark_entries(self, parent: etree._Element, chain: list[State]) -> None:
        """The states of ``chain`` whose entry step is this one learn its time."""
        for s in chain:
            if s.id in self.since:
                check = etree.SubElement(parent, _q(SCXML_NS, "if"),
                                         cond=f"{self.entry[s.id]} == {STEP_COUNTER}")
                etree.SubElement(check, _q(SCXML_NS, "assign"), location=self.since[s.id],
                                 expr=NOW)

    def end_step(self, parent: etree._Element) -> None:
        if self.used:
            etree.SubElement(parent, _q(SCXML_NS, "assign"), location=STEP_COUNTER,
                             expr=f"{STEP_COUNTER} + 1")


def _action_params(send: etree._Element, owner: State, action: Action, profile,
                   context: ConditionContext, clock: _Clock, problems: list[str]) -> None:
    """The action's arguments as ``<param>``s of its ``<send>``: what the design gives, then
    the profile's defaults (``fsc:default``), in the profile's declaration order (document
    order without a platform); ``fsc:type`` tells the host the type ECMAScript cannot."""
    where = f"action {action.id!r} of state {owner.id!r}"
    decl = profile.actions.get(action.id) if profile is not None else None
    declared = decl.params if decl is not None else {}
    given = {p.name: p for p in action.params}
    names = list(declared) + [p.name for p in action.params if p.name not in declared]
    # where the design lists its arguments in another order, the import needs it back
    position = {p.name: i for i, p in enumerate(action.params)}
    reordered = [n for n in names if n in given] != [p.name for p in action.params]
    for name in names:
        p = given.get(name)
        param_decl = declared.get(name)
        if p is None:
            if param_decl is None or param_decl.default is None:
                problems.append(f"{where}: parameter {name!r} has no value and no default")
                continue
            text, default = _literal(param_decl.default), True
        else:
            text, default = p.expr, False
        analysis = analyse_expression(text, context=context,
                                      expected=param_decl.type if param_decl else None)
        if analysis.expr is None or analysis.errors:
            message = analysis.errors[0].message if analysis.errors else "it does not parse"
            problems.append(f"{where}: parameter {name!r} = {text!r}: {message}")
            continue
        try:
            js = to_ecmascript(analysis.expr, context, state_names=clock.names(owner.id))
        except ConditionError as exc:
            problems.append(f"{where}: parameter {name!r}: {exc.message}")
            continue
        param = etree.SubElement(send, _q(SCXML_NS, "param"), name=name, expr=js)
        kind = param_decl.type if param_decl is not None else analysis.type
        if kind in ("bool", "int", "float"):
            param.set(_q(FSC_NS, "type"), kind)
        if default:
            param.set(_q(FSC_NS, "default"), "true")
            continue
        if text != js:
            param.set(_q(FSC_NS, "expr"), text)  # as written, for the import
        if reordered:
            param.set(_q(FSC_NS, "at"), str(position[name]))


def _literal(value: bool | int | float) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return format_number(value) if isinstance(value, float) else str(value)


def _js_literal(expr: str) -> str:
    """A design constant as ECMAScript reads it: the value the other back ends use, spelt
    plainly. Python's int() and float() (the design's reading) also take "007", "1_000" and
    non-ASCII digits, which ECMAScript reads as octal or refuses. A constant that is not a
    literal stays as written (the checker reports it)."""
    try:
        return _literal(parse_literal(expr))
    except ModelError:
        return expr


def _initial_problems(machine: Machine) -> list[str]:
    """SCXML lets ``initial`` name any descendant and enters it; SPEC section 2 (and the
    engine, which refuses such a design) allows only a top-level state for the machine and a
    child for a composite, so the document would run differently."""
    problems = []
    if machine.initial is not None and machine.initial not in {s.id for s in machine.states}:
        problems.append(f"the initial state {machine.initial!r} is not a top-level state")
    for s in machine.all_states():
        if s.children and s.initial is not None and \
                s.initial not in {c.id for c in s.children}:
            problems.append(f"state {s.id!r}: initial {s.initial!r} is not one of its child "
                            "states")
    return problems


def _transition_cond(source: State, t: Transition, context: ConditionContext,
                     clock: _Clock, problems: list[str]) -> str:
    where = f"transition {t.id!r} of state {source.id!r}"
    if t.lang is not None:
        if t.lang.lower() in RAW_LANGS:
            return t.cond
        problems.append(f"{where}: its condition is raw {t.lang} code, which no SCXML "
                        "processor runs; write it in the condition language")
        return ""
    analysis = analyse_condition(t.cond, context=context)
    if analysis.kind == "empty":
        return ""
    if analysis.expr is None or not analysis.ok:
        # What the checker calls an error in this context (unknown names and functions,
        # type errors) would not run in any SCXML processor either.
        message = analysis.errors[0].message if analysis.errors else "it does not parse"
        problems.append(f"{where}: condition {t.cond!r}: {message}")
        return ""
    names = clock.names(source.id)
    if uses_ends(analysis.expr):  # flattened: the first marked states below, by In()
        names.update(ecmascript_names(ends_below(source)))
    try:
        return to_ecmascript(analysis.expr, context, state_names=names)
    except ConditionError as exc:
        problems.append(f"{where}: {exc.message}")
        return ""


# ---- import ---------------------------------------------------------------------------------


def import_scxml(path: str | os.PathLike[str]) -> LoadResult:
    """Import an SCXML file; raises DesignLoadError only when it is not usable SCXML."""
    file = str(path)
    try:
        data = Path(path).read_bytes()
    except IsADirectoryError:
        raise DesignLoadError("cannot read: it is a folder, not an SCXML file",
                              file=file) from None
    except OSError as exc:
        raise DesignLoadError(f"cannot read: {exc.strerror or exc}", file=file) from None
    result = import_scxml_bytes(data, file=file)
    result.path = Path(path)
    return result


def import_scxml_bytes(data: bytes, file: str | None = None) -> LoadResult:
    """Import SCXML from bytes (``file`` names it in diagnostics)."""
    return _Importer(_parse(data, file), file).read()


_DECLARED_ENCODING = re.compile(rb"""^<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")


def _parse(data: bytes, file: str | None) -> ParsedXml:
    """The hardened parser of design files, also for SCXML in encodings other than UTF-8
    (the corpus has UTF-16, ISO-8859-1 and Windows-1252): re-encoded to UTF-8 first."""
    encoding = None
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        encoding = "utf-16"
    else:
        m = _DECLARED_ENCODING.match(data.lstrip())
        if m and m.group(1).decode().lower().replace("_", "-") not in ("utf-8", "utf8"):
            encoding = m.group(1).decode()
    if encoding is not None:
        try:
            text = data.decode(encoding)
        except (LookupError, UnicodeDecodeError) as exc:
            raise DesignLoadError(f"cannot decode the file as {encoding}: {exc}",
                                  file=file, line=1) from None
        text = re.sub(r"""^(\s*<\?xml[^>]*?encoding\s*=\s*["'])[^"']*""", r"\g<1>UTF-8",
                      text.lstrip("\ufeff"))
        data = text.encode("utf-8")
    return parse_xml(data, file)


def _local(element: etree._Element) -> tuple[str | None, str]:
    q = etree.QName(element)
    return q.namespace, q.localname


_EXECUTABLE = frozenset({"raise", "if", "elseif", "else", "foreach", "log", "assign",
                         "script", "send", "cancel"})


@dataclass
class _Pending:
    """A transition read before all state ids are known (targets are renamed afterwards)."""

    transition: Transition
    targets: list[str]
    element: etree._Element
    source_id: str


@dataclass
class _Importer:
    parsed: ParsedXml
    file: str | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    renamed: dict[str, str] = field(default_factory=dict)
    """SCXML id -> our id, for every state (most are unchanged)."""
    used: set[str] = field(default_factory=set)
    """Every state id given out so far."""
    history: dict[str, str] = field(default_factory=dict)
    """Id of a history pseudo-state -> our id of its parent state."""
    pending: list[_Pending] = field(default_factory=list)
    ours: bool = False
    """True when the file is our own export (it carries ``fsc:`` markup)."""
    positioned: dict[str, bool] = field(default_factory=dict)
    actions_of: dict[str, list[Action]] = field(default_factory=dict)
    chain_actions: dict[str, list[tuple[str, Action]]] = field(default_factory=dict)
    """Leaf (SCXML id) -> (owner state, action) of its actions transition, in order."""
    first_lister: dict[str, str] = field(default_factory=dict)
    extra_constants: list[Constant] = field(default_factory=list)
    """Constants from states' own <datamodel>."""

    # -- helpers --

    def source(self, element: etree._Element) -> Source:
        return self.parsed.source(element)

    def say(self, make, message: str, element: etree._Element, code: str,
            state: str | None = None, attribute: str | None = None) -> None:
        src = self.source(element)
        line, column = src.of(attribute) if attribute else (src.line, src.column)
        self.diagnostics.append(make(message, file=self.file, line=line, column=column,
                                     element=state, code=code))

    def unsupported(self, element: etree._Element, what: str, state: str | None,
                    consequence: str) -> None:
        self.say(warning, f"{what} has no FSC equivalent: {consequence}", element,
                 "scxml-unsupported", state)

    def new_id(self, wanted: str | None, element: etree._Element, kind: str) -> str:
        """A valid, unused id for a state read from SCXML (reporting any change)."""
        taken = self.used | set(self.history)
        base = wanted or ""
        if not is_identifier(base):
            base = re.sub(r"[^A-Za-z0-9_]", "_", base) or kind
            if base[0].isdigit():
                base = "_" + base
        new, n = base, 1
        while new in taken:
            n += 1
            new = f"{base}_{n}"
        self.used.add(new)
        if not wanted:
            self.say(note, f"{kind} without an id: named {new!r}", element, "scxml-id")
        elif new != wanted:
            self.say(warning, f"id {wanted!r} is not an identifier (letters, digits, '_') "
                     f"or is taken: imported as {new!r}", element, "scxml-id", new, "id")
        return new

    # -- reading --

    def read(self) -> LoadResult:
        root = self.parsed.root
        namespace, name = _local(root)
        src = self.source(root)
        if name != "scxml" or namespace not in (SCXML_NS, None):
            where = f" in namespace {namespace}" if namespace else ""
            raise DesignLoadError(
                f"not an SCXML document: the root element is <{name}>{where}, not <scxml> "
                f"in namespace {SCXML_NS}", file=self.file, line=src.line, column=src.column)
        self.diagnostics.extend(self.parsed.diagnostics)
        self.ours = any(k.startswith(f"{{{FSC_NS}}}") for e in root.iter()
                        if isinstance(e.tag, str) for k in e.attrib)
        machine = Machine(name=root.get(_q(FSC_NS, "name"), root.get("name", "")), source=src)
        machine.platform = root.get(_q(FSC_NS, "platform"))
        if self.ours:
            machine.order = root.get(_q(FSC_NS, "order"))
        datamodel = root.get("datamodel")
        if datamodel not in (None, "ecmascript", "null"):
            self.say(warning, f"datamodel {datamodel!r}: conditions are kept as written and "
                     "may not be ECMAScript or FSC conditions", root, "scxml-datamodel",
                     attribute="datamodel")
        for child in root:
            if not isinstance(child.tag, str):
                continue
            ns, local = _local(child)
            if ns == QT_NS and local == "editorinfo":
                continue
            if ns not in (SCXML_NS, None):
                self.say(note, f"element <{child.tag}> of another namespace ignored", child,
                         "scxml-foreign")
            elif local in ("state", "parallel", "final"):
                machine.states.append(self.state(child, None, (0.0, 0.0)))
            elif local == "datamodel":
                machine.constants.extend(self.datamodel(child))
            elif local == "script":
                self.unsupported(child, "<script>", None, "it is not imported")
            elif local == "transition":
                self.say(warning, "a <transition> directly in <scxml> is not SCXML "
                         "(transitions belong to states): ignored", child, "scxml-invalid")
            else:
                self.say(warning, f"unknown element <{local}> ignored", child,
                         "scxml-unknown")
        initial = root.get("initial")
        if initial:
            machine.initial = self.initial_ref(initial, root)
        self.resolve(machine)
        if not machine.states:
            self.say(warning, "the document has no states", root, "scxml-empty")
        for state in machine.all_states():
            state.actions = self.actions_of.get(state.id, [])
        missing = [i for i, placed in self.positioned.items() if not placed]
        if machine.states and missing:
            self.place(machine, missing)
            self.say(note, f"{len(missing)} state(s) without a position: laid out "
                     "automatically", root, "scxml-layout")
        return LoadResult(machine, self.diagnostics)

    def place(self, machine: Machine, missing: list[str]) -> None:
        """Positions for states the file does not place: the whole design is laid out when
        nothing is placed; otherwise the unplaced states get their auto-layout positions,
        moved to the right of what the file placed, so nothing placed moves."""
        boxes = auto_layout(machine)
        if len(missing) == len(self.positioned):
            apply_layout(machine, boxes)
            return
        by_id: dict[str, State] = {}
        for s in machine.all_states():
            by_id.setdefault(s.id, s)  # the first of an id, as machine.state(id) finds it
        placed = [s for s in machine.all_states() if self.positioned.get(s.id)]
        right = max(s.x + (s.w or 0) / 2 for s in placed) + 200
        left = min(boxes[i].x - boxes[i].w / 2 for i in missing)
        top = min(s.y for s in placed)
        first = min(boxes[i].y for i in missing)
        for i in missing:
            box = boxes[i]
            state = by_id[i]
            state.x, state.y = box.x - left + right, box.y - first + top
            if state.is_composite and state.w is None:
                state.w, state.h = box.w, box.h

    def initial_ref(self, value: str, element: etree._Element) -> str | None:
        ids = value.split()
        if len(ids) > 1:
            self.say(warning, f"initial {value!r} names several states (parallel entry): "
                     f"only {ids[0]!r} is kept", element, "scxml-unsupported",
                     attribute="initial")
        # States are renamed after reading; record the SCXML id and map it in resolve().
        return ids[0] if ids else None

    def state(self, element: etree._Element, parent_id: str | None,
              parent_pos: tuple[float, float]) -> State:
        _, kind = _local(element)
        sid = self.new_id(element.get("id") or None, element, "State")
        if element.get("id") and element.get("id") not in self.renamed:
            self.renamed[element.get("id")] = sid  # the first of duplicate ids is the target
        state = State(sid, source=self.source(element))
        if kind == "parallel":
            self.unsupported(element, f"parallel state {sid!r}", sid,
                             "imported as an ordinary composite state, whose regions no "
                             "longer run at the same time (only the first is entered)")
        elif kind == "final":
            self.unsupported(element, f"final state {sid!r}", sid,
                             "imported as an ordinary state; no done event is raised")
        pos = self.position(element, state, parent_pos)
        if self.ours and element.get(_q(FSC_NS, "end")) in ENDS:
            state.end = element.get(_q(FSC_NS, "end"))  # our export's target/aborted mark
        if self.ours and element.get(_q(FSC_NS, "src")) is not None:
            self.include(element, state)
            return state
        initial = element.get("initial")
        if initial:
            state.initial = self.initial_ref(initial, element)
        for child in element:
            if not isinstance(child.tag, str):
                continue
            ns, local = _local(child)
            if ns == QT_NS:
                continue  # layout: read by position()
            if self.ours and ns == SCXML_NS and local == "onentry" \
                    and child.get(_q(FSC_NS, "role")) == "clock":
                continue  # the export's time keeping (SPEC section 8.1)
            if ns not in (SCXML_NS, None):
                self.say(note, f"element <{child.tag}> of another namespace ignored", child,
                         "scxml-foreign", sid)
            elif local in ("state", "parallel", "final"):
                state.children.append(self.state(child, sid, pos))
            elif local == "transition":
                self.transition(child, state)
            elif local == "initial":
                self.initial_element(child, state)
            elif local == "history":
                hid = child.get("id") or f"\0{id(child)}"
                self.history[hid] = sid
                self.unsupported(child, f"history state {hid!r}", sid,
                                 "transitions to it enter its parent's initial state instead")
            elif local in ("onentry", "onexit"):
                for content in child:
                    if isinstance(content.tag, str):
                        self.unsupported(content, f"<{_local(content)[1]}> in <{local}>", sid,
                                         "executable content is not imported")
            elif local == "invoke":
                self.unsupported(child, "<invoke>", sid, "it is not imported")
            elif local == "datamodel":
                self.say(note, "a state's <datamodel> is imported as design constants",
                         child, "scxml-datamodel", sid)
                self.local_constants(child)
            elif local == "donedata":
                self.unsupported(child, "<donedata>", sid, "it is not imported")
            else:
                self.say(warning, f"unknown element <{local}> ignored", child,
                         "scxml-unknown", sid)
        return state

    def position(self, element: etree._Element, state: State,
                 parent_pos: tuple[float, float]) -> tuple[float, float]:
        """Read the layout: our own attributes first, then Qt Creator's; returns the Qt item
        position (children's geometry is relative to it)."""
        x, y = element.get(_q(FSC_NS, "x")), element.get(_q(FSC_NS, "y"))
        info = next((c for c in element if isinstance(c.tag, str)
                     and c.tag == _q(QT_NS, "editorinfo")), None)
        item_pos = parent_pos
        geometry = _numbers(info.get("geometry")) if info is not None else None
        if geometry is not None:
            item_pos = (parent_pos[0] + geometry[0], parent_pos[1] + geometry[1])
        try:
            if x is not None and y is not None:
                state.x, state.y = _finite(x), _finite(y)
                w, h = element.get(_q(FSC_NS, "w")), element.get(_q(FSC_NS, "h"))
                state.w = None if w is None else _finite(w)
                state.h = None if h is None else _finite(h)
                self.positioned[state.id] = True
                return item_pos
        except ValueError:
            self.say(warning, "fsc:x/fsc:y are not numbers: ignored", element, "scxml-layout",
                     state.id)
        if geometry is not None:
            _, _, rx, ry, w, h = geometry
            state.x, state.y = item_pos[0] + rx + w / 2, item_pos[1] + ry + h / 2
            if any(isinstance(c.tag, str) and _local(c)[1] in ("state", "parallel", "final")
                   for c in element):
                state.w, state.h = w, h
            self.positioned[state.id] = True
        else:
            if info is not None and info.get("geometry") is not None:
                self.say(warning, "qt:editorinfo geometry is not 'x;y;rx;ry;w;h': ignored",
                         info, "scxml-layout", state.id)
            self.positioned[state.id] = False
        return item_pos

    def include(self, element: etree._Element, state: State) -> None:
        """Our export of a state that reuses a design: its ``src``, overrides, own actions
        and transitions come back; its contents, which the export flattened in from the
        sub-design, do not (they are the other file's)."""
        state.src = element.get(_q(FSC_NS, "src"))
        inner = [c for c in element.iter(_q(SCXML_NS, "state")) if c is not element]
        for child in element:
            if not isinstance(child.tag, str):
                continue
            if child.tag == _q(FSC_NS, "override"):
                state.overrides.append(Param(child.get("name") or "", child.get("expr") or "",
                                             source=self.source(child)))
            elif child.tag == _q(SCXML_NS, "transition") \
                    and child.get(_q(FSC_NS, "role")) is None:
                self.transition(child, state)
        # the including state's own actions (and its ancestors') are sent by every leaf
        # inside it: the first leaf tells them
        leaves = [c for c in inner if not any(isinstance(g.tag, str) and g.tag == c.tag
                                              for g in c)]
        prefix = f"{element.get('id')}."
        for leaf in leaves[:1]:
            for t in leaf.iterchildren(_q(SCXML_NS, "transition")):
                if t.get(_q(FSC_NS, "role")) == "actions":
                    self.actions_transition(t, state, skip=prefix)

    def initial_element(self, element: etree._Element, state: State) -> None:
        transition = next((c for c in element if isinstance(c.tag, str)
                           and _local(c)[1] == "transition"), None)
        if transition is None or not transition.get("target"):
            self.say(warning, "<initial> without a transition target ignored", element,
                     "scxml-initial", state.id)
            return
        state.initial = self.initial_ref(transition.get("target"), transition)
        for content in transition:
            if isinstance(content.tag, str) and _local(content)[0] != QT_NS:
                self.unsupported(content, f"<{_local(content)[1]}> in the initial transition",
                                 state.id, "executable content is not imported")

    def transition(self, element: etree._Element, state: State) -> None:
        role = element.get(_q(FSC_NS, "role")) if self.ours else None
        if role == "actions":
            self.actions_transition(element, state)
            return
        if role in ("select", "idle"):
            return  # the export's phases of a decide-act step (SPEC section 8.4)
        event = element.get("event")
        tid = element.get(_q(FSC_NS, "id"))
        if tid is None or not is_identifier(tid):
            tid = None
        cond = element.get(_q(FSC_NS, "cond"), element.get("cond", ""))
        lang = element.get(_q(FSC_NS, "lang"))
        t = Transition(tid or "", cond=cond, lang=lang, source=self.source(element))
        if event is not None and event.strip() not in ("", STEP_EVENT):
            self.unsupported(element, f"event trigger {event!r}", state.id,
                             "the transition is imported without it and is taken whenever "
                             "its condition holds")
        if element.get("type") not in (None, "external", "internal"):
            self.say(warning, f"transition type {element.get('type')!r} ignored", element,
                     "scxml-unknown", state.id, "type")
        for content in element:
            if not isinstance(content.tag, str):
                continue
            ns, local = _local(content)
            if ns == QT_NS:
                continue
            if (self.ours and local == "send"
                    and (content.get("event") or "").startswith(TRANSITION_EVENT)):
                continue  # our own report of the taken transition
            if self.ours and local == "raise" and content.get("event") == ACT_EVENT:
                continue  # decide-act: the actions run after the transition
            self.unsupported(content, f"<{local}> in a transition", state.id,
                             "executable content is not imported")
        targets = (element.get("target") or "").split()
        if len(targets) > 1:
            self.say(warning, f"target {element.get('target')!r} names several states "
                     f"(parallel entry): only {targets[0]!r} is kept", element,
                     "scxml-unsupported", state.id, "target")
        self.pending.append(_Pending(t, targets[:1], element, state.id))
        state.transitions.append(t)

    def actions_transition(self, element: etree._Element, state: State,
                           skip: str | None = None) -> None:
        """Our export's per-leaf transition: its sends are the actions of the leaf's chain,
        their ``<param>``s the actions' arguments (without the profile's defaults, which the
        export fills in). ``skip``: owners with this prefix (an include's own states)."""
        for send in element:
            if not isinstance(send.tag, str) or _local(send)[1] != "send":
                continue
            event = send.get("event") or ""
            owner = send.get(_q(FSC_NS, "state"))
            if not event.startswith(ACTION_EVENT) or owner is None:
                continue
            if skip is not None and owner.startswith(skip):
                continue
            action = Action(event[len(ACTION_EVENT):], source=self.source(send))
            placed: list[tuple[int, Param]] = []
            for param in send.iterchildren(_q(SCXML_NS, "param")):
                if param.get(_q(FSC_NS, "default")) == "true":
                    continue
                at = param.get(_q(FSC_NS, "at"), "")
                placed.append((int(at) if at.isdigit() else len(placed), Param(
                    param.get("name") or "",
                    param.get(_q(FSC_NS, "expr"), param.get("expr") or ""),
                    source=self.source(param))))
            # the export writes the profile's order; fsc:at is the design's
            action.params = [p for _, p in sorted(placed, key=lambda pair: pair[0])]
            self.chain_actions.setdefault(state.id, []).append((owner, action))

    def datamodel(self, element: etree._Element) -> list[Constant]:
        constants = []
        for data in element:
            if not isinstance(data.tag, str):
                continue
            if _local(data)[1] != "data":
                self.say(warning, f"unknown element <{_local(data)[1]}> in <datamodel> ignored",
                         data, "scxml-unknown")
                continue
            role = data.get(_q(FSC_NS, "role"))
            if role in ("robot", "platform", "now", "step", "entry", "since"):
                continue  # written by our export for the host; not part of the design
            constant = self.constant(data)
            if constant is not None:
                constants.append(constant)
        return constants

    def local_constants(self, element: etree._Element) -> None:
        self.extra_constants.extend(self.datamodel(element))

    def constant(self, data: etree._Element) -> Constant | None:
        did = data.get("id") or ""
        expr = data.get(_q(FSC_NS, "expr"), data.get("expr"))  # ours: as the design wrote it
        if data.get("src") is not None or len([c for c in data if isinstance(c.tag, str)]) \
                or (data.text or "").strip():
            self.unsupported(data, f"data {did!r} with src or content", None,
                             "only data with a literal expr become constants")
            return None
        if expr is None:
            self.unsupported(data, f"data {did!r} without a value", None,
                             "it is not imported (a constant needs a literal expr)")
            return None
        if not is_identifier(did):
            self.say(warning, f"data id {did!r} is not an identifier: not imported", data,
                     "scxml-id", attribute="id")
            return None
        text = expr.strip()
        if text.startswith(("'", '"')) or not _is_literal(text):
            self.unsupported(data, f"data {did!r} = {expr!r}", None,
                             "only numbers and true/false become constants")
            return None
        return Constant(did, text, source=self.source(data))

    def resolve(self, machine: Machine) -> None:
        """Rename targets and initial references now that every state id is known; name the
        transitions that have no id of ours; hand the actions to their states."""
        for p in self.pending:
            if p.targets:
                target = p.targets[0]
                if target in self.history:
                    p.transition.target = self.history[target]
                elif target in self.renamed:
                    p.transition.target = self.renamed[target]
                else:
                    p.transition.target = target
                    self.say(error, f"target {target!r} is not a state of this document",
                             p.element, "scxml-target", p.source_id, "target")
        if machine.initial is not None:
            machine.initial = self.renamed.get(machine.initial, machine.initial)
        for state in machine.all_states():
            if state.initial is not None:
                state.initial = self.renamed.get(state.initial, state.initial)
        uses = Counter(p.transition.id for p in self.pending if p.transition.id)
        taken = set(uses)
        counters: dict[str, int] = {}
        for p in self.pending:
            if p.transition.id and uses[p.transition.id] == 1:
                continue
            n = counters.get(p.source_id, 0)
            while True:
                n += 1
                candidate = f"{p.source_id}_T{n}"
                if candidate not in taken and candidate not in self.used:
                    break
            counters[p.source_id] = n
            p.transition.id = candidate
            taken.add(candidate)
        machine.constants.extend(self.extra_constants)
        if not self.ours:
            # A condition of another SCXML document is ECMAScript over its own data model
            # (In(), _event, variables): unless it is a valid FSC condition over the imported
            # constants and robot fields, keep it as raw ECMAScript.
            context = ConditionContext.for_design(machine, None)
            for p in self.pending:
                t = p.transition
                if not t.cond or t.lang is not None:
                    continue
                analysis = analyse_condition(t.cond, context=context)
                if analysis.ok:
                    continue
                t.lang = "ecmascript"
                why = analysis.errors[0].message
                self.say(warning, f"condition {t.cond!r} is not an FSC condition ({why}): "
                         "kept as raw ECMAScript (lang=\"ecmascript\"), which only the SCXML "
                         "export runs", p.element, "scxml-condition", p.source_id, "cond")
        for leaf, pairs in self.chain_actions.items():
            for owner, action in pairs:
                owner_id = self.renamed.get(owner, owner)
                # Each leaf lists its whole chain: take a state's actions from the first leaf.
                if owner_id not in self.first_lister:
                    self.first_lister[owner_id] = leaf
                if self.first_lister[owner_id] == leaf:
                    self.actions_of.setdefault(owner_id, []).append(action)


def _numbers(text: str | None) -> tuple[float, ...] | None:
    if not text:
        return None
    try:
        values = tuple(float(v) for v in text.split(";"))
    except ValueError:
        return None
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        return None
    return values


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def _is_literal(text: str) -> bool:
    from fsc.model import parse_literal

    try:
        parse_literal(text)
    except ModelError:
        return False
    return True
