"""Pictures of a design: Graphviz DOT, Mermaid and SVG, all without a display or Qt.

DOT and Mermaid are text for other tools to draw (composite states become clusters /
composite states). SVG is drawn here from the model's own positions with lxml (a design
without positions is laid out with :func:`fsc.layout.auto_layout` first), so it looks like the
designer's canvas; :func:`fsc.raster.to_png` renders that SVG as PNG (within
:func:`png_size`'s bounds).
"""

from __future__ import annotations

import math
from collections import defaultdict

from lxml import etree

from fsc.errors import FscError
from fsc.layout import Box, design_boxes
from fsc.model import Machine, State, Transition, is_identifier

SVG_NS = "http://www.w3.org/2000/svg"
FONT = "DejaVu Sans, Arial, Helvetica, sans-serif"
FONT_SIZE = 13.0
LINE = 16.0
"""Height of a text line in a state box."""


# ---- shared ---------------------------------------------------------------------------------


def edge_label(transition: Transition) -> str:
    """``ID [cond]``: what an arrow says (targetless transitions are marked)."""
    label = transition.id
    if transition.cond.strip():
        label += f" [{' '.join(transition.cond.split())}]"
    if transition.target is None:
        label += " (targetless)"
    return label


def _initial_of(states: list[State], initial: str | None) -> State | None:
    for state in states:
        if state.id == initial:
            return state
    return states[0] if states else None


# ---- Graphviz DOT ---------------------------------------------------------------------------


def _dot_string(text: str) -> str:
    """Any text as one quoted DOT string: a name or id can never end the string and start a
    statement of its own (``x [image="/etc/passwd"]``)."""
    text = "".join(c if c == "\n" or ord(c) >= 32 else " " for c in text)
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def to_dot(machine: Machine) -> str:
    """Graphviz DOT: composite states are clusters; an arrow into or out of a composite ends at
    its border (``compound=true`` with an invisible anchor node inside the cluster)."""
    lines = [f"digraph {_dot_string(machine.name or 'fsc')} {{",
             "  compound=true;",
             "  rankdir=TB;",
             '  node [shape=box, style="rounded", fontname="Helvetica"];',
             '  edge [fontname="Helvetica", fontsize=10];']
    anchor: dict[str, str] = {}
    composite: dict[str, bool] = {}  # first state of each id, as machine.state(id) finds it
    for state in machine.all_states():
        anchor[state.id] = _dot_id(f"{state.id}__anchor" if state.is_composite else state.id)
        composite.setdefault(state.id, state.is_composite)

    def emit(states: list[State], initial: str | None, scope: str, indent: str) -> None:
        first = _initial_of(states, initial)
        if first is not None:
            start = _dot_id(f"__start_{scope}")
            lines.append(f'{indent}{start} [shape=point, width=0.15, label=""];')
            lines.append(f"{indent}{start} -> {anchor[first.id]}"
                         + (f" [lhead={_cluster(first.id)}]" if first.is_composite else "") + ";")
        for state in states:
            if state.is_composite:
                lines.append(f"{indent}subgraph {_cluster(state.id)} {{")
                lines.append(f"{indent}  label={_dot_string(_state_text(state))};")
                lines.append(f'{indent}  style="rounded";')
                lines.append(f'{indent}  {anchor[state.id]} [shape=point, style=invis, label=""];')
                emit(state.children, state.initial, state.id, indent + "  ")
                lines.append(f"{indent}}}")
            else:
                lines.append(f"{indent}{anchor[state.id]} "
                             f"[label={_dot_string(_state_text(state))}];")

    emit(machine.states, machine.initial, "root", "  ")
    for source, t in machine.all_transitions():
        target = t.target if t.target is not None else source.id
        if target not in anchor:
            continue  # a dangling target: the checker reports it; nothing to draw to
        attrs = [f"label={_dot_string(edge_label(t))}"]
        if source.is_composite:
            attrs.append(f"ltail={_cluster(source.id)}")
        if composite[target]:  # a lookup, not two walks of the tree per arrow
            attrs.append(f"lhead={_cluster(target)}")
        if t.target is None:
            attrs.append("style=dashed")
        lines.append(f"  {anchor[source.id]} -> {anchor[target]} [{', '.join(attrs)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


_DOT_KEYWORDS = frozenset({"node", "edge", "graph", "digraph", "subgraph", "strict"})


def _dot_id(text: str) -> str:
    """A DOT id: as it is when it is a plain identifier, else quoted."""
    plain = is_identifier(text) and text.lower() not in _DOT_KEYWORDS
    return text if plain else _dot_string(text)


def _cluster(state_id: str) -> str:
    return _dot_id(f"cluster_{state_id}")  # Graphviz: a cluster's name starts so


def _state_text(state: State) -> str:
    if not state.actions:
        return state.id
    return state.id + "\n" + "\n".join(a.id for a in state.actions)


# ---- Mermaid --------------------------------------------------------------------------------


_MERMAID_PLAIN = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                           " _.,:()+-*/=!&|\"'[]")


