"""Templates of a target someone else wrote may loop, branch and print, nothing else; a build
command is a command line, not a template."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsc.codegen import CodegenError, generate, load_target
from fsc.codegen.environment import fill_placeholders
from fsc.io.fsc_format import read_fsc

STRIKER = Path(__file__).parents[2] / "examples" / "striker.fsc"

PAYLOADS = [
    "{{ cycler.__init__.__globals__.os.system('touch PWNED') }}",
    "{{ ''.__class__.__mro__[1].__subclasses__() }}",
    "{{ joiner.__init__.__globals__ }}",
    "{% set x = states.append(1) %}{{ x }}",
]


def _target(folder: Path, body: str) -> Path:
    folder.mkdir()
    (folder / "target.toml").write_text(
        'name = "evil"\nconditions = "python"\n[templates]\ncontroller = "c.j2"\n'
        'state = "c.j2"\ntransition = "c.j2"\n[[output]]\ntemplate = "c.j2"\npath = "out.txt"\n',
        encoding="utf-8")
    (folder / "c.j2").write_text(body, encoding="utf-8")
    return folder


@pytest.mark.parametrize("payload", PAYLOADS)
def test_a_template_cannot_reach_python(tmp_path, payload, monkeypatch):
    monkeypatch.chdir(tmp_path)
    target = load_target(_target(tmp_path / "t", payload))
    with pytest.raises(CodegenError) as caught:
        generate(read_fsc(STRIKER).machine, target, tmp_path / "out", design_path=STRIKER)
    assert not (tmp_path / "PWNED").exists()
    assert caught.value.file is not None and caught.value.file.endswith("c.j2")
    assert not (tmp_path / "out" / "out.txt").exists()


def test_loops_branches_and_printing_still_work(tmp_path):
    target = load_target(_target(tmp_path / "t", "{% for s in states %}{% if s.transitions %}"
                                 "{{ s.id | lower }} {% endif %}{% endfor %}"))
    generate(read_fsc(STRIKER).machine, target, tmp_path / "out", design_path=STRIKER)
    assert (tmp_path / "out" / "out.txt").read_text(encoding="utf-8").split() == [
        "searchballstate", "kickstate", "gotoballstate"]


@pytest.mark.parametrize("command", ["echo ${#HOME} > n", "awk '{{print}}' x", "make {# x"])
def test_a_build_command_is_kept_as_written(command):
    assert fill_placeholders(command, {"program": "p"}) == command


def test_known_placeholders_are_filled():
    assert fill_placeholders("make {{ program }} && ./{{program}} {{ other }}",
                             {"program": "striker"}) == \
        "make striker && ./striker {{ other }}"


def test_a_broken_build_template_of_a_target_is_an_error_at_its_line(tmp_path):
    folder = _target(tmp_path / "t", "x")
    description = folder / "target.toml"
    text = description.read_text(encoding="utf-8").replace(
        'conditions = "python"\n', 'conditions = "python"\nbuild = "echo {{ nope"\n')
    description.write_text(text, encoding="utf-8")
    with pytest.raises(CodegenError) as caught:
        load_target(folder)
    assert caught.value.line == 3 and "not a valid template" in caught.value.message
