"""Code generation: deterministic output with its header, the generation gap, output only
inside the output folder, user targets, names that are keywords, clear refusals."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.generate import command as generate_command
from fsc.codegen import CodegenError, generate, load_target
from fsc.codegen.backends import load_python_controller
from fsc.io.fsc_format import read_fsc
from fsc.model import Action, Machine, State, Transition
from fsc.platform import load_profile

REPO = Path(__file__).parents[2]
STRIKER = REPO / "examples" / "striker.fsc"
HEADER = "generated from striker.fsc by fsc — do not edit"


def striker():
    loaded = read_fsc(STRIKER)
    return loaded.machine, load_profile("soccer")


def tree(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("target", ["cpp", "python"])
def test_output_is_deterministic_and_says_where_it_comes_from(tmp_path, target):
    machine, profile = striker()
    design = tmp_path / "striker.fsc"
    design.write_bytes(STRIKER.read_bytes())
    first = generate(machine, target, tmp_path / "a", design_path=design, profile=profile)
    second = generate(read_fsc(design).machine, target, tmp_path / "b", design_path=design,
                      profile=profile)
    assert tree(tmp_path / "a") == tree(tmp_path / "b")
    again = generate(machine, target, tmp_path / "a", design_path=design, profile=profile)
    assert again.written == [] and len(again.unchanged) + len(again.kept) == len(first.files)
    static = {"fsc/runtime.hpp", "fsc/link.hpp", "fsc_runtime.py", "fsc_link.py"}
    for path in first.files:
        rel = path.relative_to(tmp_path / "a").as_posix()
        if rel in static:
            continue
        first_line = path.read_text(encoding="utf-8").splitlines()[0]
        user_owned = any(o.user_owned and rel == o.path for o in first.target.outputs)
        expected = "created by fsc from striker.fsc once" if user_owned else HEADER
        assert expected in first_line, rel
    assert second.files


def test_generation_gap_user_files_created_once(tmp_path):
    machine, profile = striker()
    out = tmp_path / "out"
    generate(machine, "cpp", out, design_path=STRIKER, profile=profile)
    (out / "actions.cpp").write_text("// mine\n", encoding="utf-8")
    (out / "Makefile").write_text("# mine\n", encoding="utf-8")
    (out / "controller.hpp").write_text("clobbered\n", encoding="utf-8")
    result = generate(machine, "cpp", out, design_path=STRIKER, profile=profile)
    assert (out / "actions.cpp").read_text() == "// mine\n"
    assert (out / "Makefile").read_text() == "# mine\n"
    assert (out / "controller.hpp").read_text().startswith(f"// {HEADER}")
    assert {p.name for p in result.kept} == {"actions.cpp", "Makefile"}
    assert [p.name for p in result.written] == ["controller.hpp"]


def _user_target(folder: Path, output_path: str) -> Path:
    folder.mkdir()
    (folder / "target.toml").write_text(f"""