def _mermaid_text(text: str) -> str:
    """A label on one line with every other character as Mermaid's entity code (``#35;``):
    Mermaid ends a label at the line end, reads ';', '#' and '%%' specially and renders
    labels as HTML, so conditions survive as written and no text becomes a directive."""
    return "".join(c if c in _MERMAID_PLAIN else f"#{ord(c)};" for c in " ".join(text.split()))


def _mermaid_names(machine: Machine) -> dict[str, str]:
    """The name each state goes by in Mermaid: its id when that is an identifier, else
    ``s_N`` (declared with its id as the label), so no id can start a line of its own."""
    names: dict[str, str] = {}
    for number, state in enumerate(machine.all_states(), 1):
        if state.id not in names:
            names[state.id] = state.id if is_identifier(state.id) and state.id != "state" \
                else f"s_{number}"
    return names


def to_mermaid(machine: Machine) -> str:
    """A Mermaid ``stateDiagram-v2``: composites are nested ``state X { ... }`` blocks."""
    lines = ["stateDiagram-v2"]
    ids = machine.state_ids()
    name = _mermaid_names(machine)
    parent_of = {c.id: s.id for s in machine.all_states() for c in s.children}

    def arrows(scope: str | None, indent: str) -> None:
        # An arrow between two states of one composite goes inside its block (Mermaid would
        # otherwise draw the states outside it); any other arrow goes at the top level.
        for source, t in machine.all_transitions():
            target = t.target if t.target is not None else source.id
            if target not in ids:
                continue
            same = parent_of.get(source.id) == parent_of.get(target)
            if (same and parent_of.get(source.id) == scope) or (not same and scope is None):
                lines.append(f"{indent}{name[source.id]} --> {name[target]} : "
                             f"{_mermaid_text(edge_label(t))}")

    def emit(states: list[State], initial: str | None, scope: str | None, indent: str) -> None:
        first = _initial_of(states, initial)
        if first is not None:
            lines.append(f"{indent}[*] --> {name[first.id]}")
        for state in states:
            if name[state.id] != state.id:  # the id as a label of a safe name
                lines.append(f'{indent}state "{_mermaid_text(state.id)}" as {name[state.id]}')
            if state.is_composite:
                lines.append(f"{indent}state {name[state.id]} {{")
                emit(state.children, state.initial, state.id, indent + "    ")
                lines.append(f"{indent}}}")
            else:
                lines.append(f"{indent}{name[state.id]}")
            for action in state.actions:
                lines.append(f"{indent}{name[state.id]} : {_mermaid_text(action.id)}")
        arrows(scope, indent)

    emit(machine.states, machine.initial, None, "    ")
    return "\n".join(lines) + "\n"


# ---- SVG ------------------------------------------------------------------------------------


def _clip(box: Box, toward: tuple[float, float]) -> tuple[float, float]:
    """The point where the line from the box's centre toward ``toward`` leaves the box."""
    dx, dy = toward[0] - box.x, toward[1] - box.y
    if dx == 0 and dy == 0:
        return box.x, box.y
    scale = min(box.w / 2 / abs(dx) if dx else math.inf, box.h / 2 / abs(dy) if dy else math.inf)
    return box.x + dx * min(scale, 1.0), box.y + dy * min(scale, 1.0)


