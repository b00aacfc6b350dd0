"""The SPEC section 8 golden traces, written by hand: one behaviour spec for every back end.

Each case is a design in ``tests/data/behaviour/``, an inputs file and the trace every back end
must give for it (explain mode: ``checked`` included; Qt SCXML compares without it). A back
end's test runs each case and compares line by line::

    for case in CASES:
        machine = case.flattened()        # includes resolved: full ids, constants inlined
        records = my_backend(machine, case.profile(), case.inputs(), case.actions)
        assert records == case.golden()

``actions`` names what an action must do to the robot for the trace to come out (only
``params_after_action`` needs one): ``Bump`` adds 1 to ``robot.counter``. :data:`PYTHON_ACTIONS`
are the engine's bindings; other back ends write the same in their language.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fsc.includes import resolve_includes
from fsc.io.fsc_format import read_fsc
from fsc.model import Machine
from fsc.trace import read_inputs

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"


def _bump(robot) -> None:
    robot.counter = robot.counter + 1


PYTHON_ACTIONS = {"Bump": _bump}
"""Engine bindings by action id; every other action is only recorded."""


@dataclass(frozen=True)
class Case:
    name: str
    design: str
    inputs_file: str
    rule: str
    """The SPEC section 8 rule the trace shows."""
    actions: dict[str, str] = field(default_factory=dict)
    """Action id -> what it does to the robot (the others do nothing)."""

    @property
    def path(self) -> Path:
        return BEHAVIOUR / self.design

    @property
    def golden_path(self) -> Path:
        return BEHAVIOUR / f"{self.name}.golden.jsonl"

    def machine(self) -> Machine:
        return read_fsc(self.path).machine

    def profile(self):
        from fsc.app.design import design_profile

        profile, errors = design_profile(self.machine(), self.path)
        assert not errors, errors
        return profile

    def flattened(self) -> Machine:
        result = resolve_includes(self.machine(), self.path, profile=self.profile())
        assert result.diagnostics == [], result.diagnostics
        return result.machine

    def inputs(self) -> list[dict[str, Any]]:
        return read_inputs(BEHAVIOUR / self.inputs_file)

    def golden(self) -> list[dict[str, Any]]:
        text = self.golden_path.read_text(encoding="utf-8")
        return [json.loads(line) for line in text.splitlines() if line.strip()]

    def python_actions(self) -> dict:
        return {a: PYTHON_ACTIONS.get(a, _nothing) for a in self.actions} if self.actions \
            else {}


def _nothing(robot, **args) -> None:
    return None


CASES = [
    Case("entry_steps", "entry_steps.fsc", "entry_steps.inputs.jsonl",
         "act-decide: a transition taken in step k enters its target at k + 1"),
    Case("reentry", "reentry.fsc", "reentry.inputs.jsonl",
         "re-entering a state (self loop) resets its time"),
    Case("ancestor_time", "ancestor_time.fsc", "ancestor_time.inputs.jsonl",
         "an ancestor's transition reads the ancestor's time"),
    Case("at_time", "at_time.fsc", "at_time.inputs.jsonl",
         "no @time: now(k) = k * period (0.25)"),
    Case("at_time.timed", "at_time.fsc", "at_time.timed.inputs.jsonl",
         "@time given (one line without falls back to k * period)"),
    Case("params_declared", "params_declared.fsc", "params_declared.inputs.jsonl",
         "args in the profile's order, defaults filled in, int given for float is a float"),
    Case("params_after_action", "params_after_action.fsc", "params_after_action.inputs.jsonl",
         "parameters are evaluated just before their action, after an earlier one changed "
         "the robot", actions={"Bump": "robot.counter += 1", "Report": "nothing"}),
    Case("include_twice", "include_twice.fsc", "include_twice.inputs.jsonl",
         "one file included twice, with and without a constant override"),
    Case("nested_outer", "nested_outer.fsc", "nested_outer.inputs.jsonl",
         "includes nested two deep: full ids joined recursively"),
    Case("decide_act", "decide_act.fsc", "decide_act.inputs.jsonl",
         "decide-act: step 0 decides before any action; the actions are the new state's"),
    Case("decide_act_targetless", "decide_act_targetless.fsc",
         "decide_act_targetless.inputs.jsonl",
         "decide-act with a targetless transition: state and entry step kept"),
]
