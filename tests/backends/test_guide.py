"""docs/guide.md stays true: its example platform profile (tests/data/linebot.platform.toml)
loads and checks designs, the files it lists are the files in the repository, its own-templates
example (tests/backends/sheet_target) renders what it shows, template mistakes are reported with
file and line, and its deterministic commands still print what it pastes."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fsc.checker import check
from fsc.codegen import generate
from fsc.codegen.targets import CodegenError
from fsc.diagnostics import Severity
from fsc.io.fsc_format import read_fsc
from fsc.platform import load_profile

HERE = Path(__file__).parent
REPO = HERE.parents[1]
DATA = REPO / "tests" / "data"
GUIDE = (REPO / "docs" / "guide.md").read_text(encoding="utf-8")
SHEET = HERE / "sheet_target"


def blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", GUIDE, flags=re.S | re.M)


def block_after(marker: str, language: str) -> str:
    """The first ``language`` block after the text ``marker``."""
    start = GUIDE.index(marker)
    found = re.search(rf"^```{language}\n(.*?)^```", GUIDE[start:], flags=re.S | re.M)
    assert found, f"no {language} block after {marker!r}"
    return found.group(1)


def test_the_linebot_profile_loads_with_its_types_defaults_constants_and_actions():
    profile = load_profile("linebot.platform.toml", design_path=DATA / "linebot.fsc")
    assert profile.name == "linebot"
    assert {n: f.type for n, f in profile.fields.items()} == {
        "battery": "int", "line.left": "bool", "line.right": "bool", "line.offset": "float",
        "sonar.distance": "float", "wheel.ticks": "int"}
    assert profile.fields["battery"].initial == 100
    assert profile.fields["sonar.distance"].initial == 5.0
    assert profile.fields["wheel.ticks"].initial == 0
    assert {n: (c.type, c.value) for n, c in profile.constants.items()} == {
        "stop_distance": ("float", 0.25), "low_battery": ("int", 20),
        "ticks_per_turn": ("int", 360)}
    assert sorted(profile.actions) == ["Beep", "FollowLine", "GoHome", "SearchLine", "Stop"]
    assert (profile.target, profile.output, profile.build_command) == ("cpp", "generated", "make")


def test_the_linebot_design_checks_clean_against_its_profile():
    loaded = read_fsc(DATA / "linebot.fsc")
    profile = load_profile(loaded.machine.platform, design_path=DATA / "linebot.fsc")
    assert loaded.diagnostics == []
    assert check(loaded.machine, profile=profile) == []


def test_the_guides_mistakes_are_found_where_it_says(tmp_path):
    """The guide's mistakes.fsc, next to the profile: each mistake at its line and column."""
    shutil.copy(DATA / "linebot.platform.toml", tmp_path)
    design = tmp_path / "mistakes.fsc"
    design.write_text(block_after("`mistakes.fsc`, a design with one of each", "xml"), "utf-8")
    machine = read_fsc(design).machine
    found = check(machine, profile=load_profile(machine.platform, design_path=design))
    assert sorted((d.line, d.column, d.severity, d.element) for d in found) == [
        (4, 43, Severity.ERROR, "TypoT"), (5, 59, Severity.ERROR, "TypeT"),
        (6, 64, Severity.ERROR, "SyntaxT"), (7, 42, Severity.WARNING, "RawT"),
        (11, 17, Severity.ERROR, "Stop")]


def test_the_files_the_guide_lists_are_the_repositorys():
    assert block_after("a small line-following robot (it is", "toml") == \
        (DATA / "linebot.platform.toml").read_text("utf-8")
    assert block_after("This is `linebot.fsc`", "xml") == (DATA / "linebot.fsc").read_text("utf-8")
    assert block_after("`sheet/target.toml`:", "toml") == \
        (SHEET / "target.toml").read_text("utf-8")
    for name in ("controller.md.j2", "state.md.j2", "transition.md.j2"):
        assert block_after(f"`sheet/{name}`:", "jinja") == (SHEET / name).read_text("utf-8"), \
            name


