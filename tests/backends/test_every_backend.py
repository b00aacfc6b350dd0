"""One behaviour spec, every back end (StateSmith style): each design of tests/data and
examples/ runs on its inputs file through the Python engine, the generated Python program
(``fsc.codegen.backends.run_backend``), the generated C++ program and Qt SCXML running the
exported document; all four must print the same SPEC section 7 trace (``checked`` included,
except on Qt SCXML, which does not report the conditions it evaluates).

The hand-made designs of tests/data that exercise SPEC section 2's corners (deep_nesting,
arithmetic, override) also carry a trace written by hand, ``NAME.golden.jsonl``, and the
engine must give exactly that. A second run feeds every design seeded random inputs built from
its fields' types. All C++ designs are compiled into one program (tests/codegen/cpp_bundle.py).

Then the places where back ends disagreed, each fixed and kept as a test (an initial that is
not a child, a field no input gave without a platform, free-text machine names, constants
spelt as only Python reads them), and two known disagreements as strict xfails.
"""

from __future__ import annotations

import json
import random
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from fsc.codegen.backends import BackendError, run_backend
from fsc.engine import Engine, EngineLoadError
from fsc.io.fsc_format import read_fsc
from fsc.io.scxml import ScxmlExportError, export_scxml
from fsc.platform import load_profile
from fsc.trace import read_inputs

pytest.importorskip("PySide6.QtScxml")
from helpers.qt_scxml import QtScxmlRun  # noqa: E402  (after the skip: needs PySide6-Addons)

TESTS = Path(__file__).parents[1]
REPO = TESTS.parent
# cpp_bundle lives in tests/codegen, which is not a package: import it the way pytest does
# for the tests beside it.
sys.path.insert(0, str(TESTS / "codegen"))
from cpp_bundle import build_bundle, run_bundle  # noqa: E402

DATA = TESTS / "data"
EXAMPLES = REPO / "examples"
INPUTS = Path(__file__).parent / "inputs"
"""Inputs of the designs in examples/ (tests/data keeps its own beside each design)."""

PLATFORM = {"figure3": "soccer"}
"""The paper's Figure 3 names no platform but reads ``threshold``, a soccer constant."""

NOT_RUNNABLE = {"edge_cases": "Raw"}
"""Designs that no back end but their raw code's target may run: design -> the transition."""

UNTAKEN = {
    "figure3": {"BallUnknownT", "CloseEnoughT"},  # BallKnownT has no target: never left
    "arithmetic": {"PlatformLow", "IntDivision", "FloorDivision", "FlooredMod",
                   "FlooredFmod"},  # the answers of wrong semantics
    "override": {"PlatformCloseT"},  # taken only if the platform's threshold were used
}
"""Transitions the hand-written inputs do not take, on purpose; they take every other one."""


@dataclass
class Case:
    name: str
    path: Path
    machine: object
    profile: object
    inputs: list[dict]

    @property
    def golden(self) -> Path:
        return self.path.with_suffix(".golden.jsonl")


def inputs_file(path: Path) -> Path:
    return path.with_suffix(".inputs.jsonl") if path.parent == DATA else \
        INPUTS / f"{path.stem}.inputs.jsonl"


def all_designs() -> list[Path]:
    return sorted(DATA.glob("*.fsc")) + sorted(EXAMPLES.glob("*.fsc"))


def load_case(path: Path) -> Case:
    loaded = read_fsc(path)
    machine = loaded.machine
    platform = machine.platform or PLATFORM.get(path.stem)
    profile = load_profile(platform, design_path=path) if platform else None
    return Case(path.stem, path, machine, profile, read_inputs(inputs_file(path)))


CASES = [load_case(p) for p in all_designs() if p.stem not in NOT_RUNNABLE]


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    """Every runnable design's generated C++ in one program: (binary, {design: namespace})."""
    workdir = tmp_path_factory.mktemp("cpp")
    binary, namespaces = build_bundle([(c.machine, c.profile, c.path) for c in CASES], workdir)
    return binary, {c.name: ns for c, ns in zip(CASES, namespaces, strict=True)}


def engine_trace(case: Case, inputs: list[dict]) -> list[dict]:
    engine = Engine(case.machine, profile=case.profile, explain=True)
    return [r.to_json_dict() for r in engine.run(len(inputs), inputs)]


