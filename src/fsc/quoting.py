"""How messages quote a value from someone's file: as ``repr`` would, cut when long.

An error line that echoes a whole bad value can be megabytes long (a 10 MB string in an
inputs line); every message that quotes a value from a design, a profile or an inputs file
goes through :func:`brief`, so one error is one readable line.
"""

from __future__ import annotations

import re
import reprlib
from typing import Any

_REPR = reprlib.Repr()  # Python 3.11 takes no settings in the constructor
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple = 3, 6, 6, 6
_REPR.maxstring, _REPR.maxlong, _REPR.maxother = 60, 40, 60


def brief(value: Any) -> str:
    """``repr(value)`` with long strings, numbers and containers cut (``'abc...xyz'``)."""
    return _REPR.repr(value)


_LONG_QUOTED = re.compile(r"'([^'\s]{61,})'|\"([^\"\s]{61,})\"")
_LONG_WORD = re.compile(r"\S{121,}")


def shorten(message: str) -> str:
    """``message`` with every quoted word over 60 characters and every unbroken run over 120
    cut in the middle: the last defence for messages that quote an id or a value whole (a
    1 MB id made a 1 MB error line)."""
    def cut(text: str, keep: int) -> str:
        return f"{text[:keep]}...{text[-keep:]}"

    message = _LONG_QUOTED.sub(lambda m: (f"'{cut(m[1], 28)}'" if m[1] is not None
                                          else f'"{cut(m[2], 28)}"'), message)
    return _LONG_WORD.sub(lambda m: cut(m[0], 56), message)
