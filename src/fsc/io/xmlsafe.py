"""Hardened XML loading with source positions, shared by the design-file readers.

A design file is data from anywhere, so loading one must never read another file, reach the
network, expand entities or run for ever:

- the bytes must be UTF-8 (a BOM is allowed); the first bad byte is reported with its line;
- any ``<!DOCTYPE`` is refused before the XML parser sees the text, so no entity can be
  declared (entity-expansion bombs, external entities) and no DTD is loaded; lxml is run with
  entity resolution, DTD loading and network access off as a second fence;
- the paper's Figure 3 holds a bare ``<`` inside an attribute value, which is not well-formed:
  it is escaped in a pre-pass and reported as a warning with its line (so is a bare ``&``).

lxml gives element lines but no columns, so :func:`parse_xml` also scans the raw text tag by
tag, in document order, and records each start tag's position and each attribute value's
position and raw text (for :meth:`fsc.model.Source.locate`).
"""

from __future__ import annotations

import bisect
import gc
import os
import re
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from fsc.diagnostics import Diagnostic, warning
from fsc.errors import DesignLoadError
from fsc.model import ENTITY_REFERENCE, Source

_NAME = re.compile(r"[A-Za-z_:][-A-Za-z0-9_:.]*")
_SPACE = re.compile(r"[ \t\n]*")

_LXML_WHERE = re.compile(r", line \d+, column \d+$")
_DECLARED_ENCODING = re.compile(r"""<\?xml[^>]*?\bencoding[ \t\n]*=[ \t\n]*["']([^"']*)["']""")


def _skip_space(s: str, p: int) -> int:
    """The offset after the white space at ``p`` (``p`` itself when there is none)."""
    gap = _SPACE.match(s, p)
    assert gap is not None  # _SPACE also matches the empty string
    return gap.end()


@dataclass
class ParsedXml:
    """A parsed document: the root element and one :class:`Source` per element."""

    root: etree._Element
    sources: dict[etree._Element, Source]
    diagnostics: list[Diagnostic] = field(default_factory=list)
    """Warnings about repairs made to the text before parsing."""

    def source(self, element: etree._Element) -> Source:
        found = self.sources.get(element)
        return found if found is not None else Source(element.sourceline or 1)


@dataclass
class _Tag:
    name: str
    offset: int
    attributes: dict[str, tuple[int, str]]
    """name -> (offset of the value's first character, raw value text)."""


class _Text:
    """The decoded text with offset -> (line, column) conversion."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def position(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.line_starts, offset)
        return line, offset - self.line_starts[line - 1] + 1

    def offset(self, line: int, column: int) -> int:
        line = min(max(line, 1), len(self.line_starts))
        return self.line_starts[line - 1] + max(column, 1) - 1


@contextmanager
def gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector: reading builds ~10 objects per element and none of
    them is garbage, so its repeated passes over them cost 40% of a large load for nothing."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def read_bytes(path: str | os.PathLike[str], what: str = "design file") -> bytes:
    """The bytes of ``path``; DesignLoadError (naming the file) when it cannot be read."""
    file = str(path)
    try:
        return Path(path).read_bytes()
    except IsADirectoryError:
        raise DesignLoadError(f"cannot read: it is a folder, not a {what}", file=file) from None
    except OSError as exc:
        raise DesignLoadError(f"cannot read: {exc.strerror or exc}", file=file) from None


def decode(data: bytes, file: str | None = None) -> str:
    """UTF-8 text with XML's line-end normalisation (CR LF and lone CR become LF)."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        start = data.rfind(b"\n", 0, exc.start) + 1
        line = data.count(b"\n", 0, exc.start) + 1
        column = len(data[start:exc.start].decode("utf-8", "replace")) + 1
        raise DesignLoadError(
            f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be decoded "
            "(design files must be saved as UTF-8)",
            file=file, line=line, column=column,
        ) from None
    return text.replace("\r\n", "\n").replace("\r", "\n")


