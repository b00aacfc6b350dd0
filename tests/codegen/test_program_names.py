"""Program and file names are derived safely from any machine name and never meet the
generator's own files (the runtime's fsc/ folder, the Makefile)."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from fsc.codegen import generate
from fsc.codegen.names import program_name
from fsc.model import Machine, State, Transition


def machine(name: str) -> Machine:
    return Machine(name=name, initial="A", states=[
        State("A", transitions=[Transition("T", "B", "robot.go")]), State("B")])


@pytest.mark.parametrize(("name", "fallback", "expected"), [
    ("Striker", "", "striker"),
    ("Señal FSC", "", "senal_fsc"),
    ("Стратег", "strategy", "strategy"),
    ("Стратег", "стратег", "controller_program"),
    ("makefile", "", "makefile_program"),
    ("GNUmakefile", "", "gnumakefile_program"),
    ("FSC", "", "fsc_program"),
])
def test_program_names(name, fallback, expected):
    assert program_name(name, fallback, ["fsc", "controller", "robot", "Makefile"]) == expected


@pytest.mark.parametrize("target", ["cpp", "python"])
@pytest.mark.parametrize("name", ["Стратег", "fsc", "makefile", "Makefile", "fsc_runtime"])
def test_no_program_meets_a_file_of_the_target(tmp_path, target, name):
    result = generate(machine(name), target, tmp_path / "out")
    own = {p.relative_to(result.outdir).parts[0].lower() for p in result.files}
    assert result.program.lower() not in own | {"makefile", "gnumakefile"}
    assert result.program.isidentifier()


@pytest.mark.skipif(shutil.which("g++") is None or shutil.which("make") is None,
                    reason="needs g++ and make")
@pytest.mark.parametrize("name", ["Стратег", "makefile"])
def test_the_cpp_program_is_built_and_builds_again(tmp_path, name):
    out = tmp_path / "out"
    result = generate(machine(name), "cpp", out)
    for _ in range(2 if name == "makefile" else 1):  # makefile broke the second build
        done = subprocess.run(["make"], cwd=out, capture_output=True, text=True, check=False)
        assert done.returncode == 0, done.stdout + done.stderr
        assert (out / result.program).is_file()
    assert (out / "fsc" / "runtime.hpp").is_file()
