"""Designs reused as states (SPEC section 8.3): resolve ``<state src="other.fsc">``.

A state with ``src`` behaves as a composite whose children are the sub-design's top-level
states (initial child: the sub-design's initial state). :func:`resolve_includes` reads every
included file (recursively, relative to the file that includes it) and returns a *flattened*
copy of the design that every back end runs as an ordinary hierarchical machine:

* the including state gets the sub-design's states as children, with **full ids**
  ``INCLUDING_FULL_ID.ID`` (dot joined, recursively) for states and transitions, and transition
  targets renamed to match; its ``src`` and overrides are cleared;
* the sub-design "sees its own constants only": every constant a sub-design's condition or
  parameter names (its own, with the includer's overrides, or its platform's) is replaced in
  the text by its literal, so the flattened machine needs no per-include constant scope and the
  root keeps its constants as they are;
* elements brought in keep their source positions, with :attr:`Source.file` naming their file.

Problems are diagnostics at the ``src`` attribute (or the override) in the file that includes:
a missing or unreadable file, a platform mismatch, a cycle (naming the chain of files), an
override the sub-design does not declare or of the wrong type. The included designs are
returned too (:class:`IncludedDesign`) so the checker can check each of them as itself.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from fsc.diagnostics import Diagnostic, error
from fsc.errors import DesignLoadError, ModelError
from fsc.model import Machine, Param, Source, State, parse_literal

if TYPE_CHECKING:
    from fsc.platform.profile import Profile

MAX_DEPTH = 32
"""Includes nested deeper than this are refused (a cycle is found before; this bounds a chain
of distinct files)."""


@dataclass
class IncludedDesign:
    """One ``src=`` resolved: which state includes which file, and the design read from it."""

    state: str
    """Full id of the including state in the flattened machine."""
    path: Path
    machine: Machine
    """The sub-design as read (not flattened)."""
    includer: Path | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    """The reader's diagnostics for the file (repairs, unknown elements)."""


@dataclass
class Resolution:
    machine: Machine
    """The flattened design (no ``src`` left; full ids)."""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    includes: list[IncludedDesign] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)


Reader = Callable[[Path], tuple[Machine, list[Diagnostic]]]


def _read_fsc(path: Path) -> tuple[Machine, list[Diagnostic]]:
    from fsc.io.fsc_format import read_fsc

    result = read_fsc(path)
    return result.machine, result.diagnostics


def resolve_includes(machine: Machine, path: str | os.PathLike[str] | None, *,
                     profile: Profile | None = None, read: Reader = _read_fsc) -> Resolution:
    """Flatten ``machine`` (read from ``path``; None: not from a file, includes relative to
    the working folder). ``profile`` is the design's platform: a sub-design's condition that
    names a platform constant gets the platform's value even where the including design
    declares a constant of that name. ``machine`` itself is not changed; without includes the
    flattened machine is ``machine`` itself."""
    design_path = Path(path) if path is not None else None
    if not any(True for _ in machine.includes()):
        return Resolution(machine)
    resolver = _Resolver(read, _platform_literals(profile))
    flat = resolver.flatten(machine, design_path, chain=(), sub_constants=None)
    return Resolution(flat, resolver.diagnostics, resolver.includes)


def full_id(including: str, inner: str) -> str:
    """The full id of state or transition ``inner`` of the design included by ``including``."""
    return f"{including}.{inner}"


def _platform_literals(profile: Profile | None) -> dict[str, str]:
    if profile is None:
        return {}
    return {c.name: literal_text(c.value) for c in profile.constants.values()}


