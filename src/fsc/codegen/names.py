"""Turning design ids into names of the target language.

Ids are identifiers (SPEC section 1), but some identifiers are keywords of a target language
(``class``, ``if``) or reserved there (C++ names with a double underscore). Those get a trailing
underscore; when that collides with another id, generation is refused with a clear message.
Traces always show the id itself, so the mapping is invisible outside the generated code.
"""

from __future__ import annotations

import keyword
import re

CPP_KEYWORDS = frozenset("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not not_eq
nullptr operator or or_eq private protected public register reinterpret_cast requires return
short signed sizeof static static_assert static_cast struct switch template this thread_local
throw true try typedef typeid typename union unsigned using virtual void volatile wchar_t while
xor xor_eq final override main NULL
""".split())

PYTHON_KEYWORDS = frozenset(keyword.kwlist) | frozenset(keyword.softkwlist) | {"None", "True",
                                                                               "False"}

_RESERVED_CPP = re.compile(r"__|_[A-Z]")


def _needs_mangling(name: str, language: str) -> bool:
    if language == "cpp":
        return name in CPP_KEYWORDS or bool(_RESERVED_CPP.match(name)) or "__" in name
    return name in PYTHON_KEYWORDS


def target_names(ids: list[str], language: str, what: str) -> dict[str, str]:
    """id -> name in ``language`` for a list of ids of one kind (states, transitions, ...)."""
    from fsc.codegen.targets import CodegenError

    taken = set(ids)
    names: dict[str, str] = {}
    for ident in ids:
        name = ident
        if _needs_mangling(ident, language):
            name = ident.replace("__", "_u_") + "_"
            if name in taken or _needs_mangling(name, language):
                raise CodegenError(
                    f"{what} id {ident!r} is a reserved word of the {language} target and "
                    f"{name!r} is taken too: rename it")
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
