"""The engine gives exactly the hand-written SPEC section 8 traces (tests/helpers/behaviour.py):
entry steps, re-entry, an ancestor's time, @time given and not, parameters, includes,
decide-act."""

import pytest

from fsc.engine import Engine
from helpers.behaviour import CASES


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_engine_gives_the_golden_trace(case):
    engine = Engine(case.flattened(), profile=case.profile(), explain=True,
                    actions=case.python_actions() or None, file=str(case.path))
    records = engine.run(inputs=case.inputs())
    assert [r.to_json_dict() for r in records] == case.golden()


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_plain_step_agrees_with_explain_mode(case):
    engine = Engine(case.flattened(), profile=case.profile(),
                    actions=case.python_actions() or None)
    records = engine.run(inputs=case.inputs())
    golden = case.golden()
    for line in golden:
        del line["checked"]
    assert [r.to_json_dict() for r in records] == golden
