"""Replaying a saved test on a design and finding the first step that differs.

The replay is the Run panel's own loop (:class:`fsc.run.session.RunSession` over the recorded
inputs, explain mode on), so a test passes exactly when the designer would show the same run.
Before it, a test is refused when it cannot say anything about this design: recorded on
another design (its name), for another platform, on a version whose states or transitions this
one does not have (renamed or removed: ``fsc diff`` says which), or without inputs.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from fsc.model import Machine
from fsc.regression.testfile import COMPARED, RecordedTest
from fsc.trace import StepRecord

PASSED, FAILED, REFUSED = "passed", "failed", "refused"


@dataclass(frozen=True)
class Mismatch:
    part: str
    """``state``, ``active``, ``actions``, ``args`` or ``transition``."""
    expected: Any
    actual: Any

    def words(self) -> str:
        return f"{self.part}: expected {_show(self.expected)}, got {_show(self.actual)}"


@dataclass
class TestOutcome:
    __test__ = False  # not a pytest test class

    test: RecordedTest
    status: str
    step: int | None = None
    """The first step that differs (or that failed to run); None when passed or refused."""
    mismatches: list[Mismatch] = field(default_factory=list)
    reason: str | None = None
    """Why it was refused, or the error that stopped the replay."""
    records: list[StepRecord] = field(default_factory=list)
    """The replayed steps, with the conditions checked in each."""
    seconds: float = 0.0
    reads: dict[str, list[str]] = field(default_factory=dict)
    """Transition id -> the robot fields its condition reads (what the explanation shows)."""

    @property
    def passed(self) -> bool:
        return self.status == PASSED

    def message(self) -> str:
        """One line: what went wrong, where."""
        if self.status == PASSED:
            return f"passed ({len(self.records)} steps)"
        if self.status == REFUSED:
            return f"refused: {self.reason}"
        if self.reason is not None:
            return f"step {self.step}: {self.reason}"
        return f"step {self.step}: " + "; ".join(m.words() for m in self.mismatches)

    def explain_lines(self, context: int = 3) -> list[str]:
        """The replayed steps around the first difference (``>`` marks it), with the
        conditions checked, the inputs and, at the difference, what was recorded."""
        if self.step is None:
            return []
        lines = []
        first = max(0, self.step - context)
        robot: dict[str, Any] = {}
        for k in range(min(len(self.records), self.step + context + 1)):
            if k < len(self.test.steps):
                robot.update(self.test.steps[k].inputs)
            if k < first:
                continue
            mark = ">" if k == self.step else " "
            record = self.records[k].to_json_dict()
            read = [f for tid, _ in record.get("checked") or () for f in self.reads.get(tid, ())]
            shown = {f: robot[f] for f in dict.fromkeys(read) if f in robot}
            lines.append(f"{mark} step {k}: {_step_text(record)}"
                         + (f"  robot {_inputs_text(shown)}" if shown else ""))
            if k == self.step and k < len(self.test.steps):
                lines.append(f"  recorded: {_step_text(self.test.steps[k].record)}")
        return lines


def _show(value: Any) -> str:
    if value is None:
        return "none"
    if isinstance(value, list):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}={_show(v)}" for k, v in value.items()) + "}"
    if isinstance(value, bool):
        return str(value).lower()
    return str(value)


def _step_text(record: dict[str, Any]) -> str:
    text = f"{record.get('state')} [{', '.join(record.get('actions') or [])}]"
    args = record.get("args")
    if args and any(args):
        text += f" args {_show(args)}"
    checked = record.get("checked")
    if checked:
        text += " checked " + ", ".join(f"{t}={_show(v)}" for t, v in checked)
    return text + f" -> {record.get('transition') or 'none'}"


def _inputs_text(inputs: dict[str, Any]) -> str:
    return ", ".join(f"{k}={_short(v)}" for k, v in inputs.items())


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return _show(value)


def condition_fields(machine: Machine) -> dict[str, list[str]]:
    """Transition id -> the robot fields (dotted, without ``robot.``) its condition reads."""
    from fsc.conditions import analyse_condition
    from fsc.conditions.nodes import Name, walk

    reads = {}
    for _, t in machine.all_transitions():
        analysis = analyse_condition(t.cond, lang=t.lang)
        if analysis.expr is not None:
            reads[t.id] = list(dict.fromkeys(
                node.field for node in walk(analysis.expr)
                if isinstance(node, Name) and node.is_robot))
    return reads


def refusal(test: RecordedTest, machine: Machine) -> str | None:
    """Why ``test`` cannot be replayed on ``machine`` (None: it can)."""
    if test.design is not None and test.design != machine.name:
        return (f"recorded on the design {test.design!r}, not on {machine.name!r}: "
                "a test of another design")
    if test.platform is not None and machine.platform is not None \
            and test.platform != machine.platform:
        return f"recorded for the platform {test.platform!r}, and this design is for " \
               f"{machine.platform!r}"
    if not test.has_inputs:
        return ("the trace carries no inputs, so it cannot be replayed: save it as a test "
                "(fsc run --save-test, or Save as test in the designer's Run panel)")
    states, transitions = machine.state_ids(), machine.transition_ids()
    missing_states: set[str] = set()
    missing_transitions: set[str] = set()
    for step in test.steps:
        record = step.record
        missing_states.update(s for s in [record["state"], *record["active"]]
                              if s not in states)
        if record["transition"] is not None and record["transition"] not in transitions:
            missing_transitions.add(record["transition"])
    if missing_states or missing_transitions:
        parts = []
        if missing_states:
            parts.append("state(s) " + ", ".join(sorted(missing_states)))
        if missing_transitions:
            parts.append("transition(s) " + ", ".join(sorted(missing_transitions)))
        return ("recorded on another version of the design: it names "
                + " and ".join(parts) + " that this design does not have "
                "(renamed or removed? fsc diff shows what changed; record the test again)")
    return None


def _normal(part: str, record: dict[str, Any]) -> Any:
    if part == "args":  # no "args": every action of the step ran without parameters
        return record.get("args") or [{} for _ in record.get("actions", [])]
    return record.get(part)


def compare(expected: dict[str, Any], actual: dict[str, Any]) -> list[Mismatch]:
    """What differs between a recorded and a replayed record, in COMPARED order."""
    found = []
    for part in COMPARED:
        e, a = _normal(part, expected), _normal(part, actual)
        if e != a:
            found.append(Mismatch(part, e, a))
    return found


def replay(test: RecordedTest, machine: Machine, profile: Any = None, *,
           file: str | None = None, after: int = 3) -> TestOutcome:
    """Run ``test``'s inputs on the design and compare every step (see the module); after
    the first difference, ``after`` more steps are replayed for the explanation."""
    from fsc.run.session import RunBlocked, RunSession
    from fsc.run.sources import RecordedSource

    started = time.perf_counter()
    why = refusal(test, machine)
    if why is not None:
        return TestOutcome(test, REFUSED, reason=why)
    source = RecordedSource(test.path, lines=test.input_lines())
    outcome = TestOutcome(test, PASSED, reads=condition_fields(machine))
    try:
        session = RunSession(machine, profile, source, file=file, explain=True)
    except RunBlocked as exc:
        outcome.status, outcome.step, outcome.reason = FAILED, 0, f"the design cannot run: {exc}"
        return outcome
    try:
        for k, recorded in enumerate(test.steps):
            try:
                record = session.step().record
            except RunBlocked as exc:
                outcome.status, outcome.step = FAILED, k
                outcome.reason = f"the step failed: {exc}"
                break
            assert record is not None, "one input line per recorded step"
            outcome.records.append(record)
            mismatches = compare(recorded.record, record.to_json_dict())
            if mismatches and outcome.step is None:
                outcome.status, outcome.step, outcome.mismatches = FAILED, k, mismatches
            if outcome.step is not None and k >= outcome.step + after:
                break  # a few steps past the difference, for the explanation
    finally:
        session.close()
    outcome.seconds = time.perf_counter() - started
    return outcome