def qt_trace(case: Case, inputs: list[dict]) -> list[dict]:
    """The host keeps the robot: each step it assigns every field, the ones a line omits at
    their last value (SPEC section 7), starting from the profile's defaults."""
    robot = {name: f.initial for name, f in case.profile.fields.items()} if case.profile \
        else {}
    run = QtScxmlRun(export_scxml(case.machine, case.profile), case.machine)
    try:
        out = []
        for line in inputs:
            robot.update(line)
            out.append(run.step(dict(robot)))
        return out
    finally:
        run.close()


def without_checked(trace: list[dict]) -> list[dict]:
    return [{k: v for k, v in line.items() if k != "checked"} for line in trace]


def first_difference(expected: list[dict], got: list[dict]) -> str:
    for e, g in zip(expected, got, strict=False):
        if e != g:
            return f"step {e['step']}: expected {e}, got {g}"
    return f"{len(expected)} lines expected, {len(got)} got"


def assert_every_backend(case: Case, inputs: list[dict], bundle, workdir: Path) -> list[dict]:
    """The engine's trace, after checking that the three other back ends print it too."""
    expected = engine_trace(case, inputs)
    assert len(expected) == len(inputs)
    python = run_backend("python", case.machine, case.profile, inputs, len(inputs), case.path,
                         explain=True, workdir=workdir)
    assert python == expected, f"{case.name}: generated Python: " + \
        first_difference(expected, python)
    binary, namespaces = bundle
    cpp = run_bundle(binary, namespaces[case.name], inputs, len(inputs))
    assert cpp == expected, f"{case.name}: generated C++: " + first_difference(expected, cpp)
    qt = qt_trace(case, inputs)
    assert qt == without_checked(expected), f"{case.name}: Qt SCXML: " + \
        first_difference(without_checked(expected), qt)
    return expected


def test_the_corpus_is_complete():
    """Every design has its inputs (or is known not to run), the hand-made corners are all
    there, and figure 3 is among them."""
    names = {p.stem for p in all_designs()}
    assert {"figure3", "flat", "nested", "striker", "striker_better", "deep_nesting",
            "arithmetic", "override", "linebot"} <= names
    for path in all_designs():
        assert path.stem in NOT_RUNNABLE or inputs_file(path).is_file(), path
    assert {c.name for c in CASES if c.golden.is_file()} >= {"deep_nesting", "arithmetic",
                                                             "override"}


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_every_backend_gives_the_same_trace(case, bundle, tmp_path):
    trace = assert_every_backend(case, case.inputs, bundle, tmp_path)
    taken = {line["transition"] for line in trace} - {None}
    every = {t.id for _, t in case.machine.all_transitions()}
    # The inputs are worth running: they take every transition but the ones meant to stay.
    assert every - taken == UNTAKEN.get(case.name, set()), f"{case.name}: not taken"
    if case.golden.is_file():
        golden = [json.loads(line) for line in case.golden.read_text("utf-8").splitlines()]
        assert trace == golden, f"{case.name}: engine against the hand-written trace: " + \
            first_difference(golden, trace)


def random_inputs(case: Case, rng: random.Random, steps: int) -> list[dict]:
    """Seeded inputs from the fields' types: the profile's, or else those of the values the
    hand-written inputs' first line gives (platform-less designs set every field there)."""
    if case.profile is not None:
        types = {name: f.type for name, f in case.profile.fields.items()}
    else:
        types = {name: "bool" if isinstance(v, bool) else "float"
                 for name, v in case.inputs[0].items()}

    def value(kind: str):
        if kind == "bool":
            return rng.random() < 0.5
        if kind == "int":
            return rng.randint(-40, 40)
        return round(rng.uniform(-1, 3), 2) if rng.random() < 0.8 else float(rng.randint(-2, 3))

    first = {name: value(t) for name, t in types.items()}
    rest = [{n: value(t) for n, t in types.items() if rng.random() < 0.3}
            for _ in range(steps - 1)]
    return [first, *rest]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_every_backend_agrees_on_random_inputs(case, bundle, tmp_path):
    rng = random.Random(f"backends-{case.name}")
    assert_every_backend(case, random_inputs(case, rng, 40), bundle, tmp_path)


