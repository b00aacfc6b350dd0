"""Binding the design's action ids to Python callables.

An action is a callable that receives the robot, once per planner step in which its state is
active::

    actions = ActionRegistry()

    @actions.action                 # the function name is the action id
    def Kick(robot): ...

    @actions.action("GoToPose")     # or name it
    def go_to_pose(robot): ...

A plain mapping ``{"Kick": kick, ...}`` works wherever a registry does.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Any, overload

from fsc.model import require_identifier

Action = Callable[[Any], Any]


class ActionRegistry(Mapping[str, Action]):
    """A mapping from action id to callable, filled with a decorator or from a mapping."""

    def __init__(self, actions: Mapping[str, Action] | None = None) -> None:
        self._actions: dict[str, Action] = {}
        for action_id, function in (actions or {}).items():
            self.register(action_id, function)

    def register(self, action_id: str, function: Action) -> Action:
        require_identifier(action_id, "action id")
        if not callable(function):
            raise TypeError(f"action {action_id!r}: {function!r} is not callable")
        self._actions[action_id] = function
        return function

    @overload
    def action(self, target: Action) -> Action: ...
    @overload
    def action(self, target: str) -> Callable[[Action], Action]: ...

    def action(self, target):
        """Decorator: ``@registry.action`` (id = function name) or ``@registry.action("Id")``."""
        if callable(target):
            return self.register(target.__name__, target)

        def decorate(function: Action) -> Action:
            return self.register(target, function)

        return decorate

    def __getitem__(self, action_id: str) -> Action:
        return self._actions[action_id]

    def __iter__(self) -> Iterator[str]:
        return iter(self._actions)

    def __len__(self) -> int:
        return len(self._actions)

    def __repr__(self) -> str:
        return f"ActionRegistry({sorted(self._actions)})"
