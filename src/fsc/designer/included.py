"""Designs reused as states (SPEC section 8.3), as the designer shows them.

A state with ``src=`` draws as a composite whose contents are its file's: :func:`preview` reads
the sub-design's top-level states and transitions as they lie in that file, scaled into the
including state's box (plain data; the state item paints it, so nothing of it can be selected
or edited here: it is read only, and double-clicking opens the file in its own window).

:data:`DESIGNS` is the one place the designer's windows learn that a design file was saved
(``DESIGNS.saved.emit(path)`` from :meth:`Document.save`): every document that includes that
file drops its cached copy and redraws, so saving a sub-design updates every window that
includes it. :class:`IncludeCache` reads each included file once until then.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from PySide6.QtCore import QObject, Signal

from fsc.errors import FscError
from fsc.layout import design_boxes
from fsc.model import Machine, State


class _Designs(QObject):
    saved = Signal(str)
    """The resolved path of a design file just written by one of the designer's windows."""


DESIGNS = _Designs()


@dataclass(frozen=True)
class PreviewBox:
    id: str
    x: float
    y: float
    w: float
    h: float
    """Left, top, width, height as fractions of the area the preview fills (0..1)."""
    initial: bool = False
    composite: bool = False


@dataclass(frozen=True)
class Preview:
    """What an including state shows of its sub-design."""

    src: str
    path: Path | None
    name: str = ""
    boxes: tuple[PreviewBox, ...] = ()
    arrows: tuple[tuple[str, str], ...] = ()
    """(source, target) ids of the transitions between top-level states."""
    error: str = ""
    """Why the file could not be read ("" when it was)."""


def include_path(state: State, design_path: Path | None) -> Path | None:
    """Where ``state``'s sub-design is: relative to the including file (SPEC 8.3)."""
    if state.src is None:
        return None
    base = design_path.parent if design_path is not None else Path.cwd()
    return (base / state.src).resolve()


def preview(src: str, path: Path | None, machine: Machine | None, error: str = "") -> Preview:
    """The sub-design's top-level states fitted into a unit square, keeping its proportions."""
    if machine is None:
        return Preview(src, path, error=error or "cannot be read")
    boxes = design_boxes(machine)
    top = [boxes[s.id] for s in machine.states]
    if not top:
        return Preview(src, path, machine.name, error="has no states")
    left = min(b.x - b.w / 2 for b in top)
    right = max(b.x + b.w / 2 for b in top)
    upper = min(b.y - b.h / 2 for b in top)
    lower = max(b.y + b.h / 2 for b in top)
    scale = max(right - left, lower - upper, 1.0)
    # centred in the unit square
    dx = (1 - (right - left) / scale) / 2
    dy = (1 - (lower - upper) / scale) / 2
    initial = machine.initial_state
    shown = tuple(PreviewBox(s.id, (b.x - b.w / 2 - left) / scale + dx,
                             (b.y - b.h / 2 - upper) / scale + dy, b.w / scale, b.h / scale,
                             initial is not None and s.id == initial.id, s.is_composite
                             or s.is_include)
                  for s, b in zip(machine.states, top, strict=True))
    ids = {s.id for s in machine.states}
    arrows = tuple((s.id, t.target) for s in machine.states for t in s.transitions
                   if t.target in ids and t.target != s.id)
    return Preview(src, path, machine.name, shown, arrows)


@dataclass
class IncludeCache:
    """Sub-designs read from their files, kept until :meth:`forget` (a save) says otherwise."""

    read: dict[Path, tuple[Machine | None, str]] = field(default_factory=dict)

    def get(self, path: Path) -> tuple[Machine | None, str]:
        """(the design, "") or (None, why it cannot be read)."""
        if path not in self.read:
            from fsc.io.fsc_format import read_fsc

            try:
                self.read[path] = (read_fsc(path).machine, "")
            except (FscError, OSError) as exc:
                self.read[path] = (None, "missing" if not path.exists() else str(exc))
        return self.read[path]

    def forget(self, path: Path) -> bool:
        """Drop ``path``; True when it was read here (a document showing it must redraw)."""
        return self.read.pop(path, None) is not None