@pytest.mark.parametrize("name", sorted(NOT_RUNNABLE))
def test_designs_with_raw_code_are_refused_by_every_other_backend(name, tmp_path):
    """Raw C++ runs in nothing but a build of its own target: the engine, the generated
    programs and the SCXML export each refuse it, naming the transition."""
    path = DATA / f"{name}.fsc"
    machine = read_fsc(path).machine
    transition = NOT_RUNNABLE[name]
    with pytest.raises(EngineLoadError, match=transition):
        Engine(machine)
    for backend in ("python", "cpp"):
        with pytest.raises(BackendError, match=f"transition {transition} holds raw cpp"):
            run_backend(backend, machine, None, [{}], 1, path, workdir=tmp_path / backend)
    with pytest.raises(ScxmlExportError, match=transition):
        export_scxml(machine)


INVALID_INITIALS = {
    "grandchild": ('<state id="Top" x="0" y="0" w="200" h="200" initial="Leaf">'
                   '<state id="Mid" x="0" y="0" w="100" h="100"><state id="First" x="0" y="0"/>'
                   '<state id="Leaf" x="50" y="0"/></state></state>', ""),
    "nested": ('<state id="Top" x="0" y="0" w="200" h="200"><state id="First" x="0" y="0"/>'
               '<state id="Leaf" x="50" y="0"/></state>', ' initial="Leaf"'),
}


@pytest.mark.parametrize("kind", sorted(INVALID_INITIALS))
def test_an_initial_that_is_not_a_child_is_refused_by_every_backend(kind, tmp_path):
    """SCXML would enter the named descendant; SPEC allows a child (a top-level state for the
    machine) and the engine refuses anything else. Generated code used to enter the first
    child instead, silently: now every back end refuses the design, naming the initial."""
    from fsc.codegen import generate
    from fsc.codegen.targets import CodegenError
    from fsc.io.fsc_format import read_fsc_bytes

    body, root = INVALID_INITIALS[kind]
    machine = read_fsc_bytes((f'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"'
                              f'{root}>{body}</scxml>').encode()).machine
    with pytest.raises(EngineLoadError, match="'Leaf'"):
        Engine(machine)
    for target in ("python", "cpp"):
        with pytest.raises(CodegenError, match="initial.*'Leaf'.*(children|top-level)"):
            generate(machine, target, tmp_path / target)
    with pytest.raises(ScxmlExportError, match="initial.*'Leaf' is not"):
        export_scxml(machine)


@pytest.mark.parametrize("word", ["class", "if", "None", "int", "new", "return", "in", "this"])
def test_a_name_no_backend_can_say_is_refused_where_it_is_written(word):
    """A field named like a Python, C++ or ECMAScript keyword would pass the engine's checks and
    then break generated code in one back end only: the profile and the condition refuse it."""
    from fsc.conditions import analyse_condition
    from fsc.platform.profile import ProfileError, parse_profile

    with pytest.raises(ProfileError, match=f"3:1: robot.{word}: field '{word}' is a reserved "
                       "word"):
        parse_profile(f'name = "kw"\n[robot]\n{word} = "bool"\n')
    analysis = analyse_condition(f"robot.{word} && robot.ok")
    assert [(i.code, i.start, i.end) for i in analysis.errors] == \
        [("reserved-name", 6, 6 + len(word))]


def test_a_state_named_like_a_constant_is_refused_by_the_scxml_export():
    """States and <data> share SCXML's one xs:ID space: such a document would not be valid."""
    from fsc.io.fsc_format import read_fsc_bytes

    machine = read_fsc_bytes(
        b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">'
        b'<datamodel><data id="limit" expr="2"/></datamodel>'
        b'<state id="limit" x="0" y="0"><transition id="T" target="robot"/></state>'
        b'<state id="robot" x="9" y="0"/></scxml>').machine
    with pytest.raises(ScxmlExportError) as refused:
        export_scxml(machine)
    assert "state 'limit' has the id of a data model variable" in str(refused.value)
    assert "state 'robot' has the id of a data model variable" in str(refused.value)


@pytest.mark.parametrize("name", ["striker_better", "linebot"])
def test_the_standalone_cpp_program_prints_the_bundles_trace(name, bundle, tmp_path):
    """The bundle (namespaces, -O0) stands for the program `fsc build` makes (its own
    Makefile, -O2): for two designs, run that one too, through run_backend."""
    case = next(c for c in CASES if c.name == name)
    steps = len(case.inputs)
    got = run_backend("cpp", case.machine, case.profile, case.inputs, steps, case.path,
                      explain=True, workdir=tmp_path)
    binary, namespaces = bundle
    assert got == run_bundle(binary, namespaces[name], case.inputs, steps)
    assert got == engine_trace(case, case.inputs)