name = "listing"
description = "one line per state"
conditions = "python"
build = "true"
[templates]
controller = "c.j2"
state = "s.j2"
transition = "t.j2"
[[output]]
template = "c.j2"
path = "{output_path}"
""", encoding="utf-8")
    (folder / "c.j2").write_text("# {{ header }}\n{% for s in states %}"
                                 "{% include templates.state %}{% endfor %}", encoding="utf-8")
    (folder / "s.j2").write_text("{{ s.id }}:{% for t in s.transitions %} "
                                 "{% include templates.transition %}{% endfor %}\n\n",
                                 encoding="utf-8")
    (folder / "t.j2").write_text("{{ t.id }}->{{ t.target }}[{{ t.code }}]", encoding="utf-8")
    return folder  # (trim_blocks eats the newline right after a block tag, hence two)


def test_user_target_folder_through_the_cli(tmp_path):
    target = _user_target(tmp_path / "mine", "{{ program }}.txt")
    out = tmp_path / "out"
    result = CliRunner().invoke(generate_command, [str(STRIKER), "--target", str(target),
                                                   "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = (out / "striker.txt").read_text(encoding="utf-8")
    assert text.splitlines() == [
        f"# {HEADER}",
        "SearchBallState: BallKnownT->GoToBallState[robot.ballknown]",
        "KickState: BallUnknownT->SearchBallState[not robot.ballknown]",
        "GoToBallState: CloseEnoughT->KickState[robot.ball.distance < 0.3]",
    ]


@pytest.mark.parametrize("escape", ["../escaped.txt", "/tmp/escaped-fsc.txt",
                                    "sub/../../escaped.txt"])
def test_output_paths_never_leave_the_output_folder(tmp_path, escape):
    target = load_target(_user_target(tmp_path / "evil", escape))
    machine, profile = striker()
    with pytest.raises(CodegenError, match="output folder"):
        generate(machine, target, tmp_path / "out", design_path=STRIKER, profile=profile)
    assert not (tmp_path / "escaped.txt").exists()
    assert not Path("/tmp/escaped-fsc.txt").exists()
    assert not (tmp_path / "out").exists()  # refused before writing anything


def test_missing_template_and_bad_description_are_clear(tmp_path):
    folder = _user_target(tmp_path / "t", "x.txt")
    (folder / "s.j2").unlink()
    with pytest.raises(CodegenError, match="template 's.j2' not found"):
        load_target(folder)
    with pytest.raises(CodegenError, match="neither a built-in target"):
        load_target(tmp_path / "nowhere")


def keyword_machine(name: str = "class") -> Machine:
    """Ids that are keywords of C++ (int, class) and Python (if, None), a state and a
    transition sharing an id, and the machine's own name as a state id."""
    return Machine(name=name, states=[
        State("int", actions=[Action("delete"), Action("Robot")],
              transitions=[Transition("if", "None", "robot.b0"), Transition("int", "class")]),
        State("None", transitions=[Transition("class", "int", "!robot.b0")]),
        State("class", transitions=[Transition("None", "int")]),
    ])


