"""``fsc generate``, ``build``, ``export``, ``import`` and ``designer`` on wrong and hostile
input: missing files, targets without templates, outputs that cannot be written, outputs
that would destroy a design; one clear line, a documented exit code, never a traceback."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cli_cases import (
    BROKEN_CONDITION,
    FLAT,
    assert_clean_failure,
    assert_usage_error,
    flat_on,
    fsc,
)

PROC = pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("flat.fsc").write_text(FLAT)
    return tmp_path


# ---- generate and build ----------------------------------------------------------------------


@pytest.mark.parametrize("name", ["generate", "build"])
def test_missing_design(work, name):
    assert_clean_failure(fsc(name, "nope.fsc"), 2,
                         "nope.fsc: error: cannot read: No such file or directory")


@pytest.mark.parametrize("name", ["generate", "build"])
def test_design_with_errors_writes_nothing(work, name):
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    result = fsc(name, "bad.fsc", "--target", "python", "-o", "out")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert result.stderr.startswith("bad.fsc:4:") and ": error: " in result.stderr
    assert not Path("out").exists()


def test_unknown_target(work):
    assert_clean_failure(fsc("generate", "flat.fsc", "--target", "rust"), 2,
                         "error: target 'rust': neither a built-in target (cabsl, cpp, python)")


def test_target_folder_without_templates(work):
    Path("mytarget").mkdir()
    line = assert_clean_failure(fsc("generate", "flat.fsc", "--target", "mytarget"), 2,
                                "target 'mytarget'")
    assert "target.toml" in line


@pytest.mark.parametrize("name", ["generate", "build"])
def test_target_folder_with_broken_target_toml(work, name):
    Path("mytarget").mkdir()
    Path("mytarget/target.toml").write_text('conditions = "cpp"\nname = "x\n')
    line = assert_clean_failure(fsc(name, "flat.fsc", "--target", "mytarget"), 2)
    # FILE:LINE:COL: error: like every other diagnostic, not tomllib's "(at line 2, ...)"
    assert line == f"{work / 'mytarget' / 'target.toml'}:2:10: error: invalid TOML: " \
        "Illegal character '\\n'", line


def test_target_toml_lacking_templates_points_at_the_table(work):
    Path("mytarget").mkdir()
    Path("mytarget/target.toml").write_text(
        'name = "x"\nconditions = "cpp"\n\n[templates]\ncontroller = "c.j2"\n')
    line = assert_clean_failure(fsc("generate", "flat.fsc", "--target", "mytarget"), 2)
    assert line == f"{work / 'mytarget' / 'target.toml'}:4:1: error: [templates] lacks " \
        "state, transition", line


def test_missing_target_named_by_the_profile_points_at_the_profile_line(work):
    Path("robot.platform.toml").write_text(
        'name = "robot"\n[robot]\ngo = "bool"\n[actions]\nBeep = "beep"\nWork = "work"\n'
        '[codegen]\noutput = "gen"\n  target = "nowhere"\n')
    Path("p.fsc").write_text(flat_on("robot.platform.toml"))
    line = assert_clean_failure(fsc("generate", "p.fsc"), 2)
    assert line.startswith("robot.platform.toml:9:3: error: target 'nowhere': neither a "
                           "built-in target"), line
    # named on the command line instead, there is no profile line to point at
    line = assert_clean_failure(fsc("generate", "p.fsc", "--target", "nowhere"), 2)
    assert line.startswith("error: target 'nowhere': neither"), line


SHEET = Path(__file__).resolve().parents[1] / "backends" / "sheet_target"


@pytest.mark.parametrize("name", ["generate", "build"])
@pytest.mark.parametrize("force", [False, True])
def test_a_template_mistake_is_reported_at_the_template_line(work, name, force):
    # without --force, fsc renders once to compare with the files there before writing;
    # a template mistake at that point was an internal error (exit 3)
    shutil.copytree(SHEET, "sheet")
    template = Path("sheet/transition.md.j2")
    template.write_text(template.read_text().replace("{{ t.index + 1 }}", "{{ loop.index }}"))
    result = fsc(name, "flat.fsc", "--target", "sheet", "-o", "out", *(["--force"] * force))
    line = assert_clean_failure(result, 1)
    assert line == f"{work / 'sheet' / 'transition.md.j2'}:1: error: template error: " \
        "'loop' is undefined", line
    assert not Path("out").exists()


def test_an_output_path_that_does_not_render_names_target_toml(work):
    shutil.copytree(SHEET, "sheet")
    description = Path("sheet/target.toml")
    description.write_text(description.read_text().replace(
        'path = "{{', 'path = "{{ nowhere }}{{'))
    line = assert_clean_failure(fsc("generate", "flat.fsc", "--target", "sheet"), 1)
    assert line.startswith(f"{work / 'sheet' / 'target.toml'}: error: '{{{{ nowhere }}}}"), line
    assert "'nowhere' is undefined" in line


@pytest.mark.parametrize("name", ["generate", "build"])
def test_output_folder_that_is_a_file(work, name):
    result = fsc(name, "flat.fsc", "--target", "python", "-o", "flat.fsc")
    assert_clean_failure(result, 2, "error: cannot generate into flat.fsc: it is a file")
    assert Path("flat.fsc").read_text() == FLAT


def test_output_folder_below_a_file(work):
    assert_clean_failure(fsc("generate", "flat.fsc", "--target", "python", "-o", "flat.fsc/x"),
                         2, "cannot generate into flat.fsc/x: flat.fsc is a file, not a folder")


@PROC
def test_output_folder_that_cannot_be_created(work):
    assert_clean_failure(fsc("generate", "flat.fsc", "--target", "python", "-o", "/proc/x"), 2,
                         "error: cannot write into /proc/x: ")


@pytest.mark.parametrize("name", ["generate", "build"])
def test_files_fsc_did_not_write_are_not_replaced_without_force(work, name):
    Path("main.py").write_text("print('my own program')\n")
    result = fsc(name, "flat.fsc", "--target", "python", "-o", ".")
    assert_clean_failure(result, 2, "error: not replacing main.py: fsc did not write it",
                         "--force")
    assert Path("main.py").read_text() == "print('my own program')\n"
    assert not Path("flat_controller.py").exists()  # nothing at all was written


def test_force_replaces_and_regenerating_needs_no_force(work):
    Path("main.py").write_text("print('my own program')\n")
    assert fsc("generate", "flat.fsc", "--target", "python", "-o", ".", "--force").exit_code == 0
    assert "generated from flat.fsc by fsc" in Path("main.py").read_text()
    Path("other.fsc").write_text(FLAT.replace('name="Flat"', 'name="Other"'))
    # files generated before, from this design or another one, are fsc's to replace
    for design in ("flat.fsc", "other.fsc"):
        result = fsc("generate", design, "--target", "python", "-o", ".")
        assert result.exit_code == 0, result.output


def test_build_folder_of_the_profile_that_does_not_exist(work):
    Path("robot.platform.toml").write_text(
        'name = "robot"\n[robot]\ngo = "bool"\n[actions]\nBeep = "beep"\nWork = "work"\n'
        '[codegen]\ntarget = "python"\noutput = "gen"\n[build]\ncommand = "true"\n'
        'cwd = "no_such_dir"\n')
    Path("r.fsc").write_text(flat_on("robot.platform.toml"))
    result = fsc("build", "r.fsc")
    assert_clean_failure(result, 2,
                         "fsc build: error: the build folder no_such_dir does not exist")


@pytest.mark.parametrize("seconds", ["0", "-1", "soon"])
def test_build_timeout_must_be_positive(work, seconds):
    assert_usage_error(fsc("build", "flat.fsc", "--timeout", seconds), "--timeout")


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals and sh")
def test_ctrl_c_during_a_build_stops_it_and_exits_130(work):
    # the build command sends the SIGINT a terminal's Ctrl-C would send to fsc
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "build", "flat.fsc",
                           "--target", "python", "-o", "out",
                           "--command", "sleep 0.2; kill -INT $PPID; sleep 5"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 130, proc.stderr
    cancelled, interrupted = proc.stderr.splitlines()[-2:]
    assert cancelled.startswith("build cancelled in ") and interrupted == "fsc build: interrupted"
    assert "Traceback" not in proc.stderr


def test_a_build_cancelled_before_it_started_never_runs(work):
    """Ctrl-C can land while the command is being launched; cancelling then must not start
    it afterwards (it did: wait() after cancel() ran the command anyway)."""
    from fsc.codegen import Build

    build = Build("touch ran", work, timeout=10)
    build.cancel()
    assert build.wait().status == "cancelled"
    assert not Path("ran").exists()


# ---- export ----------------------------------------------------------------------------------


def test_png_into_a_missing_folder(work):
    result = fsc("export", "flat.fsc", "--to", "png", "pictures/flat.png")
    assert_clean_failure(result, 2,
                         "fsc export: error: OUT pictures/flat.png: folder pictures does not exist")
    assert not Path("pictures").exists()


def test_export_below_a_file(work):
    assert_clean_failure(fsc("export", "flat.fsc", "--to", "svg", "flat.fsc/x.svg"), 2,
                         "flat.fsc is a file, not a folder")


def test_export_into_a_folder_is_a_usage_error(work):
    assert_usage_error(fsc("export", "flat.fsc", "--to", "svg", "."), "OUT", "is a directory")


@PROC
def test_export_where_no_file_can_be_created(work):
    assert_clean_failure(fsc("export", "flat.fsc", "--to", "dot", "/proc/flat.dot"), 2,
                         "fsc export: error: cannot write /proc/flat.dot: ")


def test_export_over_its_own_design_is_refused(work):
    assert_clean_failure(fsc("export", "flat.fsc", "--to", "svg", "flat.fsc"), 2,
                         "OUT flat.fsc is also an input here")
    assert Path("flat.fsc").read_text() == FLAT


def test_png_to_standard_output_is_refused(work):
    assert_clean_failure(fsc("export", "flat.fsc", "--to", "png", "-"), 2,
                         "PNG cannot go to standard output")


def test_unknown_format_is_a_usage_error(work):
    assert_usage_error(fsc("export", "flat.fsc", "--to", "jpg", "x.jpg"), "'jpg' is not one of")


def test_format_comes_from_the_suffix_without_to(work):
    result = fsc("export", "flat.fsc", "flat.svg")
    assert result.exit_code == 0, result.output
    assert b"<svg" in Path("flat.svg").read_bytes()
    result = fsc("export", "flat.fsc", "flat.dot")
    assert Path("flat.dot").read_text().lstrip().startswith("digraph")


def test_no_format_and_no_suffix_that_names_one(work):
    assert_clean_failure(fsc("export", "flat.fsc", "flat.txt"), 2,
                         "which format for flat.txt? Give --to scxml|dot|mermaid|svg|png")


def test_a_suffix_that_contradicts_to_is_warned_about(work):
    result = fsc("export", "flat.fsc", "--to", "svg", "flat.png")
    assert result.exit_code == 0
    assert "warning: writing svg into flat.png, whose suffix says png" in result.stderr
    assert b"<svg" in Path("flat.png").read_bytes()


def test_scxml_of_a_design_with_errors_exits_1(work):
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    result = fsc("export", "bad.fsc", "--to", "scxml", "bad.scxml")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert result.stderr.startswith("bad.fsc:4:")
    assert not Path("bad.scxml").exists()


def test_export_missing_design(work):
    assert_clean_failure(fsc("export", "nope.fsc", "--to", "svg", "x.svg"), 2,
                         "nope.fsc: error: cannot read")


# ---- import ----------------------------------------------------------------------------------


@pytest.fixture
def scxml(work):
    assert fsc("export", "flat.fsc", "--to", "scxml", "flat.scxml").exit_code == 0
    return Path("flat.scxml")


def test_import_missing_file(work):
    assert_clean_failure(fsc("import", "nope.scxml"), 2, "nope.scxml: error: cannot read")


def test_import_not_xml(work):
    Path("n.scxml").write_text("{}")
    assert_clean_failure(fsc("import", "n.scxml", "-o", "n.fsc"), 2, "n.scxml:1:1: error:")
    assert not Path("n.fsc").exists()


def test_import_never_overwrites_its_source(work):
    before = Path("flat.fsc").read_bytes()
    assert_clean_failure(fsc("import", "flat.fsc"), 2,
                         "flat.fsc is the file being imported")
    assert_clean_failure(fsc("import", "flat.fsc", "-o", "./flat.fsc"), 2,
                         "is the file being imported")
    assert Path("flat.fsc").read_bytes() == before


def test_import_keeps_an_existing_design_unless_named_with_o(scxml):
    before = Path("flat.fsc").read_bytes()
    assert_clean_failure(fsc("import", "flat.scxml"), 2,
                         "flat.fsc exists already: name the output with -o (-o flat.fsc replaces")
    assert Path("flat.fsc").read_bytes() == before
    result = fsc("import", "flat.scxml", "-o", "flat.fsc")
    assert result.exit_code == 0, result.output


def test_import_into_a_missing_folder(scxml):
    assert_clean_failure(fsc("import", "flat.scxml", "-o", "designs/x.fsc"), 2,
                         "-o designs/x.fsc: folder designs does not exist")


@PROC
def test_import_where_no_file_can_be_created(scxml):
    line = assert_clean_failure(fsc("import", "flat.scxml", "-o", "/proc/x.fsc"), 2,
                                "fsc import: error: cannot write /proc/x.fsc: ")
    assert ".x.fsc." not in line  # not the name of the temporary file


# ---- designer (every case is decided before Qt starts) --------------------------------------


def test_designer_missing_file(work):
    assert_clean_failure(fsc("designer", "nope.fsc"), 2,
                         "fsc designer: error: nope.fsc: no such file")


def test_designer_screenshot_of_an_unusable_design(work):
    Path("n.fsc").write_text("hello")
    assert_clean_failure(fsc("designer", "n.fsc", "--screenshot", "w.png"), 2,
                         "n.fsc:1:1: error: not an XML")


def test_designer_screenshot_into_a_missing_folder(work):
    assert_clean_failure(fsc("designer", "flat.fsc", "--screenshot", "shots/w.png"), 2,
                         "--screenshot shots/w.png: folder shots does not exist")


def test_designer_screenshot_needs_a_picture_name(work):
    assert_clean_failure(fsc("designer", "flat.fsc", "--screenshot", "w.txt"), 2,
                         "--screenshot w.txt: name a picture file (.png")


@pytest.mark.skipif(sys.platform in ("win32", "darwin"), reason="always has a window system")
def test_designer_without_a_display_is_one_line(work, monkeypatch):
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"):
        monkeypatch.delenv(name, raising=False)
    assert_clean_failure(fsc("designer", "flat.fsc"), 2,
                         "fsc designer: error: no display available", "--screenshot OUT.png")


def _screenshot_process(*args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True,
                          timeout=120, env=env | {"QT_QPA_PLATFORM": ""})


def test_designer_screenshot_leaves_stderr_clean(work):
    # the offscreen plugin's "does not support propagateSizeHints()" used to appear here
    proc = _screenshot_process("-m", "fsc.cli.main", "designer", "flat.fsc",
                               "--screenshot", "w.png")
    assert (proc.returncode, proc.stdout, proc.stderr) == (0, "wrote w.png\n", "")
    assert Path("w.png").stat().st_size > 0


def test_designer_screenshot_keeps_other_qt_warnings(work):
    # a warning raised while the screenshot is taken (the filter is installed) and one
    # before it (Qt's own handler): both still reach stderr, the offscreen noise does not
    script = ("import sys\n"
              "from PySide6.QtCore import qWarning\n"
              "from fsc.designer import app\n"
              "real = app.application\n"
              "def noisy():\n"
              "    qWarning('a warning worth seeing')\n"
              "    return real()\n"
              "app.application = noisy\n"
              "sys.exit(app.main('flat.fsc', 'w.png'))\n")
    proc = _screenshot_process("-c", script)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.splitlines() == ["a warning worth seeing"] * 2, proc.stderr


# ---- the safety net --------------------------------------------------------------------------


@pytest.fixture
def bug(monkeypatch):
    """A bug in fsc check: an exception nobody expected."""
    def broken(*args, **kw):
        raise RuntimeError("boom")

    monkeypatch.setattr("fsc.cli.check.check_file", broken)
    monkeypatch.delenv("FSC_DEBUG", raising=False)
    return monkeypatch


def test_a_bug_is_one_line_and_exit_3_not_a_traceback(work, bug):
    assert_clean_failure(fsc("check", "flat.fsc"), 3,
                         "fsc check: internal error: RuntimeError: boom", "FSC_DEBUG=1")


def test_fsc_debug_shows_the_bug_itself(work, bug):
    bug.setenv("FSC_DEBUG", "1")
    assert isinstance(fsc("check", "flat.fsc").exception, RuntimeError)