def literal_text(value: bool | int | float) -> str:
    """The condition-language literal of ``value``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


class _Resolver:
    def __init__(self, read: Reader, platform_constants: dict[str, str]) -> None:
        self.read = read
        self.platform_constants = platform_constants
        self.diagnostics: list[Diagnostic] = []
        self.includes: list[IncludedDesign] = []

    def fail(self, message: str, file: Path | None, source: Source | None, attribute: str,
             element: str, code: str) -> None:
        line, column = source.of(attribute) if source else (None, None)
        shown = (source.file if source is not None and source.file else
                 str(file) if file else None)
        self.diagnostics.append(error(message, file=shown, line=line, column=column,
                                      element=element, code=code))

    def flatten(self, machine: Machine, path: Path | None, chain: tuple[Path, ...],
                sub_constants: dict[str, str] | None) -> Machine:
        """A copy of ``machine`` with its includes expanded; ``sub_constants`` (name ->
        literal text) are inlined into its own conditions and parameters when it is itself a
        sub-design."""
        flat = copy.deepcopy(machine)
        if sub_constants is not None:
            for state in flat.all_states():
                _inline_constants(state, sub_constants)
                if state.source is not None and path is not None:
                    _mark_file(state, str(path))
        for state in list(flat.includes()):
            self.expand(state, flat, path, chain)
        return flat

    def expand(self, state: State, includer: Machine, path: Path | None,
               chain: tuple[Path, ...]) -> None:
        src = state.src
        assert src is not None
        state.src = None
        overrides, state.overrides = state.overrides, []
        base = path.parent if path is not None else Path.cwd()
        target = (base / src).resolve()
        here = chain + ((path.resolve(),) if path is not None else ())
        if target in here:
            names = " -> ".join(p.name for p in here[here.index(target):] + (target,))
            self.fail(f"state {state.id!r}: including {src!r} makes a cycle of includes: "
                      f"{names}", path, state.source, "src", state.id, "include-cycle")
            return
        if len(here) >= MAX_DEPTH:
            self.fail(f"state {state.id!r}: includes nested more than {MAX_DEPTH} deep",
                      path, state.source, "src", state.id, "include-depth")
            return
        if state.children:
            self.fail(f"state {state.id!r}: a state that reuses a design (src={src!r}) cannot "
                      "have child states of its own", path, state.source, "src", state.id,
                      "include-children")
            return
        try:
            sub, reader_diagnostics = self.read(target)
        except (DesignLoadError, OSError) as exc:
            reason = getattr(exc, "message", None) or str(exc)
            self.fail(f"state {state.id!r}: cannot include {src!r}: {reason}", path,
                      state.source, "src", state.id, "include-unreadable")
            return
        if not _same_platform(includer.platform, path, sub.platform, target):
            self.fail(f"state {state.id!r}: {src!r} is designed for platform "
                      f"{sub.platform!r}, this design for {includer.platform!r} (an included "
                      "design has the includer's platform or none)", path, state.source, "src",
                      state.id, "include-platform")
            return
        if not sub.states:
            self.fail(f"state {state.id!r}: {src!r} has no states to include", path,
                      state.source, "src", state.id, "include-empty")
            return
        constants = self.constants_of(state, sub, overrides, path)
        self.includes.append(IncludedDesign(state.id, target, sub, path, reader_diagnostics))
        inner = self.flatten(sub, target, here, constants)
        start = inner.initial_state
        prefix = state.id + "."
        # A missing initial state is the sub-design's own error; enter its first state.
        state.initial = prefix + (start.id if start is not None else inner.states[0].id)
        for child in inner.states:
            _prefix_ids(child, prefix)
        state.children = inner.states
        _place_inside(state, inner.states)

    def constants_of(self, state: State, sub: Machine, overrides: list[Param],
                     path: Path | None) -> dict[str, str]:
        """The names a sub-design's conditions may use as constants (name -> literal text):
        the platform's, then its own, then the overrides."""
        values = dict(self.platform_constants)
        values.update({c.id: c.expr.strip() for c in sub.constants})
        for p in overrides:
            declared = next((c.expr for c in sub.constants if c.id == p.name), None)
            if declared is None:
                names = ", ".join(c.id for c in sub.constants) or "none"
                self.fail(f"state {state.id!r}: {sub.name or state.src!r} declares no constant "
                          f"{p.name!r} to override (its constants: {names})", path, p.source,
                          "name", state.id, "unknown-override")
                continue
            try:
                value = parse_literal(p.expr)
            except ModelError as exc:
                self.fail(f"state {state.id!r}: override of {p.name!r}: {exc}", path, p.source,
                          "expr", state.id, "bad-override")
                continue
            try:
                wanted = parse_literal(declared)
            except ModelError:
                wanted = value  # the sub-design's own check reports its bad constant
            if not _literal_fits(value, wanted):
                self.fail(f"state {state.id!r}: override of {p.name!r} is "
                          f"{_kind(value)} {p.expr.strip()!r}, but the constant is "
                          f"{_kind(wanted)}", path, p.source, "expr", state.id,
                          "override-type")
                continue
            values[p.name] = p.expr.strip()
        return values


