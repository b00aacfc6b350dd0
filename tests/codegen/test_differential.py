"""Differential tests: the engine, the generated Python module and the generated C++ program
give identical traces (explain mode: every condition checked, in order, with its value) for
every design in tests/data and for 200+ random designs, flat and nested, with random inputs.

All C++ designs of a run are compiled into one program (see cpp_bundle.py)."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from cpp_bundle import build_bundle, run_bundle

from fsc.codegen import generate
from fsc.codegen.backends import load_python_controller
from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc
from fsc.platform import load_profile
from fsc.platform.profile import parse_profile
from helpers.conditions import CONSTANTS, FIELDS, random_condition, random_robot
from helpers.machines import BOOL_FIELDS, random_machine

DATA = Path(__file__).parents[1] / "data"
N_RANDOM = 220
N_TYPED = 100
PAPER_PLATFORM = {"figure3": "soccer"}
"""The paper's figure names no platform but reads ``threshold``, a soccer constant."""


def engine_trace(machine, profile, inputs, steps):
    engine = Engine(machine, profile=profile, explain=True)
    return [r.to_json_dict() for r in engine.run(steps, inputs)]


def python_trace(machine, profile, inputs, steps, outdir, design_path=None):
    """The generated module's trace in explain mode (the machine's classes walked); its plain
    step (the generated code over the active leaf) must give the same lines but ``checked``."""
    result = generate(machine, "python", outdir, design_path=design_path, profile=profile)
    controller_class, actions = load_python_controller(result)
    explained = controller_class(actions).run(inputs, steps, explain=True)
    plain = controller_class(actions).run(inputs, steps)
    assert plain == [{k: v for k, v in line.items() if k != "checked"} for line in explained]
    return explained


def random_inputs(rng: random.Random, fields: dict[str, callable], n: int) -> list[dict]:
    """First line sets every field; later lines change a random few (the rest keep their
    values, SPEC section 7)."""
    lines = [{name: make(rng) for name, make in fields.items()}]
    for _ in range(n - 1):
        chosen = rng.sample(sorted(fields), rng.randint(0, len(fields)))
        lines.append({name: fields[name](rng) for name in chosen})
    return lines


def _bool(rng):
    return rng.random() < 0.5


def data_designs():
    """(name, machine, profile, path, input generators) for each test design that runs."""
    out = []
    for path in sorted(DATA.glob("*.fsc")):
        loaded = read_fsc(path)
        machine = loaded.machine
        platform = machine.platform or PAPER_PLATFORM.get(path.stem)
        profile = load_profile(platform, design_path=path) if platform else None
        if any(t.lang for _, t in machine.all_transitions()):
            continue  # raw target code runs on its own target only (test_build covers it)
        try:
            Engine(machine, profile=profile)
        except Exception:  # noqa: BLE001 - designs with errors on purpose (figure 3 w/o platform)
            continue
        if profile is not None:
            makers = {name: (_bool if f.type == "bool" else
                             (lambda r: r.randint(-3, 3)) if f.type == "int" else
                             (lambda r: round(r.uniform(-1, 2), 2)))
                      for name, f in profile.fields.items()}
        else:
            from fsc.conditions import analyse_condition
            from fsc.conditions.nodes import Name, walk

            names = set()
            for _, t in machine.all_transitions():
                expr = analyse_condition(t.cond).expr
                if expr is not None:
                    names |= {n.field for n in walk(expr) if isinstance(n, Name) and n.is_robot}
            # platform-less test designs read bool flags and ball.distance
            makers = {n: (lambda r: round(r.uniform(0, 1), 2)) if "distance" in n else _bool
                      for n in sorted(names)}
        out.append((path.stem, machine, profile, path, makers))
    return out


def test_test_data_designs_agree(tmp_path):
    designs = data_designs()
    assert len(designs) >= 3, [d[0] for d in designs]
    rng = random.Random(5)
    binary, namespaces = build_bundle([(m, p, path) for _, m, p, path, _ in designs], tmp_path)
    for (name, machine, profile, path, makers), ns in zip(designs, namespaces, strict=True):
        for _ in range(5):
            inputs = random_inputs(rng, makers, 20)
            steps = 25
            expected = engine_trace(machine, profile, inputs, steps)
            assert python_trace(machine, profile, inputs, steps, tmp_path / f"py_{name}",
                                path) == expected, name
            assert run_bundle(binary, ns, inputs, steps) == expected, name


def _random_designs(seed: int, n: int):
    rng = random.Random(seed)
    designs = []
    for i in range(n):
        machine = random_machine(rng, n_states=rng.randint(1, 14), nested=(i % 2 == 1))
        machine.name = f"Random{i}"
        designs.append(machine)
    return designs


