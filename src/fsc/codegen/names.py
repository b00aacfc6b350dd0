"""Turning design ids into names of the target language.

Ids are identifiers (SPEC section 1), but some identifiers are keywords of a target language
(``class``, ``if``) or reserved there (C++ names with a double underscore, or an underscore and
a capital at the start). Those are changed (``class_``, ``x_u_y``, ``u_Z``), with a number added
if that meets another id.
Traces always show the id itself, so the mapping is invisible outside the generated code.
"""

from __future__ import annotations

import keyword
import re
import unicodedata
from collections.abc import Iterable

from fsc.reserved import CPP_KEYWORDS as LANGUAGE_CPP_KEYWORDS

# The language's keywords, and names the generated code or its toolchain claims as well.
CPP_KEYWORDS = LANGUAGE_CPP_KEYWORDS | {"final", "override", "main", "NULL"}

CPP_MEMBERS = frozenset({"actions", "select", "id", "index", "target_leaf", "condition",
                         "check", "take", "robot_type", "name", "dispatch", "leaf_info",
                         "transition_id", "initial_leaf", "leaf_count", "transition_count",
                         "std"})  # conditions call std:: unqualified
"""Members of the generated classes: a class may not be called like one of its members."""

PYTHON_KEYWORDS = frozenset(keyword.kwlist) | frozenset(keyword.softkwlist) | {"None", "True",
                                                                               "False"}

PARAMETER_NAMES = frozenset({"robot"})
"""Taken in an action's parameter list by the generated code itself: the robot comes first."""


def _mangle(name: str, language: str, reserved: frozenset[str] = frozenset()) -> str:
    name = name.replace(".", "_")  # a full id of an included state (SPEC section 8.3)
    if language == "cpp":
        while "__" in name:  # any double underscore is reserved in C++
            name = name.replace("__", "_u_")
        if re.match(r"_[A-Z]", name):  # so is an underscore and a capital at the start
            name = "u" + name
        return name + "_" if name in CPP_KEYWORDS or name in CPP_MEMBERS or name in reserved \
            else name
    return name + "_" if name in PYTHON_KEYWORDS or name in reserved else name


def target_names(ids: list[str], language: str, what: str) -> dict[str, str]:
    """id -> name in ``language`` for a list of ids of one kind (states, transitions, ...,
    ``"parameter"``: of one action); a mangled name that meets another id gets a number
    (deterministic: document order)."""
    reserved = PARAMETER_NAMES if what == "parameter" else frozenset()
    taken = set(ids)
    names: dict[str, str] = {}
    for ident in ids:
        name = _mangle(ident, language, reserved)
        if name != ident:
            base, k = name, 2
            while name in taken:
                name, k = f"{base}{k}", k + 1
            taken.add(name)
        names[ident] = name
    return names


def snake(text: str) -> str:
    """``StrikerFSC`` -> ``striker_fsc``: namespaces and program names."""
    text = re.sub(r"[^A-Za-z0-9_]", "_", text)
    text = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", text)
    text = re.sub(r"_+", "_", text).strip("_").lower()
    if not text or text[0].isdigit():
        text = "fsc_" + text
    return text


MAKE_FILES = frozenset({"makefile", "gnumakefile"})
"""Names make reads as its rules (a program called ``makefile`` would break the next build)."""


def program_name(machine_name: str, fallback: str, taken: Iterable[str]) -> str:
    """The program's file name (the C++ binary, ``PROGRAM_controller.py``): the machine's name
    in snake case, its letters folded to ASCII (``Señal`` -> ``senal``); a name with none left
    (``Стратег``) takes ``fallback`` (the design file's stem), else ``controller``. It never
    meets a file or folder the generator writes itself (``taken``, compared as a
    case-insensitive file system would) or a make file, and is at most 64 characters."""
    reserved = {name.lower() for name in taken} | MAKE_FILES
    for candidate in (machine_name, fallback, "controller"):
        folded = unicodedata.normalize("NFKD", candidate).encode("ascii", "ignore").decode()
        if re.search(r"[A-Za-z]", folded):
            name = snake(folded)[:64].rstrip("_")
            break
    else:  # unreachable: "controller" has letters
        name = "controller"
    while name.lower() in reserved:
        name = f"{name}_program"[:64] if len(name) < 56 else f"{name[:50]}_program"
    return name