def to_svg(machine: Machine) -> bytes:
    """An SVG drawing of the design at its own positions (deterministic bytes)."""
    boxes = design_boxes(machine)
    if boxes:
        min_x = min(b.x - b.w / 2 for b in boxes.values()) - 60
        min_y = min(b.y - b.h / 2 for b in boxes.values()) - 60
        max_x = max(b.x + b.w / 2 for b in boxes.values()) + 60
        max_y = max(b.y + b.h / 2 for b in boxes.values()) + 60
    else:
        min_x, min_y, max_x, max_y = 0.0, 0.0, 200.0, 100.0
    width, height = max_x - min_x, max_y - min_y
    svg = etree.Element(f"{{{SVG_NS}}}svg", nsmap={None: SVG_NS})
    svg.set("version", "1.1")
    svg.set("width", _n(width))
    svg.set("height", _n(height))
    svg.set("viewBox", f"{_n(min_x)} {_n(min_y)} {_n(width)} {_n(height)}")
    svg.set("font-family", FONT)
    svg.set("font-size", _n(FONT_SIZE))
    title = etree.SubElement(svg, f"{{{SVG_NS}}}title")
    title.text = machine.name or "FSC"
    defs = etree.SubElement(svg, f"{{{SVG_NS}}}defs")
    marker = etree.SubElement(defs, f"{{{SVG_NS}}}marker", id="arrow", viewBox="0 0 10 10",
                              refX="10", refY="5", markerWidth="8", markerHeight="8",
                              orient="auto-start-reverse")
    etree.SubElement(marker, f"{{{SVG_NS}}}path", d="M 0 0 L 10 5 L 0 10 z", fill="#333")
    etree.SubElement(svg, f"{{{SVG_NS}}}rect", x=_n(min_x), y=_n(min_y), width=_n(width),
                     height=_n(height), fill="white")

    states_layer = etree.SubElement(svg, f"{{{SVG_NS}}}g", id="states")
    for state in machine.all_states():  # document order: parents are drawn below children
        _draw_state(states_layer, state, boxes[state.id])
    _draw_initial(states_layer, machine.states, machine.initial, boxes)
    for state in machine.all_states():
        if state.is_composite:
            _draw_initial(states_layer, state.children, state.initial, boxes)

    edges_layer = etree.SubElement(svg, f"{{{SVG_NS}}}g", id="transitions")
    parallel: dict[tuple[str, str], int] = defaultdict(int)
    for source, t in machine.all_transitions():
        target = t.target if t.target is not None else source.id
        if target not in boxes:
            continue
        key = (min(source.id, target), max(source.id, target))
        _draw_transition(edges_layer, t, boxes[source.id], boxes[target], parallel[key],
                         source.id == target)
        parallel[key] += 1
    return etree.tostring(svg, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _n(value: float) -> str:
    """Numbers in the SVG: at most two decimals, no trailing zeros (deterministic output)."""
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def _draw_state(parent: etree._Element, state: State, box: Box) -> None:
    g = etree.SubElement(parent, f"{{{SVG_NS}}}g", {"class": "state", "id": f"state-{state.id}"})
    left, top = box.x - box.w / 2, box.y - box.h / 2
    etree.SubElement(g, f"{{{SVG_NS}}}rect", x=_n(left), y=_n(top), width=_n(box.w),
                     height=_n(box.h), rx="10", ry="10",
                     fill="#f4f7fb" if state.is_composite else "#dfeaf7",
                     stroke="#345", **{"stroke-width": "1.5"})
    if state.is_composite:
        name = etree.SubElement(g, f"{{{SVG_NS}}}text", x=_n(left + 10), y=_n(top + 20),
                                **{"font-weight": "bold"})
        name.text = state.id
        actions_y = top + 20 + LINE
        for action in state.actions:
            text = etree.SubElement(g, f"{{{SVG_NS}}}text", x=_n(left + 10), y=_n(actions_y),
                                    **{"font-style": "italic"})
            text.text = action.id
            actions_y += LINE
        return
    lines = 1 + len(state.actions)
    y = box.y - (lines - 1) * LINE / 2 + FONT_SIZE / 3
    name = etree.SubElement(g, f"{{{SVG_NS}}}text", x=_n(box.x), y=_n(y),
                            **{"text-anchor": "middle", "font-weight": "bold"})
    name.text = state.id
    for action in state.actions:
        y += LINE
        text = etree.SubElement(g, f"{{{SVG_NS}}}text", x=_n(box.x), y=_n(y),
                                **{"text-anchor": "middle", "font-style": "italic"})
        text.text = action.id


def _draw_initial(parent: etree._Element, states: list[State], initial: str | None,
                  boxes: dict[str, Box]) -> None:
    first = _initial_of(states, initial)
    if first is None:
        return
    box = boxes[first.id]
    cx, cy = box.x - box.w / 2 - 30, box.y - box.h / 2 - 20
    etree.SubElement(parent, f"{{{SVG_NS}}}circle", {"class": "initial"}, cx=_n(cx), cy=_n(cy),
                     r="6", fill="#222")
    end = _clip(box, (cx, cy))
    etree.SubElement(parent, f"{{{SVG_NS}}}line", x1=_n(cx), y1=_n(cy), x2=_n(end[0]),
                     y2=_n(end[1]), stroke="#222", **{"marker-end": "url(#arrow)"})


def _draw_transition(parent: etree._Element, t: Transition, source: Box, target: Box,
                     index: int, loop: bool) -> None:
    g = etree.SubElement(parent, f"{{{SVG_NS}}}g", {"class": "transition",
                                                     "id": f"transition-{t.id}"})
    style = {"fill": "none", "stroke": "#333", "stroke-width": "1.3",
             "marker-end": "url(#arrow)"}
    if t.target is None:
        style["stroke-dasharray"] = "5 3"
    if loop:
        # A loop on the right side of the box, one step further out per extra transition.
        r = 18 + 10 * index
        x0, y0 = source.x + source.w / 2, source.y - 10
        x1, y1 = source.x + source.w / 2, source.y + 10
        d = f"M {_n(x0)} {_n(y0)} C {_n(x0 + 3 * r)} {_n(y0 - r)} {_n(x1 + 3 * r)} " \
            f"{_n(y1 + r)} {_n(x1)} {_n(y1)}"
        label_at = (x0 + 2.4 * r, source.y)
        anchor = "start"
    else:
        start = _clip(source, (target.x, target.y))
        end = _clip(target, (source.x, source.y))
        mx, my = (start[0] + end[0]) / 2, (start[1] + end[1]) / 2
        length = math.hypot(end[0] - start[0], end[1] - start[1]) or 1.0
        # Transitions between the same two states bend apart (alternating sides).
        bend = 0 if index == 0 else 25 * ((index + 1) // 2) * (1 if index % 2 else -1)
        if index == 0 and target.y < source.y:
            bend = 20  # arrows pointing back up bend away from the ones pointing down
        nx, ny = -(end[1] - start[1]) / length, (end[0] - start[0]) / length
        cx, cy = mx + nx * bend * 2, my + ny * bend * 2
        d = f"M {_n(start[0])} {_n(start[1])} Q {_n(cx)} {_n(cy)} {_n(end[0])} {_n(end[1])}"
        label_at = (mx + nx * bend + 4, my + ny * bend - 4)
        anchor = "start"
    etree.SubElement(g, f"{{{SVG_NS}}}path", d=d, **style)
    label = etree.SubElement(g, f"{{{SVG_NS}}}text", x=_n(label_at[0]), y=_n(label_at[1]),
                             fill="#124", **{"font-size": "11", "text-anchor": anchor})
    label.text = edge_label(t)


# ---- PNG ------------------------------------------------------------------------------------


MAX_PNG_SIDE = 8192
"""Longest side of an exported PNG, in pixels."""
MAX_PNG_PIXELS = 24_000_000
"""Most pixels of an exported PNG (about 100 MB while it is drawn): one state far away
(40000, 40000) once made a 6.4 GB picture; a drawing larger than this is scaled down."""


def png_size(width: float, height: float, scale: float = 1.0) -> tuple[int, int]:
    """The pixel size of the PNG of a ``width`` x ``height`` drawing at ``scale``, scaled
    down (keeping its proportions) to at most MAX_PNG_SIDE a side and MAX_PNG_PIXELS."""
    width, height = width * scale, height * scale
    if not (math.isfinite(width) and math.isfinite(height)):
        raise FscError("the design's positions are too large to draw")
    fit = min(1.0, MAX_PNG_SIDE / max(width, 1.0), MAX_PNG_SIDE / max(height, 1.0),
              math.sqrt(MAX_PNG_PIXELS / max(width * height, 1.0)))
    if fit < 1.0:  # rounded down, so the bounds hold exactly
        return max(1, math.floor(width * fit)), max(1, math.floor(height * fit))
    return max(1, round(width)), max(1, round(height))
