"""What the behaviour importers (:mod:`fsc.io.xabsl`, :mod:`fsc.io.cabsl`) share: the result
of an import, the names they give, the spelling of the generated profile, and writing the
designs out laid out (docs/import.md)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from fsc.diagnostics import Diagnostic
from fsc.errors import DesignLoadError
from fsc.model import Machine, Note, State
from fsc.reserved import reserved_in


@dataclass
class BehaviourImport:
    """Designs (option name -> machine), the generated profile text and every diagnostic."""

    designs: dict[str, Machine]
    profile_name: str
    profile_text: str
    diagnostics: list[Diagnostic]
    # figures for reports: transitions (portable, all) and action arguments (mapped, all)
    portable_transitions: int = 0
    transitions: int = 0
    mapped_arguments: int = 0
    arguments: int = 0
    raw: dict[str, int] = field(default_factory=dict)  # construct -> times kept as raw code


def read_source(path: Path) -> str:
    """A behaviour file's text; a file that cannot be read is a DesignLoadError naming it."""
    try:
        return path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise DesignLoadError(f"cannot read {path}: {exc.strerror or exc}", file=str(path)) \
            from None


def mangle(name: str) -> str:
    """A source name as an FSC id: other characters ``_``, no leading digit, a name another
    back end reserves gets a trailing ``_`` (``raise`` -> ``raise_``)."""
    out = re.sub(r"[^A-Za-z0-9_]", "_", name.lstrip("@")).strip("_") or "x"
    if out[0].isdigit():
        out = "n" + out
    return out + "_" if reserved_in(out) else out


# keys of a field's table in a profile (and the ``.self`` of a value that is also a group):
# a part spelled like one gets a "_"
_SPEC_KEYS = {"type", "description", "default", "min", "max", "unit", "value", "self"}


def field_key(dotted: str) -> str:
    """A dotted source name as a profile field key (``motion.type`` -> ``motion.type_``)."""
    parts = [mangle(p) for p in dotted.split(".")]
    return ".".join(p + "_" if p in _SPEC_KEYS else p for p in parts)


def toml_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def keep_in_note(machine: Machine, owner: str, language: str, text: str, line: int | None,
                 title: str | None = None) -> None:
    """Keep source code the design has no place for in the note of ``owner`` (a state id,
    whose note is drawn beside it, or the option's name), titled ``LANGUAGE code not mapped
    (TITLE):`` (TITLE: the owner unless given), one ``LINE: TEXT`` per piece (a writer back
    to the language reads these lines)."""
    note_id = mangle(f"{owner}_{language.lower()}")
    found = next((n for n in machine.notes if n.id == note_id), None)
    if found is None:
        found = Note(note_id, f"{language} code not mapped ({title or owner}):")
        machine.notes.append(found)
    found.text += f"\n{line}: {text}" if line is not None else f"\n{text}"


def write_import(result: BehaviourImport, folder: Path) -> list[Path]:
    """Lay out each design, put its notes beside its states, and write it with the profile
    into ``folder``; the paths written, profile first."""
    from fsc.io.atomic import atomic_write
    from fsc.io.fsc_format import save_fsc

    folder.mkdir(parents=True, exist_ok=True)
    profile = folder / f"{result.profile_name}.platform.toml"
    atomic_write(profile, result.profile_text.encode("utf-8"))
    written = [profile]
    for name, machine in result.designs.items():
        lay_out(machine)
        path = folder / f"{name}.fsc"
        save_fsc(machine, path)
        written.append(path)
    return written


# the designer draws an included state as its sub-design in miniature and an atomic state as
# wide as its action lines: the layout leaves room for that
_INCLUDE_BOX = (260.0, 170.0)
_CHAR_W, _LINE_H, _TITLE_H = 7.0, 18.0, 40.0


def _box_size(state: State) -> tuple[float, float]:
    if state.src is not None:
        return _INCLUDE_BOX
    lines = [a.id + ("(" + ", ".join(f"{p.name}={p.expr}" for p in a.params) + ")"
                     if a.params else "") for a in state.actions]
    width = max([len(state.id) + 4] + [min(48, len(line)) for line in lines]) * _CHAR_W + 24
    return max(140.0, width), _TITLE_H + _LINE_H * len(lines)


def lay_out(machine: Machine) -> None:
    """The layered automatic layout with room for each box, then the notes to the right of
    the states, each beside the state it is about (``STATE_...`` ids) when there is room."""
    from fsc.layout import apply_layout, auto_layout

    for state in machine.states:
        state.w, state.h = _box_size(state)
    apply_layout(machine, auto_layout(machine))
    for state in machine.states:  # sizes of atomic states are the designer's to choose
        state.w = state.h = None
    right = max((s.x + _box_size(s)[0] / 2 for s in machine.states), default=0.0)
    top = min((s.y - _box_size(s)[1] / 2 for s in machine.states), default=0.0)
    y = top
    for n in machine.notes:
        lines = n.text.splitlines() or [""]
        n.w = min(520.0, max(200.0, 7.0 * max(len(line) for line in lines)))
        n.h = max(60.0, 16.0 * len(lines) + 16)
        owner = max((s for s in machine.states if n.id.startswith(s.id + "_")),
                    key=lambda s: len(s.id), default=None)
        n.x = right + 60 + n.w / 2
        # beside its state when there is room, else below the note before it
        n.y = max(owner.y, y + n.h / 2) if owner is not None else y + n.h / 2
        y = n.y + n.h / 2 + 20
