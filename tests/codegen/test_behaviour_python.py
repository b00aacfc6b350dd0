"""SPEC section 8 in generated Python: every hand-written golden trace of tests/data/behaviour
(time in state, action parameters, included designs, decide-act) comes out of the generated
module, in explain mode and from the plain step."""

from __future__ import annotations

import pytest

from fsc.codegen import generate
from fsc.codegen.backends import load_python_controller
from helpers.behaviour import CASES


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_generated_python_gives_the_golden_trace(tmp_path, case):
    result = generate(case.flattened(), "python", tmp_path / "out", profile=case.profile(),
                      design_path=case.path)
    controller_class, actions = load_python_controller(result)
    for action, function in case.python_actions().items():
        setattr(actions, action, function)
    golden = case.golden()
    assert controller_class(actions).run(case.inputs(), explain=True) == golden
    plain = [{k: v for k, v in line.items() if k != "checked"} for line in golden]
    assert controller_class(actions).run(case.inputs()) == plain
