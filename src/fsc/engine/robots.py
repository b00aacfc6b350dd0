"""How conditions read a robot: attribute robots as they are, dicts through a view.

Compiled conditions read ``robot.a.b``. An object with attributes (nested objects) is used
directly, so it pays nothing; a dict (nested dicts) is wrapped in a live read-only view whose
attribute reads are key reads, so a dict the host keeps updating is seen as it changes.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fsc.trace import UnsetFieldError


class DictView:
    """Attribute access over a (nested) mapping; a missing key names the dotted field."""

    __slots__ = ("_data", "_path")

    def __init__(self, data: Mapping[str, Any], path: str = "") -> None:
        self._data = data
        self._path = path

    def __getattr__(self, name: str) -> Any:
        try:
            value = self._data[name]
        except KeyError:
            raise UnsetFieldError(self._path + name) from None
        if isinstance(value, Mapping):
            return DictView(value, f"{self._path}{name}.")
        return value

    def __repr__(self) -> str:
        return f"DictView({self._data!r})"


def condition_view(robot: Any) -> Any:
    """What the compiled conditions read for ``robot``."""
    return DictView(robot) if isinstance(robot, Mapping) else robot
