"""The native ``.fsc`` format (SPEC section 3): the paper's SCXML dialect, read and written.

Reading is tolerant where the design is concerned and strict where the file is concerned:
a file that cannot be used at all (unreadable, not UTF-8, not XML, wrong root, DOCTYPE)
raises :class:`~fsc.errors.DesignLoadError` with its position; anything else loads into the
model, errors included, with reader diagnostics for what was repaired or ignored. The design
rules themselves are the checker's (:mod:`fsc.checker`).

Writing is deterministic and git-friendly: one element per line, two-space indent, a fixed
attribute order, integral coordinates without ``.0``. Inside a state the order is
constant overrides (``<param>`` of an including state), transitions, actions (each with its
``<param>`` arguments), child states (Figure 3 puts transitions first). Section 8 of the
SPEC (``order``, ``src``, ``<param>``) is written only when the design uses it, so a file
without it reads and writes back byte for byte as before.

What only the designer needs (a state's colour, a composite drawn collapsed, notes on the
canvas) is written in FSC's own namespace (:data:`FSC_NS`, prefix ``fsc``), declared only
when a design has any: SCXML tools ignore foreign namespaces, and the engine, the checker
and the code generators never look at it (see ``docs/file-format.md``). The one behaviour
attribute there is ``fsc:end`` (a state marked as a target or aborted end of its design,
:mod:`fsc.ends`), which SCXML has no word for.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from fsc.diagnostics import Diagnostic, error, warning
from fsc.errors import DesignLoadError, ModelError
from fsc.io.atomic import atomic_write
from fsc.io.xmlsafe import ParsedXml, gc_paused, parse_xml, read_bytes
from fsc.model import (
    ENDS,
    NOTE_MIN,
    Action,
    Constant,
    Machine,
    Note,
    Param,
    Source,
    State,
    Transition,
    normal_color,
    require_shallow,
)

SCXML_NS = "http://www.w3.org/2005/07/scxml"
FSC_NS = "https://fsc-designer.org/ns/scxml/1"
"""FSC's own namespace (the SCXML export's too): designer view data in a ``.fsc``."""
XML_DECLARATION = b'<?xml version="1.0" encoding="UTF-8"?>\n'

# Standard SCXML elements the dialect leaves out (named in the warning when found).
SCXML_ONLY = frozenset({
    "final", "parallel", "history", "initial", "onentry", "onexit", "invoke", "finalize",
    "donedata", "content", "param", "script", "assign", "log", "raise", "send", "cancel", "if",
    "elseif", "else", "foreach",
})

# Attributes each element may carry, in the order the writer emits them.
ROOT_ATTRIBUTES = ("version", "initial", "name", "platform", "order")
COLOR_ATTRIBUTE = f"{{{FSC_NS}}}color"
COLLAPSED_ATTRIBUTE = f"{{{FSC_NS}}}collapsed"
END_ATTRIBUTE = f"{{{FSC_NS}}}end"
NOTE_TAG = f"{{{FSC_NS}}}note"
STATE_ATTRIBUTES = ("id", "x", "y", "w", "h", "initial", "src", END_ATTRIBUTE,
                    COLOR_ATTRIBUTE, COLLAPSED_ATTRIBUTE)
NOTE_ATTRIBUTES = ("id", "x", "y", "w", "h")
PARAM_ATTRIBUTES = ("name", "expr")
TRANSITION_ATTRIBUTES = ("id", "event", "cond", "target", "lang")


@dataclass
class LoadResult:
    """What a reader gives back: the model, what it had to say about the file, where from."""

    machine: Machine
    diagnostics: list[Diagnostic] = field(default_factory=list)
    path: Path | None = None


# ---- reading ---------------------------------------------------------------------------------


def read_fsc(path: str | os.PathLike[str]) -> LoadResult:
    """Read a ``.fsc`` file; raises DesignLoadError when it cannot be used at all."""
    result = read_fsc_bytes(read_bytes(path), file=str(path))
    result.path = Path(path)
    return result


def read_fsc_bytes(data: bytes, file: str | None = None) -> LoadResult:
    """Read a design from the bytes of a ``.fsc`` file (``file`` names it in diagnostics)."""
    with gc_paused():
        parsed = parse_xml(data, file)
        return _Reader(parsed, file).read()


def _local(element: etree._Element) -> tuple[str | None, str]:
    q = etree.QName(element)
    return q.namespace, q.localname


class _Reader:
    def __init__(self, parsed: ParsedXml, file: str | None) -> None:
        self.parsed = parsed
        self.file = file
        self.diagnostics: list[Diagnostic] = list(parsed.diagnostics)

    def where(self, source: Source, attribute: str | None = None) -> dict:
        line, column = source.of(attribute) if attribute else (source.line, source.column)
        return {"file": self.file, "line": line, "column": column}

    def read(self) -> LoadResult:
        root = self.parsed.root
        source = self.parsed.source(root)
        namespace, name = _local(root)
        if name != "scxml":
            raise DesignLoadError(
                f"the root element is <{name}>, but a design file's root is <scxml>",
                file=self.file, line=source.line, column=source.column)
        if namespace not in (SCXML_NS, None):
            self.diagnostics.append(warning(
                f"the root element is in namespace {namespace!r}, expected {SCXML_NS!r}",
                code="unknown-namespace", **self.where(source)))
        self.namespace = namespace
        self.unknown_attributes(root, source, ROOT_ATTRIBUTES)
        machine = Machine(
            name=root.get("name", ""),
            initial=root.get("initial"),
            platform=root.get("platform"),
            order=root.get("order"),
            source=source,
        )
        readers: dict[str, Callable] = {
            "state": lambda e: machine.states.append(self.state(e)),
            "datamodel": lambda e: machine.constants.extend(self.datamodel(e)),
            NOTE_TAG: lambda e: machine.notes.append(self.note(e)),
        }
        self.children(root, readers, "<scxml>")
        return LoadResult(machine, self.diagnostics)

    def children(self, element: etree._Element, readers: dict[str, Callable], where: str
                 ) -> None:
        prefix = f"{{{self.namespace}}}" if self.namespace else ""
        for child in element:
            tag = child.tag
            if not isinstance(tag, str):
                continue  # comments and processing instructions
            # Plain string tests: this runs once per element of designs with 10^4 states.
            # (FSC's own elements are keyed by their full name)
            reader = readers.get(tag[len(prefix):] if tag.startswith(prefix) else tag)
            if reader is not None:
                reader(child)
            else:
                namespace, name = _local(child)
                ours = namespace == self.namespace
                shown = name if ours or not child.prefix else f"{child.prefix}:{name}"
                hint = " (SCXML's executable content, <final>, <parallel> and <history> are " \
                    "not part of the .fsc dialect)" if ours and name in SCXML_ONLY else ""
                self.diagnostics.append(warning(
                    f"unknown element <{shown}> in {where} ignored{hint}",
                    code="unknown-element", **self.where(self.parsed.source(child))))

    def unknown_attributes(self, element: etree._Element, source: Source,
                           known: tuple[str, ...]) -> None:
        for attribute in element.attrib:
            if attribute not in known:
                self.diagnostics.append(warning(
                    f"unknown attribute {attribute!r} on <{_local(element)[1]}> ignored",
                    code="unknown-attribute", **self.where(source, attribute)))

    def number(self, element: etree._Element, source: Source, attribute: str
               ) -> float | None:
        text = element.get(attribute)
        if text is None:
            return None
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            self.diagnostics.append(error(
                f"{attribute}={text!r} is not a finite number",
                element=element.get("id"), code="bad-number", **self.where(source, attribute)))
            return None
        return value

    def state(self, element: etree._Element) -> State:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, STATE_ATTRIBUTES)
        state = State(
            id=element.get("id", ""),
            x=self.number(element, source, "x") or 0.0,
            y=self.number(element, source, "y") or 0.0,
            w=self.number(element, source, "w"),
            h=self.number(element, source, "h"),
            initial=element.get("initial"),
            src=element.get("src"),
            end=self.end(element, source),
            color=self.color(element, source),
            collapsed=self.flag(element, source, COLLAPSED_ATTRIBUTE),
            source=source,
        )
        self.children(element, {
            "transition": lambda e: state.transitions.append(self.transition(e)),
            "action": lambda e: state.actions.append(self.action(e)),
            "state": lambda e: state.children.append(self.state(e)),
            "param": lambda e: state.overrides.append(self.param(e)),
        }, f"state {state.id!r}")
        return state

    def end(self, element: etree._Element, source: Source) -> str | None:
        text = element.get(END_ATTRIBUTE)
        if text is None or text in ENDS:
            return text
        self.diagnostics.append(error(
            f"fsc:end={text!r}: write {' or '.join(ENDS)}", element=element.get("id"),
            code="bad-end", **self.where(source, END_ATTRIBUTE)))
        return None

    def color(self, element: etree._Element, source: Source) -> str | None:
        text = element.get(COLOR_ATTRIBUTE)
        if text is None:
            return None
        try:
            return normal_color(text)
        except ModelError as exc:
            self.diagnostics.append(warning(
                f"fsc:color ignored: {exc}", element=element.get("id"), code="bad-color",
                **self.where(source, COLOR_ATTRIBUTE)))
            return None

    def flag(self, element: etree._Element, source: Source, attribute: str) -> bool:
        text = element.get(attribute)
        if text is None or text in ("true", "false"):
            return text == "true"
        self.diagnostics.append(warning(
            f"fsc:{etree.QName(attribute).localname}={text!r} ignored: write true or false",
            element=element.get("id"), code="bad-flag", **self.where(source, attribute)))
        return False

    def note(self, element: etree._Element) -> Note:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, NOTE_ATTRIBUTES)
        default = Note("")
        w = self.number(element, source, "w")
        h = self.number(element, source, "h")
        note = Note(
            id=element.get("id", ""),
            text=element.text or "",
            x=self.number(element, source, "x") or 0.0,
            y=self.number(element, source, "y") or 0.0,
            w=max(NOTE_MIN[0], default.w if w is None else w),
            h=max(NOTE_MIN[1], default.h if h is None else h),
            source=source,
        )
        self.children(element, {}, f"note {note.id!r}")
        return note

    def transition(self, element: etree._Element) -> Transition:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, TRANSITION_ATTRIBUTES)
        transition = Transition(
            id=element.get("id", ""),
            target=element.get("target"),
            cond=element.get("cond", ""),
            lang=element.get("lang"),
            source=source,
        )
        event = element.get("event", "")
        if event.strip():
            self.diagnostics.append(warning(
                f"event={event!r} ignored: FSC transitions have no events, only conditions",
                element=transition.id, code="event-ignored", **self.where(source, "event")))
        self.children(element, {}, f"transition {transition.id!r}")
        return transition

    def action(self, element: etree._Element) -> Action:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, ("id",))
        action = Action(element.get("id", ""), source=source)
        self.children(element, {"param": lambda e: action.params.append(self.param(e))},
                      f"action {action.id!r}")
        return action

    def param(self, element: etree._Element) -> Param:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, PARAM_ATTRIBUTES)
        param = Param(element.get("name", ""), element.get("expr", ""), source=source)
        self.children(element, {}, f"param {param.name!r}")
        return param

    def datamodel(self, element: etree._Element) -> list[Constant]:
        source = self.parsed.source(element)
        self.unknown_attributes(element, source, ())
        constants: list[Constant] = []

        def data(e: etree._Element) -> None:
            s = self.parsed.source(e)
            # `src` would load a value from a file or URL: never followed.
            self.unknown_attributes(e, s, ("id", "expr"))
            constants.append(Constant(e.get("id", ""), e.get("expr", ""), source=s))
            self.children(e, {}, f"data {e.get('id', '')!r}")

        self.children(element, {"data": data}, "<datamodel>")
        return constants


# ---- writing ---------------------------------------------------------------------------------


def format_number(value: float) -> str:
    """Shortest text that reads back as ``value``; integral values without ``.0``."""
    value = float(value)  # ints from the designer or tests are fine too
    if not math.isfinite(value):
        raise ModelError(f"{value!r} is not a finite coordinate")
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def write_fsc(machine: Machine) -> bytes:
    """The ``.fsc`` bytes of ``machine``: the same machine always gives the same bytes.
    ModelError for a design nested deeper than the reader accepts."""
    require_shallow(machine)
    def tag(name: str) -> str:
        return f"{{{SCXML_NS}}}{name}"

    namespaces: dict[str | None, str] = {None: SCXML_NS}
    if machine.notes or any(s.color or s.collapsed or s.end for s in machine.all_states()):
        namespaces["fsc"] = FSC_NS  # declared only when used: older files stay byte-identical
    root = etree.Element(tag("scxml"), nsmap=namespaces)
    _set(root, "version", "1.0")
    _set(root, "initial", machine.initial)
    _set(root, "name", machine.name or None)
    _set(root, "platform", machine.platform)
    _set(root, "order", machine.order)
    if machine.constants:
        datamodel = etree.SubElement(root, tag("datamodel"))
        for constant in machine.constants:
            data = etree.SubElement(datamodel, tag("data"))
            _set(data, "id", constant.id)
            _set(data, "expr", constant.expr)

    def state(parent: etree._Element, s: State) -> None:
        e = etree.SubElement(parent, tag("state"))
        _set(e, "id", s.id)
        _set(e, "x", format_number(s.x))
        _set(e, "y", format_number(s.y))
        _set(e, "w", None if s.w is None else format_number(s.w))
        _set(e, "h", None if s.h is None else format_number(s.h))
        _set(e, "initial", s.initial)
        _set(e, "src", s.src)
        _set(e, END_ATTRIBUTE, s.end)
        _set(e, COLOR_ATTRIBUTE, s.color)
        _set(e, COLLAPSED_ATTRIBUTE, "true" if s.collapsed else None)
        for p in s.overrides:
            param(e, p)
        for t in s.transitions:
            te = etree.SubElement(e, tag("transition"))
            _set(te, "id", t.id)
            _set(te, "event", "")  # the paper's files carry it; readers ignore it
            _set(te, "cond", t.cond or None)
            _set(te, "target", t.target)
            _set(te, "lang", t.lang)
        for a in s.actions:
            ae = etree.SubElement(e, tag("action"))
            _set(ae, "id", a.id)
            for p in a.params:
                param(ae, p)
        for child in s.children:
            state(e, child)

    def param(parent: etree._Element, p: Param) -> None:
        pe = etree.SubElement(parent, tag("param"))
        _set(pe, "name", p.name)
        _set(pe, "expr", p.expr)

    for s in machine.states:
        state(root, s)
    for note in machine.notes:
        ne = etree.SubElement(root, NOTE_TAG)
        _set(ne, "id", note.id)
        for name in ("x", "y", "w", "h"):
            _set(ne, name, format_number(getattr(note, name)))
        _set_text(ne, note.text)
    etree.indent(root, space="  ")
    return XML_DECLARATION + etree.tostring(root, encoding="utf-8") + b"\n"


def _set(element: etree._Element, name: str, value: str | None) -> None:
    if value is None:
        return
    try:
        element.set(name, value)
    except ValueError:
        # lxml refuses text XML 1.0 cannot hold (control characters, lone surrogates).
        what = element.get("id")
        bad = next((c for c in value if not is_xml_char(c)), "?")
        raise ModelError(
            f"{name} of {what or etree.QName(element).localname!r} contains character "
            f"U+{ord(bad):04X}, which an XML file cannot hold") from None


def _set_text(element: etree._Element, text: str) -> None:
    if not text:
        return
    if not all(is_xml_char(c) for c in text):
        bad = next(c for c in text if not is_xml_char(c))
        raise ModelError(f"the text of note {element.get('id')!r} contains character "
                         f"U+{ord(bad):04X}, which an XML file cannot hold")
    element.text = text


def is_xml_char(c: str) -> bool:
    """True for a character XML 1.0 can hold (as itself or as a character reference)."""
    n = ord(c)
    return n in (0x9, 0xA, 0xD) or 0x20 <= n <= 0xD7FF or 0xE000 <= n <= 0xFFFD \
        or 0x10000 <= n <= 0x10FFFF


def save_fsc(machine: Machine, path: str | os.PathLike[str]) -> None:
    """Write ``machine`` to ``path`` atomically (the old file survives any failure)."""
    atomic_write(path, write_fsc(machine))
