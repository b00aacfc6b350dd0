"""The formats a design can be exported to: one table, read by ``fsc export`` (its ``--to``
choices, the suffixes it recognises, what it checks first).

Adding an export format is one function that turns an opened design into bytes (in the
``fsc.io`` module of that format) plus one row in :data:`EXPORT_FORMATS`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from fsc.app.design import OpenedDesign


@dataclass(frozen=True)
class ExportFormat:
    name: str
    suffixes: tuple[str, ...]
    """File suffixes that name this format (the first is the usual one)."""
    render: Callable[[OpenedDesign, float], bytes]
    """``render(opened, scale)`` -> the file's bytes (FscError when it cannot)."""
    text: bool = True
    """Text (may go to standard output) rather than binary."""
    needs_valid_design: bool = False
    """Checked first and refused with errors (a picture helps most when there are errors)."""
    title: str = ""


def _scxml(opened: OpenedDesign, scale: float) -> bytes:
    from fsc.io.scxml import export_scxml

    # the design as read: the export flattens its includes and marks them for the import
    return export_scxml(opened.as_read, opened.profile, design_path=opened.path)


def _dot(opened: OpenedDesign, scale: float) -> bytes:
    from fsc.io.pictures import to_dot

    return to_dot(opened.machine).encode("utf-8")


def _mermaid(opened: OpenedDesign, scale: float) -> bytes:
    from fsc.io.pictures import to_mermaid

    return to_mermaid(opened.machine).encode("utf-8")


def _svg(opened: OpenedDesign, scale: float) -> bytes:
    from fsc.io.pictures import to_svg

    return to_svg(opened.machine)


def _png(opened: OpenedDesign, scale: float) -> bytes:
    from fsc.raster import to_png

    return to_png(opened.machine, scale=scale)


EXPORT_FORMATS: dict[str, ExportFormat] = {f.name: f for f in (
    ExportFormat("scxml", (".scxml",), _scxml, needs_valid_design=True,
                 title="standard SCXML"),
    ExportFormat("dot", (".dot", ".gv"), _dot, title="Graphviz DOT"),
    ExportFormat("mermaid", (".mmd", ".mermaid"), _mermaid, title="Mermaid"),
    ExportFormat("svg", (".svg",), _svg, title="SVG"),
    ExportFormat("png", (".png",), _png, text=False, title="PNG"),
)}


def format_of(path: str | Path) -> str | None:
    """The format a file name's suffix names, or None."""
    suffix = Path(path).suffix.lower()
    return next((f.name for f in EXPORT_FORMATS.values() if suffix in f.suffixes), None)


def all_suffixes() -> list[str]:
    return sorted(s for f in EXPORT_FORMATS.values() for s in f.suffixes)