def test_the_sheet_target_renders_what_the_guide_shows(tmp_path):
    machine = read_fsc(DATA / "linebot.fsc").machine
    profile = load_profile(machine.platform, design_path=DATA / "linebot.fsc")
    result = generate(machine, SHEET, tmp_path / "sheet-out", design_path=DATA / "linebot.fsc",
                      profile=profile)
    text = (tmp_path / "sheet-out" / "line_follower.md").read_text("utf-8")
    assert [p.name for p in result.written] == ["line_follower.md"]
    shown = dict(console_commands())["cat sheet-out/line_follower.md"]
    assert "\n".join(shown) + "\n" == text


@pytest.mark.parametrize(("change", "where", "what"), [
    (("{{ t.index + 1 }}", "{{ loop.index }}"), "transition.md.j2:1:",
     "template error: 'loop' is undefined"),
    (("{% else %}", "{% elsee %}"), "state.md.j2:7:", "template syntax error"),
])
def test_a_template_mistake_names_the_template_file_and_line(tmp_path, change, where, what):
    folder = tmp_path / "sheet"
    shutil.copytree(SHEET, folder)
    name = where.split(":")[0]
    (folder / name).write_text((folder / name).read_text("utf-8").replace(*change), "utf-8")
    machine = read_fsc(DATA / "linebot.fsc").machine
    profile = load_profile(machine.platform, design_path=DATA / "linebot.fsc")
    with pytest.raises(CodegenError) as caught:
        generate(machine, folder, tmp_path / "out", design_path=DATA / "linebot.fsc",
                 profile=profile)
    message = str(caught.value)
    assert f"{folder / where}" in message and what in message, message
    assert not (tmp_path / "out").exists()  # nothing written


def console_commands() -> list[tuple[str, list[str]]]:
    """(command, lines shown after it) for every ``$ ...`` line of the console blocks."""
    out = []
    for block in blocks("console"):
        current = None
        for line in block.splitlines():
            if line.startswith("$ "):
                current = (line[2:], [])
                out.append(current)
            elif current is not None:
                current[1].append(line)
    return out


# Commands whose output is fixed by SPEC (traces on standard output) or by the design
# (diagnostic positions); the others need a compiler, the simulator or a display, or print
# timings. Messages on standard error may be worded better over time: not compared.
CHECKED = ("fsc run linebot.fsc --inputs linebot.inputs.jsonl",
           "fsc run linebot.fsc --inputs linebot.inputs.jsonl --explain --trace trace.jsonl",
           "fsc check linebot.fsc", "fsc check mistakes.fsc", "fsc run div.fsc --inputs div.jsonl")


def test_the_guides_deterministic_commands_print_what_it_shows(tmp_path):
    for name in ("linebot.platform.toml", "linebot.fsc", "linebot.inputs.jsonl"):
        shutil.copy(DATA / name, tmp_path)
    (tmp_path / "mistakes.fsc").write_text(
        block_after("`mistakes.fsc`, a design with one of each", "xml"), "utf-8")
    (tmp_path / "div.fsc").write_bytes(
        b'<?xml version="1.0" encoding="UTF-8"?>\n<scxml xmlns="http://www.w3.org/2005/07/scxml"'
        b' version="1.0" name="Div">\n  <state id="A" x="0" y="0">\n    <transition id="ModT" '
        b'event="" cond="robot.n % robot.d == 0" target="A"/>\n  </state>\n</scxml>\n')
    (tmp_path / "div.jsonl").write_text('{"n": 4, "d": 2}\n{"d": 0}\n', "utf-8")
    commands = dict(console_commands())
    assert set(CHECKED) <= set(commands), set(CHECKED) - set(commands)
    for command in CHECKED:
        done = subprocess.run(
            [sys.executable, "-c", "from fsc.cli.main import main; main()", *command.split()[1:]],
            cwd=tmp_path, capture_output=True, text=True, timeout=120)
        got = done.stdout.splitlines()
        shown = [line for line in commands[command] if line != "…"]
        if command.startswith("fsc check"):
            # the positions and severities are the guide's claim; the wording may improve
            position = re.compile(r"[^:]+:\d+:\d+: \w+:")
            got = [m.group() for m in map(position.match, got + done.stderr.splitlines()) if m]
            shown = [position.match(line).group() for line in shown]
        else:
            shown = [line for line in shown if line.startswith("{")]
        position = 0
        for line in shown:  # the lines shown appear in order ("…" stands for lines left out)
            assert line in got[position:], f"{command}: {line!r} not in {got}"
            position = got.index(line, position) + 1