def _kind(value: bool | int | float) -> str:
    return "a bool" if isinstance(value, bool) else "an int" if isinstance(value, int) \
        else "a float"


def _literal_fits(value: bool | int | float, wanted: bool | int | float) -> bool:
    if isinstance(wanted, bool) or isinstance(value, bool):
        return isinstance(wanted, bool) and isinstance(value, bool)
    if isinstance(wanted, float):
        return True  # an int is accepted for a float
    return isinstance(value, int)


def _same_platform(includer: str | None, includer_path: Path | None, sub: str | None,
                   sub_path: Path) -> bool:
    if sub is None:
        return True
    if includer is None:
        return False
    return _platform_key(includer, includer_path) == _platform_key(sub, sub_path)


def _platform_key(ref: str, design: Path | None) -> str:
    from fsc.platform import builtin_profile_names

    if ref in builtin_profile_names():
        return ref
    base = design.parent if design is not None else Path.cwd()
    return str((base / ref).resolve())


def _mark_file(state: State, file: str) -> None:
    for source in _sources(state):
        if source.file is None:
            source.file = file


def _sources(state: State) -> Iterator[Source]:
    if state.source is not None:
        yield state.source
    for t in state.transitions:
        if t.source is not None:
            yield t.source
    for a in state.actions:
        if a.source is not None:
            yield a.source
        for p in a.params:
            if p.source is not None:
                yield p.source


def _prefix_ids(state: State, prefix: str) -> None:
    for s in state.walk():
        s.id = prefix + s.id
        if s.initial is not None:
            s.initial = prefix + s.initial
        for t in s.transitions:
            t.id = prefix + t.id
            if t.target is not None:
                t.target = prefix + t.target


def _place_inside(state: State, children: list[State]) -> None:
    """Move the sub-design's states so that their centre is the including state's."""
    xs = [s.x for c in children for s in c.walk()]
    ys = [s.y for c in children for s in c.walk()]
    dx = state.x - (min(xs) + max(xs)) / 2
    dy = state.y - (min(ys) + max(ys)) / 2
    for c in children:
        for s in c.walk():
            s.x += dx
            s.y += dy


def _inline_constants(state: State, constants: dict[str, str]) -> None:
    """Replace each constant the state's own conditions and parameters name by its literal."""
    if not constants:
        return
    for t in state.transitions:
        if not t.lang:
            t.cond = inline_constants(t.cond, constants)
    for a in state.actions:
        for p in a.params:
            p.expr = inline_constants(p.expr, constants)


def inline_constants(text: str, constants: dict[str, str]) -> str:
    """``text`` with every bare name in ``constants`` replaced by its literal (parenthesised
    when signed). Text that does not parse is returned unchanged (the check reports it)."""
    from fsc.conditions.analysis import analyse_condition
    from fsc.conditions.nodes import Name, walk

    if not text.strip():
        return text
    analysis = analyse_condition(text)
    if analysis.expr is None:
        return text
    spans = sorted((node.start, node.end, constants[node.dotted])
                   for node in walk(analysis.expr)
                   if isinstance(node, Name) and len(node.parts) == 1
                   and node.dotted in constants)
    out = text
    for start, end, literal in reversed(spans):
        shown = f"({literal})" if literal[:1] in "+-" else literal
        out = out[:start] + shown + out[end:]
    return out
