"""How messages quote a value from someone's file: as ``repr`` would, cut when long.

An error line that echoes a whole bad value can be megabytes long (a 10 MB string in an
inputs line); every message that quotes a value from a design, a profile or an inputs file
goes through :func:`brief`, so one error is one readable line.
"""

from __future__ import annotations

import reprlib
from typing import Any

_REPR = reprlib.Repr()  # Python 3.11 takes no settings in the constructor
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple = 3, 6, 6, 6
_REPR.maxstring, _REPR.maxlong, _REPR.maxother = 60, 40, 60


def brief(value: Any) -> str:
    """``repr(value)`` with long strings, numbers and containers cut (``'abc...xyz'``)."""
    return _REPR.repr(value)
