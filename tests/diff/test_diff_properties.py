"""The diff on random designs: a design equals itself; renaming a state (as the designer does:
its transitions keep their ids) is found as that rename and nothing else; the diff of a design
with the one read back from its file is empty."""

from __future__ import annotations

import copy
import random

import pytest

from fsc.diff import diff_machines
from fsc.io.fsc_format import read_fsc_bytes, write_fsc
from helpers.machines import random_machine

SEEDS = range(25)


@pytest.mark.parametrize("seed", SEEDS)
def test_a_design_is_the_same_as_itself_and_as_its_file(seed):
    machine = random_machine(random.Random(seed), n_states=8)
    assert diff_machines(machine, copy.deepcopy(machine)).same
    assert diff_machines(machine, read_fsc_bytes(write_fsc(machine)).machine).same


@pytest.mark.parametrize("seed", SEEDS)
def test_a_renamed_state_is_one_rename(seed):
    rng = random.Random(seed)
    old = random_machine(rng, n_states=8)
    new = copy.deepcopy(old)
    victim = rng.choice([s.id for s in new.all_states()])
    new.rename_state(victim, victim + "Renamed")
    diff = diff_machines(old, new)
    assert [(c.element, c.kind, c.id) for c in diff.changes] == \
        [("state", "renamed", victim + "Renamed")]
    assert diff.matching.states[victim] == victim + "Renamed"
