"""What the compiled step is made of: no design text but checked conditions, no flags, and
the paper's Figure 3 as printed runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsc.app import open_engine
from fsc.engine import Engine
from fsc.engine.compiler import generate
from fsc.model import Action, Constant, Machine, State, Transition

DATA = Path(__file__).resolve().parents[1] / "data"


def design() -> Machine:
    return Machine("Secret", constants=[Constant("limit", "2")], states=[
        State("AlphaState", actions=[Action("BetaAction")], transitions=[
            Transition("GammaT", "DeltaState", "robot.x > limit"),
        ]),
        State("DeltaState", transitions=[Transition("EpsilonT", "AlphaState")]),
    ])


@pytest.mark.parametrize("explain", [False, True])
@pytest.mark.parametrize("resume", [False, True])
@pytest.mark.parametrize("chain_limit", [0, 100])
def test_source_holds_no_design_text_but_the_translated_conditions(explain, resume,
                                                                   chain_limit):
    engine = Engine(design(), actions={"BetaAction": print})
    source = generate(engine.plan, engine._bound, explain=explain, resume=resume,
                      chain_limit=chain_limit).source
    for text in ("Alpha", "Beta", "Gamma", "Delta", "Epsilon", "Secret", "limit"):
        assert text not in source  # ids reach the code as values of globals, never as text
    assert "robot.x > 2" in source  # the condition, re-emitted by the translator


def test_plain_step_has_no_explain_or_per_site_code():
    engine = Engine(design(), actions={"BetaAction": print})
    plain = generate(engine.plan, engine._bound, explain=False, resume=False).source
    explained = generate(engine.plan, engine._bound, explain=True, resume=False).source
    assert "_k" not in plain and "_ck = _k" not in plain and "_fail(" not in plain
    assert plain.count("try:") == 1  # one try for the whole step
    assert "_k.append" in explained


def test_table_dispatch_beyond_the_chain_limit():
    engine = Engine(design())
    assert "_table" not in generate(engine.plan, {}, explain=False, resume=False).source
    assert "_table" in generate(engine.plan, {}, explain=False, resume=False,
                                chain_limit=1).source


def test_the_papers_figure_3_as_printed_runs():
    engine = open_engine(DATA / "figure3.fsc", explain=True)
    engine.robot.apply({"ballknown": True})
    record = engine.step_record()
    # BallKnownT has no target in the figure: taken, it leaves the state as it is.
    assert (record.state, record.transition, record.checked) == (
        "SearchBallState", "BallKnownT", (("BallKnownT", True),))
    assert engine.active_state == "SearchBallState"


def test_example_striker_runs_with_its_platform():
    engine = open_engine(Path(__file__).resolve().parents[2] / "examples" / "striker.fsc")
    assert engine.profile is not None and engine.profile.name == "soccer"
    engine.robot.apply({"ballknown": True, "ball.distance": 0.1})
    assert [engine.step() for _ in range(3)] == ["BallKnownT", "CloseEnoughT", None]
