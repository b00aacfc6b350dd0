"""SPEC section 8 in generated C++: every hand-written golden trace of tests/data/behaviour
(time in state, action parameters, included designs, decide-act) comes out of the generated
program, with and without --explain. All cases are compiled into one program."""

from __future__ import annotations

import json

import pytest
from cpp_bundle import build_bundle, run_bundle

from helpers.behaviour import CASES

CPP_ACTIONS = {"robot.counter += 1": "robot.counter = robot.counter + 1;"}
"""What a case's action does to the robot, in C++ (the engine's bindings in Python)."""


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("behaviour")
    designs = [(case.flattened(), case.profile(), case.path) for case in CASES]
    bodies = [{a: CPP_ACTIONS[what] for a, what in case.actions.items() if what in CPP_ACTIONS}
              for case in CASES]
    binary, namespaces = build_bundle(designs, workdir, action_bodies=bodies)
    return binary, dict(zip((c.name for c in CASES), namespaces, strict=True))


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_generated_cpp_gives_the_golden_trace(bundle, case):
    binary, namespaces = bundle
    inputs = case.inputs()
    golden = case.golden()
    assert run_bundle(binary, namespaces[case.name], inputs, len(inputs)) == golden
    plain = [{k: v for k, v in line.items() if k != "checked"} for line in golden]
    got = run_bundle(binary, namespaces[case.name], inputs, len(inputs), explain=False)
    assert got == plain, json.dumps(got[:3])