def _scan(text: _Text, file: str | None) -> tuple[list[_Tag], list[int]]:
    """Start tags in document order, and offsets of characters that need escaping.

    One regular expression walks the usual markup (start and end tags, comments, processing
    instructions, CDATA); at anything else it hands over to :func:`_scan_slowly`.
    """
    s = text.text
    tags: list[_Tag] = []
    repairs: list[int] = []
    for m in _TOKEN.finditer(s):
        kind = m.lastgroup
        if kind == "skip":
            continue
        if kind is None:
            _scan_slowly(s, m.start(), text, file, tags, repairs)
            break
        tags.append(_tag(m, 3, s, repairs))
    return tags, repairs


def _scan_slowly(s: str, i: int, text: _Text, file: str | None, tags: list[_Tag],
                 repairs: list[int]) -> None:
    """The careful walk: refuses DOCTYPEs, explains unclosed attribute values, and stops
    quietly at anything else it cannot follow (lxml then reports the real syntax error)."""
    while (j := s.find("<", i)) >= 0:
        if s.startswith("<!--", j):
            end = s.find("-->", j + 4)
            if end < 0:
                break
            i = end + 3
        elif s.startswith("<?", j):
            end = s.find("?>", j + 2)
            if end < 0:
                break
            i = end + 2
        elif s.startswith("<![CDATA[", j):
            end = s.find("]]>", j + 9)
            if end < 0:
                break
            i = end + 3
        elif s.startswith("<!", j):
            _refuse_declaration(s, j, text, file)
            break
        elif s.startswith("</", j):
            end = s.find(">", j)
            if end < 0:
                break
            i = end + 1
        else:
            parsed = _start_tag(s, j, file, text)
            if parsed is None:
                break
            tag, tag_repairs, i = parsed
            tags.append(tag)
            repairs.extend(tag_repairs)


def _refuse_declaration(s: str, j: int, text: _Text, file: str | None) -> None:
    line, column = text.position(j)
    if not s.startswith("<!DOCTYPE", j):
        return  # not a declaration we know: leave the error to the XML parser
    head = s[j:j + 4096]
    if "<!ENTITY" in s[j:]:
        why = "it declares entities, which are never expanded (entity-expansion attacks)"
    elif re.match(r"<!DOCTYPE\s+\S+\s+(SYSTEM|PUBLIC)\b", head):
        why = "it names an external DTD, and a design file never makes us read another file"
    else:
        why = "design files have no DTD"
    raise DesignLoadError(f"DOCTYPE declarations are not allowed: {why}",
                          file=file, line=line, column=column)


# A whole well-formed start tag and its attributes (the fast path; `_start_tag_slowly` finds
# out what is wrong with one that does not match).
_START_TAG = re.compile(
    r"""<([A-Za-z_:][-A-Za-z0-9_:.]*)((?:[ \t\n]+[A-Za-z_:][-A-Za-z0-9_:.]*[ \t\n]*=[ \t\n]*"""
    r"""(?:"[^"]*"|'[^']*'))*)[ \t\n]*/?>""")
_ATTRIBUTE = re.compile(
    r"""[ \t\n]+([A-Za-z_:][-A-Za-z0-9_:.]*)[ \t\n]*=[ \t\n]*(?:"([^"]*)"|'([^']*)')""")


_TOKEN = re.compile(
    r"<(?:(?P<skip>!--.*?-->|\?.*?\?>|!\[CDATA\[.*?\]\]>|/[^>]*>)|(?P<start>"
    + _START_TAG.pattern[1:] + r")|)", re.S)


def _tag(m: re.Match, name_group: int, s: str, repairs: list[int]) -> _Tag:
    """The start tag matched by ``m`` (name in ``name_group``, attributes in the next)."""
    tag = _Tag(m.group(name_group), m.start(), {})
    for a in _ATTRIBUTE.finditer(s, m.start(name_group + 1), m.end(name_group + 1)):
        group = 2 if a.start(2) >= 0 else 3
        start, raw = a.start(group), a.group(group)
        if "<" in raw or "&" in raw:
            for k, ch in enumerate(raw):
                if ch == "<" or (ch == "&" and not ENTITY_REFERENCE.match(raw, k)):
                    repairs.append(start + k)
        tag.attributes[a.group(1)] = (start, raw)
    return tag