@pytest.mark.slow
def test_random_designs_agree(tmp_path):
    designs = _random_designs(2026, N_RANDOM)
    assert sum(any(s.children for s in m.states) for m in designs) >= N_RANDOM // 3
    binary, namespaces = build_bundle([(m, None, None) for m in designs], tmp_path)
    rng = random.Random(7)
    fields = {name.removeprefix("robot."): _bool for name in BOOL_FIELDS}
    for k, (machine, ns) in enumerate(zip(designs, namespaces, strict=True)):
        inputs = random_inputs(rng, fields, 12)
        steps = 15
        expected = engine_trace(machine, None, inputs, steps)
        got_py = python_trace(machine, None, inputs, steps, tmp_path / f"py{k}")
        assert got_py == expected, f"design {k} (seed 2026): generated Python differs"
        got_cpp = run_bundle(binary, ns, inputs, steps)
        assert got_cpp == expected, f"design {k} (seed 2026): generated C++ differs"


def typed_profile():
    """A platform with the typed fields and constants of helpers.conditions."""
    toml = {"bool": "bool", "int": "int", "float": "float"}
    lines = ['name = "difftest"', "[robot]"]
    lines += [f'{name} = {{ type = "{toml[t]}" }}' for name, t in FIELDS.items()]
    lines.append("[constants]")
    for name, value in CONSTANTS.items():
        kind = "bool" if isinstance(value, bool) else "int" if isinstance(value, int) else "float"
        literal = str(value).lower() if kind == "bool" else repr(value)
        lines.append(f'{name} = {{ type = "{kind}", value = {literal} }}')
    return parse_profile("\n".join(lines) + "\n")


@pytest.mark.slow
def test_random_typed_designs_agree(tmp_path):
    """Conditions over bool, int and float fields and constants: every operator and precedence
    level, C and Python spellings, abs/min/max, real division and C's %."""
    profile = typed_profile()
    rng = random.Random(99)
    designs = []
    for i in range(N_TYPED):
        machine = random_machine(rng, n_states=rng.randint(1, 10), nested=(i % 2 == 0),
                                 condition=lambda r: random_condition(r, max_depth=3))
        machine.name = f"Typed{i}"
        designs.append(machine)
    binary, namespaces = build_bundle([(m, profile, None) for m in designs], tmp_path)
    for k, (machine, ns) in enumerate(zip(designs, namespaces, strict=True)):
        first = random_robot(rng)
        inputs = [first] + [{n: v for n, v in random_robot(rng).items() if rng.random() < 0.4}
                            for _ in range(10)]
        steps = 13
        expected = engine_trace(machine, profile, inputs, steps)
        assert python_trace(machine, profile, inputs, steps, tmp_path / f"py{k}") == expected, \
            f"typed design {k} (seed 99): generated Python differs"
        assert run_bundle(binary, ns, inputs, steps) == expected, \
            f"typed design {k} (seed 99): generated C++ differs"


AWKWARD_IDS = ["int", "class", "if", "None", "Robot", "std", "fsc", "states", "transitions",
               "_x", "_X", "__y", "x__y", "main", "NULL", "True", "Controller", "State",
               "Transition", "actions", "set_field", "operator", "delete", "new", "lambda",
               "def", "return", "switch", "case", "default", "leaf", "trace", "robot", "self",
               "import", "from", "namespace", "template", "typename", "final", "override"]


def _awkward(machine, rng: random.Random):
    """Rename every state, transition and action to an id that is a keyword or a name the
    generated code uses itself."""
    pool = AWKWARD_IDS + [f"{w}{k}" for w in ("int", "None", "_Z") for k in range(40)]
    state_ids = rng.sample(pool, len(list(machine.all_states())))
    for state, new in zip(list(machine.all_states()), state_ids, strict=True):
        machine.rename_state(state.id, new)
    transition_ids = rng.sample(pool, len(list(machine.all_transitions())))
    for (_, t), new in zip(list(machine.all_transitions()), transition_ids, strict=True):
        machine.rename_transition(t.id, new)
    for state in machine.all_states():
        for action in state.actions:
            action.id = rng.choice(AWKWARD_IDS)
    return machine


def test_awkward_ids_agree(tmp_path):
    """Keywords of C++ and Python and the generated code's own names as ids (a transition
    called ``std`` beside conditions calling ``std::abs``): everything still compiles with
    -Wall -Wextra -Werror, imports and gives the engine's trace."""
    rng = random.Random(11)
    profile = typed_profile()
    designs = []
    for i in range(24):
        machine = random_machine(rng, n_states=rng.randint(2, 9), nested=(i % 2 == 0),
                                 condition=lambda r: random_condition(r, max_depth=3))
        machine.name = rng.choice(AWKWARD_IDS)
        designs.append(_awkward(machine, rng))
    binary, namespaces = build_bundle([(m, profile, None) for m in designs], tmp_path)
    for k, (machine, ns) in enumerate(zip(designs, namespaces, strict=True)):
        inputs = [random_robot(rng)] + [
            {n: v for n, v in random_robot(rng).items() if rng.random() < 0.4} for _ in range(7)]
        expected = engine_trace(machine, profile, inputs, 10)
        assert python_trace(machine, profile, inputs, 10, tmp_path / f"py{k}") == expected, k
        assert run_bundle(binary, ns, inputs, 10) == expected, k
