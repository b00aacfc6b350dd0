"""Compile generated CABSL options with g++ -fsyntax-only, as the robot framework would include
them: every option of a behaviour becomes a member function of one behaviour class (CABSL's
way), next to stand-ins for what the options read and call, declared from the platform profile
(representations from the fields' C++ spellings, enum values from the constants', the options
and outputs the behaviour calls from the actions'). The macros are tests/data/codegen/cabsl/
MiniCabsl.h, a minimal stand-in for CABSL's Cabsl.h written for these tests."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from fsc.codegen.cabsl import ASSIGNMENT, CPP_SPELLING, OPTION_CALL

MINI = Path(__file__).parents[1] / "data" / "codegen" / "cabsl"
CTYPES = {"bool": "bool", "int": "int", "float": "float", "dynamic": "float"}


STRIKER_STUBS = (
    "  struct Turn_Args { float speed; };\n  void Turn(const Turn_Args& = {}) {}\n"
    "  struct LookAt_Args { float x; float y; };\n  void LookAt(const LookAt_Args& = {}) {}\n"
    "  void Wave() {}\n  void Stand() {}\n"
    "  struct Strike_Args { int power; };\n  void Strike(const Strike_Args& = {}) {}\n")
"""The actions tests/data/codegen/cabsl/striker.fsc and kick.fsc run, declared as options of
the framework (no profile names them)."""
STRIKER_FIELDS = {"ball.seen", "ball.distance", "ball.x", "ball.y", "foot.contact"}


def _member(tree: dict, spelling: str, ctype: str) -> None:
    parts = re.split(r"\.|->", spelling)
    for part in parts[:-1]:
        tree = tree.setdefault(part, {})
    tree.setdefault(parts[-1], ctype)


def _declare(tree: dict, indent: str) -> list[str]:
    out = []
    for name, value in sorted(tree.items()):
        if isinstance(value, dict):
            out.append(f"{indent}struct {{")
            out += _declare(value, indent + "  ")
            out.append(f"{indent}}} {name};")
        elif name.endswith("()"):
            out.append(f"{indent}{value} {name[:-2]}() const {{ return {{}}; }}")
        else:
            out.append(f"{indent}{value} {name}{{}};")
    return out


def prelude(profile, options: set[str], fields: set[str]) -> str:
    """The behaviour class's members an option of ``profile`` may read or call (``fields``:
    dotted names the designs read without a profile)."""
    tree: dict = {}
    scoped: dict[str, list[str]] = {}
    calls: dict[str, list[tuple[str, str]]] = {}
    for name in fields:
        _member(tree, name, "float")
    if profile is not None:
        for name, f in profile.fields.items():
            spelling = f.description if CPP_SPELLING.match(f.description or "") else name
            _member(tree, spelling, CTYPES.get(f.type, "float"))
        for name, c in profile.constants.items():
            spelling = c.description if CPP_SPELLING.match(c.description or "") else name
            scope, _, value = spelling.rpartition("::")
            if scope:
                scoped.setdefault(scope, []).append(value)
        for name, decl in profile.actions.items():
            params = [(p, CTYPES.get(d.type, "float")) for p, d in decl.params.items()]
            assignment = ASSIGNMENT.match(decl.description or "")
            if assignment:
                _member(tree, assignment.group(1), params[0][1] if params else "float")
                continue
            called = OPTION_CALL.match(decl.description or "")
            calls[called.group(1) if called else name] = params
    lines = _declare(tree, "  ")
    for scope, values in sorted(scoped.items()):
        lines.append(f"  struct {scope} {{")
        lines += [f"    static constexpr int {v} = {i};" for i, v in enumerate(values)]
        lines.append("  };")
    for name, params in sorted(calls.items()):
        if name in options:
            continue  # an option of this behaviour: generated itself
        # no member initialisers: GCC cannot use them in a default argument of the
        # enclosing class before its end
        members = " ".join(f"{t} {p};" for p, t in params)
        lines.append(f"  struct {name}_Args {{ {members} }};")
        lines.append(f"  void {name}([[maybe_unused]] const {name}_Args& a = {{}}) {{}}")
    return "\n".join(lines)


def syntax_check(options: dict[str, str], profile, workdir: Path, fields=()
                 ) -> subprocess.CompletedProcess:
    """g++ -fsyntax-only of one behaviour class holding ``options`` (name -> generated text)."""
    workdir.mkdir(parents=True, exist_ok=True)
    for name, text in options.items():
        (workdir / f"{name}.h").write_text(text, encoding="utf-8")
    body = "\n".join(f'#include "{name}.h"' for name in options)
    source = (f'#include "MiniCabsl.h"\n\nclass Behavior {{\n public:\n'
              f"{prelude(profile, set(options), set(fields))}\n\n{body}\n}};\n")
    (workdir / "behavior.cpp").write_text(source, encoding="utf-8")
    return subprocess.run(
        # (labels: the states nobody jumps to; field initialisers: CABSL's argument structs
        # have defaults for the arguments a call leaves out, these stand-ins do not)
        ["g++", "-std=c++20", "-fsyntax-only", "-Wall", "-Wextra", "-Werror",
         "-Wno-unused-label", "-Wno-missing-field-initializers", f"-I{MINI}", f"-I{workdir}",
         "behavior.cpp"],
        cwd=workdir, capture_output=True, text=True, timeout=120)