def _start_tag(s: str, j: int, file: str | None, text: _Text
               ) -> tuple[_Tag, list[int], int] | None:
    m = _START_TAG.match(s, j)
    if m is None:
        return _start_tag_slowly(s, j, file, text)
    repairs: list[int] = []
    return _tag(m, 1, s, repairs), repairs, m.end()


def _start_tag_slowly(s: str, j: int, file: str | None, text: _Text
                      ) -> tuple[_Tag, list[int], int] | None:
    m = _NAME.match(s, j + 1)
    if not m:
        return None
    tag = _Tag(m.group(), j, {})
    repairs: list[int] = []
    p = m.end()
    while True:
        before, p = p, _skip_space(s, p)
        if s.startswith("/>", p):
            return tag, repairs, p + 2
        if s.startswith(">", p):
            return tag, repairs, p + 1
        if p == before and tag.attributes:
            return None  # attributes must be separated by white space
        name = _NAME.match(s, p)
        if not name:
            return None
        p = _skip_space(s, name.end())
        if not s.startswith("=", p):
            return None
        p = _skip_space(s, p + 1)
        quote = s[p:p + 1]
        if quote not in ("'", '"'):
            return None
        end = s.find(quote, p + 1)
        if end < 0:
            line, column = text.position(p)
            raise DesignLoadError(
                f"the value of attribute {name.group()!r} opened here is never closed "
                f"(missing {quote})", file=file, line=line, column=column)
        raw = s[p + 1:end]
        for k, ch in enumerate(raw):
            if ch == "<" or (ch == "&" and not ENTITY_REFERENCE.match(raw, k)):
                repairs.append(p + 1 + k)
        tag.attributes[name.group()] = (p + 1, raw)
        p = end + 1


_ESCAPES = {"<": "&lt;", "&": "&amp;"}
MAX_REPAIR_WARNINGS = 20
"""Each repair is a warning with its line; past this many, one more warning says how many."""


def _repair(s: str, repairs: list[int]) -> str:
    pieces = []
    last = 0
    for r in repairs:
        pieces.append(s[last:r])
        pieces.append(_ESCAPES[s[r]])
        last = r + 1
    pieces.append(s[last:])
    return "".join(pieces)


MAX_XML_DEPTH = 260
"""Deepest nesting of elements read: a design nested ``fsc.model.MAX_STATE_DEPTH`` (250) deep
and its SCXML export (``onentry``, ``send``, ``param`` below a state) fit, with room for files
written before that limit."""


def _parser(*, deep: bool = False) -> etree.XMLParser:
    """No entities, no DTD, no network. ``deep``: libxml2's "huge" mode, for files nested more
    than its usual 256 levels; :func:`_require_depth` then holds them to MAX_XML_DEPTH."""
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=deep, collect_ids=False, encoding="utf-8",
    )


def _require_depth(root: etree._Element, text: _Text, file: str | None) -> None:
    depth = 0
    for event, element in etree.iterwalk(root, events=("start", "end")):
        depth += 1 if event == "start" else -1
        if depth > MAX_XML_DEPTH:
            raise DesignLoadError(f"malformed XML: elements nested more than {MAX_XML_DEPTH} "
                                  "deep are not supported", file=file,
                                  line=element.sourceline or 1, column=1)


def parse_xml(data: bytes, file: str | None = None) -> ParsedXml:
    """Parse a design file's bytes safely; raise :class:`DesignLoadError` when unusable."""
    with gc_paused():
        return _parse_xml(data, file)


