"""Lossless round trip: read -> write -> read gives an equal model, and writing is byte-stable."""

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from fsc.checker import check
from fsc.diagnostics import has_errors
from fsc.io.fsc_format import read_fsc, read_fsc_bytes, write_fsc
from helpers.machines import machines, random_machine, xml_text

DATA = Path(__file__).parent.parent / "data"
DESIGNS = sorted(DATA.glob("*.fsc")) + [Path(__file__).parents[2] / "examples" / "striker.fsc"]


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: p.name)
def test_every_test_design_round_trips(path):
    first = read_fsc(path)
    data = write_fsc(first.machine)
    second = read_fsc_bytes(data)
    assert second.machine == first.machine
    # Only the repairs and ignored things of the original remain to be said; our output is clean.
    assert second.diagnostics == []
    assert write_fsc(second.machine) == data


def test_striker_example_is_in_canonical_form():
    path = Path(__file__).parents[2] / "examples" / "striker.fsc"
    assert write_fsc(read_fsc(path).machine) == path.read_bytes()


SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(machines(nested=True))
def test_hypothesis_machines_round_trip(machine):
    data = write_fsc(machine)
    back = read_fsc_bytes(data)
    assert back.machine == machine
    assert write_fsc(back.machine) == data


@SETTINGS
@given(machines(nested=True, text=xml_text()))
def test_hypothesis_machines_with_any_text_round_trip(machine):
    data = write_fsc(machine)
    back = read_fsc_bytes(data)
    assert back.machine == machine
    assert write_fsc(back.machine) == data


@pytest.mark.parametrize("seed", range(25))
def test_random_machines_are_valid_deterministic_and_round_trip(seed):
    machine = random_machine(random.Random(seed), n_states=12, nested=True)
    assert machine == random_machine(random.Random(seed), n_states=12, nested=True)
    assert not has_errors(check(machine)), check(machine)
    assert len(list(machine.all_states())) == 12
    assert read_fsc_bytes(write_fsc(machine)).machine == machine


def test_random_machines_cover_every_kind_of_transition():
    seen = set()
    for seed in range(40):
        m = random_machine(random.Random(seed), n_states=10, nested=True)
        for state, t in m.all_transitions():
            if t.target is None:
                seen.add("targetless")
                continue
            if t.cond == "":
                seen.add("unconditional")
            ancestors = [s.id for s in m.ancestors(state.id)]
            target_chain = [s.id for s in m.ancestors(t.target)]
            if t.target == state.id:
                seen.add("self")
            elif t.target in ancestors:
                seen.add("to-ancestor")
            if m.state(t.target).children and t.target not in ancestors:
                seen.add("into-composite")
            if len(ancestors) > 1 and state.id not in target_chain:
                seen.add("out-of-composite")
    assert seen == {"targetless", "unconditional", "self", "to-ancestor", "into-composite",
                    "out-of-composite"}
