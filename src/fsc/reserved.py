"""Words no robot field, constant or function may be named, because a back end cannot say them.

Conditions are translated to Python, C++ and ECMAScript; a name that is a keyword in any of
them (``robot.class``, ``robot.new``, a constant ``int``) would make generated code that does
not compile, so it is refused where the name is written (the condition or the profile), with a
clear message, instead of failing later in one back end only.
"""

from __future__ import annotations

import keyword

CPP_KEYWORDS: frozenset[str] = frozenset("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not not_eq
nullptr operator or or_eq private protected public register reinterpret_cast requires return
short signed sizeof static static_assert static_cast struct switch template this thread_local
throw true try typedef typeid typename union unsigned using virtual void volatile wchar_t while
xor xor_eq
""".split())
"""The keywords of C++17 and C++20 (alternative operator spellings included)."""
_ECMASCRIPT = """
break case catch class const continue debugger default delete do else enum export extends false
finally for function if import in instanceof new null return super switch this throw true try
typeof var void while with yield let static implements interface package private protected
public await
"""

RESERVED_WORDS: frozenset[str] = frozenset(
    set(keyword.kwlist) | CPP_KEYWORDS | set(_ECMASCRIPT.split())
)


def reserved_in(name: str) -> str | None:
    """The language that reserves ``name`` (for the message), or None when it is free."""
    if keyword.iskeyword(name):
        return "Python"
    if name in CPP_KEYWORDS:
        return "C++"
    if name in _ECMASCRIPT.split():
        return "ECMAScript"
    return None


ROBOT_ATTRIBUTES: frozenset[str] = frozenset({"apply", "set", "for_profile"})
"""Names the robot object itself uses (``fsc.trace.InputRobot`` and the generated Python
runtime's ``Robot``: ``robot.apply(line)``, ``robot.set(name, value)``). A field of that name
would hide the method, or a condition reading it would read the method: no top-level field,
input or condition may use them."""