def _parse_xml(data: bytes, file: str | None) -> ParsedXml:
    text = _Text(decode(data, file))
    if not text.text.strip():
        raise DesignLoadError("the file is empty", file=file, line=1, column=1)
    tags, repairs = _scan(text, file)
    diagnostics = []
    declared = _DECLARED_ENCODING.match(text.text)
    if declared and declared.group(1).lower().replace("_", "-") not in ("utf-8", "utf8"):
        line, column = text.position(declared.start(1))
        diagnostics.append(warning(
            f"the file declares encoding {declared.group(1)!r}, but design files are UTF-8: "
            "read as UTF-8 (saving writes encoding=\"UTF-8\")",
            file=file, line=line, column=column, code="xml-encoding"))
    for r in repairs[:MAX_REPAIR_WARNINGS]:
        line, column = text.position(r)
        ch = text.text[r]
        diagnostics.append(warning(
            f"repaired a bare {ch!r} inside an attribute value (not well-formed XML); "
            f"it is read as {_ESCAPES[ch]!r}",
            file=file, line=line, column=column, code="xml-repair"))
    if len(repairs) > MAX_REPAIR_WARNINGS:
        line, column = text.position(repairs[MAX_REPAIR_WARNINGS])
        diagnostics.append(warning(
            f"... and {len(repairs) - MAX_REPAIR_WARNINGS} more bare '<' or '&' repaired "
            "from here on", file=file, line=line, column=column, code="xml-repair"))
    fixed = _repair(text.text, repairs)
    try:
        try:
            root = etree.fromstring(fixed.encode("utf-8"), _parser())
        except etree.XMLSyntaxError as exc:
            if "Excessive depth" not in (exc.msg or ""):
                raise
            # libxml2 stops at 256 levels unless told otherwise; a design nested
            # MAX_STATE_DEPTH deep exports to SCXML a few levels deeper than that
            root = etree.fromstring(fixed.encode("utf-8"), _parser(deep=True))
            _require_depth(root, text, file)
    except etree.XMLSyntaxError as exc:
        line, column = exc.position if exc.position else (exc.lineno or 1, 1)
        line, column = _original_position(text, fixed, repairs, line, column)
        message = _LXML_WHERE.sub("", exc.msg or "malformed XML")
        if "Start tag expected" in message or "Document is empty" in message:
            message = f"not an XML document ({message})"
        elif "Excessive depth" in message:
            message = (f"malformed XML: elements nested more than {MAX_XML_DEPTH} deep are "
                       "not supported")
        else:
            message = f"malformed XML: {message}"
        raise DesignLoadError(message, file=file, line=line, column=column) from None
    if root.getroottree().docinfo.doctype:  # the scan above refuses these; never trust one
        raise DesignLoadError("DOCTYPE declarations are not allowed", file=file, line=1)
    elements = [e for e in root.iter() if isinstance(e.tag, str)]
    sources: dict[etree._Element, Source] = {}
    names_agree = len(elements) == len(tags) and all(
        e.tag.rpartition("}")[2] == t.name.rpartition(":")[2]
        for e, t in zip(elements, tags, strict=False))
    starts = text.line_starts
    for index, element in enumerate(elements):
        if names_agree:
            tag = tags[index]
            line, column = text.position(tag.offset)
            positions = {}
            for n, (off, _) in tag.attributes.items():
                at = bisect.bisect_right(starts, off)  # inlined text.position: 10^5 calls
                positions[n] = (at, off - starts[at - 1] + 1)
            sources[element] = Source(
                line, column, positions, {n: raw for n, (_, raw) in tag.attributes.items()})
        else:  # cannot happen for a document lxml accepted; keep lxml's lines at least
            sources[element] = Source(element.sourceline or 1)
    return ParsedXml(root, sources, diagnostics)


def _original_position(text: _Text, fixed: str, repairs: list[int], line: int, column: int
                       ) -> tuple[int, int]:
    """Map a position in the repaired text back to the file (each repair added characters)."""
    if not repairs:
        return line, column
    fixed_text = _Text(fixed)
    offset = fixed_text.offset(line, column)
    shift = 0
    for r in repairs:
        grown = len(_ESCAPES[text.text[r]]) - 1
        if r + shift >= offset:
            break
        shift += grown
    return text.position(max(offset - shift, 0))
