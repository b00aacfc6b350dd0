"""Fuzz smoke test: every reader of someone else's file answers with its own error, never a
crash (exit 3), on mutated real files and on arbitrary input.

A fixed, deterministic budget (``derandomize``: the same examples on every CI run, no example
database; 200 examples a reader) keeps the whole module near 10 s on an idle machine; a longer
local hunt raises ``FSC_FUZZ_EXAMPLES``. Covered: the ``.fsc`` reader and the checker (without a
platform and against the soccer profile), SCXML import, the condition language (analysis and
translation), platform profiles, inputs lines.
"""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fsc.checker import check
from fsc.conditions import (
    ConditionContext,
    ConditionError,
    analyse_condition,
    to_cpp,
    to_python,
)
from fsc.errors import DesignLoadError, FscError
from fsc.io.fsc_format import read_fsc_bytes
from fsc.io.scxml import export_scxml, import_scxml_bytes
from fsc.platform import load_profile
from fsc.platform.profile import ProfileError, parse_profile
from fsc.trace import InputRobot, TraceError, read_inputs

REPO = Path(__file__).parents[2]
DESIGNS = sorted((REPO / "tests" / "data").glob("*.fsc")) + [REPO / "examples" / "striker.fsc"]
SEEDS = [p.read_bytes() for p in DESIGNS]
SCXML_SEEDS = []
for _seed in SEEDS:
    try:
        SCXML_SEEDS.append(export_scxml(read_fsc_bytes(_seed).machine))
    except FscError:
        pass
PROFILE_SEEDS = [p.read_text("utf-8") for p in
                 sorted((REPO / "src" / "fsc" / "platform" / "profiles").glob("*.toml"))] + \
    [(REPO / "tests" / "data" / "linebot.platform.toml").read_text("utf-8")]
CONDITIONS = ["robot.ballknown && robot.ball.distance < threshold", "!(a || b) == (1 + 2 * 3)",
              "if (robot.x > 1) return true;", "abs(robot.x - 0.5) >= min(1, 2) % 3",
              "not robot.a and robot.b or true"]

BUDGET = settings(max_examples=int(os.environ.get("FSC_FUZZ_EXAMPLES", "200")),
                  deadline=None, derandomize=True, database=None,
                  suppress_health_check=list(HealthCheck))

TOKENS = st.sampled_from([b"<", b">", b"</state>", b"<state id='x'>", b"&", b"&amp;", b'"',
                          b"<![CDATA[", b"<!DOCTYPE x [<!ENTITY e 'x'>]>", b"&e;", b"\xff",
                          b"\x00", b"<?xml version='1.0'?>", b"cond=\"((((\"", b"\n",
                          b"<transition/>", b"<datamodel><data id='a' expr='1e999'/>",
                          b'x="nan"', b"<scxml>", b"\xef\xbb\xbf"])


@st.composite
def mutated(draw, seeds: list[bytes]) -> bytes:
    """A real file with a few cuts, repeats and insertions of XML-ish tokens or bytes."""
    data = bytearray(draw(st.sampled_from(seeds)))
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(data)))
        kind = draw(st.integers(0, 3))
        if kind == 0:
            data[at:at + draw(st.integers(1, 40))] = b""
        elif kind == 1:
            data[at:at] = draw(TOKENS)
        elif kind == 2:
            data[at:at] = draw(st.binary(max_size=8))
        else:
            piece = data[at:at + draw(st.integers(1, 200))]
            data[at:at] = piece * draw(st.integers(1, 3))
    return bytes(data)


SOCCER = load_profile("soccer")


def read_and_check(data: bytes, reader) -> None:
    try:
        loaded = reader(data, "fuzz.fsc")
    except DesignLoadError:
        return
    for profile in (None, SOCCER):  # syntax only, and typed against a platform
        for diagnostic in check(loaded.machine, profile=profile, file="fuzz.fsc"):
            diagnostic.format()


@BUDGET
@given(st.one_of(mutated(SEEDS), st.binary(max_size=300)))
def test_fsc_reader_and_checker(data):
    read_and_check(data, read_fsc_bytes)


@BUDGET
@given(st.one_of(mutated(SCXML_SEEDS), st.binary(max_size=300)))
def test_scxml_import(data):
    read_and_check(data, import_scxml_bytes)


@st.composite
def condition_text(draw) -> str:
    base = draw(st.sampled_from(CONDITIONS))
    pieces = st.sampled_from(["(", ")", "!", "&&", "||", "robot.", "_", "1e309", "9" * 25,
                              "abs(", ",", "==", "'", ";", "robot.__class__", "robot.apply",
                              "\n", "\x00", " ", "0x1", "01", ".5", "%", "/0"])
    text = list(base)
    for _ in range(draw(st.integers(0, 5))):
        at = draw(st.integers(0, len(text)))
        text[at:at] = draw(pieces)
    return "".join(text)


@BUDGET
@given(st.one_of(condition_text(), st.text(max_size=80)), st.sampled_from([None, "cpp"]))
def test_conditions(text, lang):
    analysis = analyse_condition(text, lang=lang)
    if analysis.kind == "expr" and analysis.ok and analysis.expr is not None:
        try:  # what the checker accepts translates, or says why not in its own words
            compile(to_python(analysis.expr, ConditionContext()), "<condition>", "eval")
            to_cpp(analysis.expr, ConditionContext())
        except ConditionError as exc:
            str(exc)


@BUDGET
@given(st.one_of(mutated([p.encode() for p in PROFILE_SEEDS]), st.binary(max_size=200)))
def test_profiles(data):
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return  # read_profile refuses it before parsing (cannot read: not UTF-8)
    try:
        parse_profile(text)
    except ProfileError as exc:
        str(exc)


JSON_PIECES = st.sampled_from(['{"a": 1}', '{"ball": {"distance": 0.5}}', '{"go": true}',
                               '{"@time": 0.1, "x": 2}', "[", "]", "{", "}", '"', ":", ",",
                               "1e999", "NaN", '{"apply": 1}', '{"_x": 1}', "\n", "null",
                               '{"a.b": "s"}', '{"a": {"b": {"c": {}}}}'])


@BUDGET
@given(st.lists(JSON_PIECES, max_size=12), st.integers(0, 1200))
def test_inputs(tmp_path_factory, pieces, depth):
    path = tmp_path_factory.mktemp("inputs") / "in.jsonl"
    path.write_text("".join(pieces) + "\n" + '{"a": ' * depth + "1" + "}" * depth + "\n",
                    encoding="utf-8")
    try:
        lines = read_inputs(path)
    except TraceError as exc:
        str(exc)
        return
    robot = InputRobot()
    for line in lines:
        try:
            robot.apply({k: v for k, v in line.items() if not k.startswith("@")})
        except ValueError:
            pass