@pytest.mark.parametrize("name", ["class", "Robot", "Controller"])
def test_keyword_ids_compile_in_cpp_and_import_in_python(tmp_path, name):
    machine = keyword_machine(name)
    cpp = generate(machine, "cpp", tmp_path / "cpp")
    done = subprocess.run(["make", "-s", "CXXFLAGS=-std=c++17 -O0 -Wall -Wextra -Werror"],
                          cwd=cpp.outdir, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    run = subprocess.run([str(cpp.outdir / cpp.program), "--steps", "3"],
                         input='{"b0": true}\n', capture_output=True, text=True, check=True)
    states = [line.split('"state": "')[1].split('"')[0] for line in run.stdout.splitlines()]
    assert states == ["int", "None", "None"]  # b0 stays true: None's !robot.b0 never holds
    py = generate(machine, "python", tmp_path / "py")
    controller_class, actions = load_python_controller(py)
    trace = controller_class(actions).run([{"b0": True}], 3)
    assert [line["state"] for line in trace] == states
    main = subprocess.run([sys.executable, "main.py", "--steps", "3"], cwd=py.outdir,
                          input='{"b0": true}\n', capture_output=True, text=True, check=True)
    assert main.stdout == run.stdout


def test_python_target_refuses_raw_cpp_condition():
    machine = Machine(name="M", states=[State("A", transitions=[
        Transition("RawT", "A", "robot.x->y", lang="cpp")])])
    with pytest.raises(CodegenError, match="RawT has a raw cpp condition"):
        generate(machine, "python", "/nonexistent/never-written")


def test_condition_errors_name_the_transition(tmp_path):
    machine = Machine(name="M", states=[State("A", transitions=[
        Transition("BadT", "A", "robot.ballknown && threshold")])])
    with pytest.raises(CodegenError) as info:  # no platform: `threshold` is nobody's constant
        generate(machine, "cpp", tmp_path / "out")
    assert info.value.diagnostics[0].element == "BadT"
    assert "threshold" in str(info.value)
    with pytest.raises(CodegenError, match="no states"):
        generate(Machine(name="Empty"), "cpp", tmp_path / "out2")


def test_free_text_cannot_inject_code(tmp_path):
    """The machine name and profile descriptions are free text: they reach generated comments
    and strings only as a safe one-line label."""
    from fsc.codegen.viewmodel import label

    evil = 'X"; int injected = 1; //\n#include </etc/passwd>\n"""; import os #'
    safe = label(evil)
    assert "\n" not in safe and '"' not in safe and "#" not in safe
    machine = Machine(name=evil, states=[State("A", transitions=[Transition("T", "A", "")])])
    cpp = generate(machine, "cpp", tmp_path / "cpp")
    text = (cpp.outdir / "controller.hpp").read_text()
    assert f'static constexpr const char* name = "{safe}";' in text
    assert "#include </etc" not in text
    done = subprocess.run(["make", "-s", "CXXFLAGS=-std=c++17 -O0 -Wall -Wextra -Werror"],
                          cwd=cpp.outdir, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    py = generate(machine, "python", tmp_path / "py")
    source = (py.outdir / f"{py.program}_controller.py").read_text()
    assert '"""; import os' not in source
    controller_class, _ = load_python_controller(py)
    assert controller_class.name == safe


def test_ids_that_are_not_identifiers_are_refused(tmp_path):
    machine = Machine(name="M", states=[State("A", actions=[Action("Kick(); evil")])])
    with pytest.raises(CodegenError, match="action id 'Kick\\(\\); evil' is not an identifier"):
        generate(machine, "cpp", tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_python_target_refuses_raw_python_condition(tmp_path):
    machine = Machine(name="M", states=[State("A", transitions=[
        Transition("RawT", "A", "__import__('os').system('true') == 0", lang="python")])])
    with pytest.raises(CodegenError, match="RawT has a raw python condition"):
        generate(machine, "python", tmp_path / "out")


def test_generated_python_runs_with_the_standard_library_alone(tmp_path):
    """No fsc, no engine, no designer: -S -E -s leaves only the standard library importable."""
    machine, profile = striker()
    py = generate(machine, "python", tmp_path / "py", design_path=STRIKER, profile=profile)
    probe = subprocess.run([sys.executable, "-S", "-E", "-s", "-c", "import fsc"],
                           capture_output=True, text=True)
    assert probe.returncode != 0  # the check below really runs without the package
    done = subprocess.run([sys.executable, "-S", "-E", "-s", "main.py", "--steps", "3"],
                          cwd=py.outdir, input='{"ballknown": true}\n{"ball.distance": 0.1}\n',
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    states = [line.split('"state": "')[1].split('"')[0] for line in done.stdout.splitlines()]
    assert states == ["SearchBallState", "GoToBallState", "KickState"]


def test_symlink_out_of_the_output_folder_is_refused(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    (out / "link").symlink_to(elsewhere)
    target = load_target(_user_target(tmp_path / "t", "link/listing.txt"))
    machine, profile = striker()
    with pytest.raises(CodegenError, match="leads outside the output folder"):
        generate(machine, target, out, design_path=STRIKER, profile=profile)
    assert not any(elsewhere.iterdir())


def test_cli_exit_codes(tmp_path):
    runner = CliRunner()
    missing = runner.invoke(generate_command, [str(tmp_path / "none.fsc")])
    assert missing.exit_code == 2
    notxml = tmp_path / "bad.fsc"
    notxml.write_text("this is not XML", encoding="utf-8")
    assert runner.invoke(generate_command, [str(notxml)]).exit_code == 2
    broken = tmp_path / "broken.fsc"
    broken.write_text(STRIKER.read_text().replace('target="KickState"', 'target="Nowhere"'),
                      encoding="utf-8")
    result = runner.invoke(generate_command, [str(broken), "-o", str(tmp_path / "o")])
    assert result.exit_code == 1 and "Nowhere" in result.output
    assert not (tmp_path / "o").exists()
    unknown = runner.invoke(generate_command, [str(STRIKER), "--target", "cobol"])
    assert unknown.exit_code == 2 and "neither a built-in target" in unknown.output
    ok = runner.invoke(generate_command, [str(STRIKER), "-o", str(tmp_path / "ok")])
    assert ok.exit_code == 0 and "generated cpp code" in ok.output