def test_without_a_platform_a_field_no_input_gave_is_an_error_in_every_program(tmp_path):
    """SPEC section 5: without a platform, fields are read from the inputs at run time. One
    that no input gave yet has no value: the engine, generated Python and generated C++ each
    stop at the step and transition that read it (C++ used to read false or 0.0 and go on). A
    field a short-circuit leaves unread is no error anywhere. (SCXML has no such error: an
    unset field is ECMAScript's undefined there.)"""
    from fsc.engine import StepError
    from fsc.io.fsc_format import read_fsc_bytes

    machine = read_fsc_bytes(
        b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" name="Lazy">'
        b'<state id="A" x="0" y="0">'
        b'<transition id="Lazy" cond="robot.a &amp;&amp; robot.b" target="B"/></state>'
        b'<state id="B" x="9" y="0">'
        b'<transition id="Eager" cond="robot.c &gt; 1.5" target="A"/></state></scxml>').machine
    inputs = [{"a": False}, {"a": True, "b": True}, {}]
    assert [r.transition for r in Engine(machine).run(2, inputs[:2])] == [None, "Lazy"]
    with pytest.raises(StepError, match="'c'") as caught:
        Engine(machine).run(3, inputs)
    assert (caught.value.step, caught.value.state, caught.value.element) == (2, "B", "Eager")
    for backend in ("python", "cpp"):
        with pytest.raises(BackendError) as caught:
            run_backend(backend, machine, None, inputs, 3, None, workdir=tmp_path / backend)
        assert "error: step 2: state B: transition Eager: robot field 'c' has no value yet" \
            in str(caught.value), backend
    got = run_backend("cpp", machine, None, [*inputs[:2], {"c": 2}], 3, None,
                      workdir=tmp_path / "cpp")
    assert [line["transition"] for line in got] == [None, "Lazy", "Eager"]


def test_machine_names_that_are_no_identifiers_run_on_every_backend(tmp_path):
    """A name is free text (the edge-case design's is 'Ränder & Kanten → αβγ'): SCXML's name
    must be an NMTOKEN, so it goes into fsc:name (Qt SCXML refused the document before); a
    very long one made generated Python fail with 'File name too long'."""
    from fsc.io.fsc_format import read_fsc_bytes
    from fsc.io.scxml import import_scxml_bytes

    names = ["Ränder & Kanten → αβγ", "two words", "x" * 300]
    cases = []
    for k, name in enumerate(names):
        machine = read_fsc_bytes(
            b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">'
            b'<state id="A" x="0" y="0"><transition id="T" cond="robot.a" target="B"/>'
            b'<action id="Go"/></state><state id="B" x="9" y="0"/></scxml>').machine
        machine.name = name
        cases.append(Case(f"name{k}", tmp_path / f"name{k}.fsc", machine, None,
                          [{"a": False}, {"a": True}, {}]))
        assert import_scxml_bytes(export_scxml(machine)).machine.name == name
    binary, namespaces = build_bundle([(c.machine, None, None) for c in cases], tmp_path / "cpp")
    for case, ns in zip(cases, namespaces, strict=True):
        trace = assert_every_backend(case, case.inputs, (binary, {case.name: ns}),
                                     tmp_path / case.name)
        assert [line["transition"] for line in trace] == [None, "T", None]


@pytest.mark.parametrize("expr", ["007", "010", "1_000", "\u0661\u0662"])
def test_constants_the_back_ends_would_read_apart_are_refused(expr):
    """Python's int() reads "007" as 7, "1_000" as 1000 and Arabic-Indic digits as 12, while
    ECMAScript reads "007" as octal or refuses the others: such a constant is refused where it
    is written, so no two back ends can disagree on it."""
    from fsc.checker import check
    from fsc.io.fsc_format import read_fsc_bytes

    machine = read_fsc_bytes(
        ('<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\n'
         f'<datamodel><data id="k" expr="{expr}"/></datamodel>\n'
         '<state id="A" x="0" y="0"><transition id="T" cond="robot.x &lt; k" target="B"/>'
         '</state><state id="B" x="9" y="0"/></scxml>').encode()).machine
    errors = [d for d in check(machine) if d.is_error]
    assert [(d.code, d.line, d.column) for d in errors] == [("bad-constant", 2, 31)]
    assert f"{expr!r} is not a literal" in errors[0].message
