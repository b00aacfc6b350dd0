"""fsc.app: every front end opens a design the same way, so a profile that cannot be loaded is
the same error in fsc check, the code-generation pipeline and the designer's document."""

from __future__ import annotations

import pytest

from fsc.app import open_design, open_engine
from fsc.app.codegen import Stop, prepare
from fsc.engine import EngineLoadError

DESIGN = ('<?xml version="1.0" encoding="UTF-8"?>\n'
          '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" '
          'name="M"{platform}>\n'
          '  <state id="A" x="0" y="0">\n'
          '    <transition id="T" event="" cond="{cond}" target="A"/>\n'
          '  </state>\n</scxml>\n')


def design(tmp_path, cond="true", platform=""):
    path = tmp_path / "m.fsc"
    path.write_text(DESIGN.format(cond=cond, platform=f' platform="{platform}"' if platform
                                  else ""))
    return path


def test_an_unknown_profile_is_one_error_at_the_platform_attribute(tmp_path):
    path = design(tmp_path, platform="nosuch")
    opened = open_design(path)
    assert not opened.ok
    [problem] = opened.errors
    assert problem.code == "unknown-platform" and problem.line == 2
    assert "nosuch" in problem.message


def test_every_front_end_reports_it_the_same_way(tmp_path, qtbot):
    from fsc.designer.document import Document

    path = design(tmp_path, platform="nosuch")
    [problem] = open_design(path).errors
    with pytest.raises(Stop) as stop:
        prepare(path)
    assert stop.value.lines == [problem.format()] and not stop.value.unusable
    with pytest.raises(EngineLoadError, match="nosuch"):
        open_engine(path)
    document = Document.open(path)
    assert [d for d in document.diagnostics() if d.is_error] == [problem]


def test_a_platform_given_replaces_the_designs_own(tmp_path):
    path = design(tmp_path, cond="robot.ballknown", platform="nosuch")
    opened = open_design(path, "soccer")
    assert opened.ok and opened.profile is not None and opened.profile.name == "soccer"


def test_a_number_wins_in_the_run_panel_and_in_generated_cpp(tmp_path):
    """``robot.a && robot.a > 1``: ``a`` is a truth value and a number. The Run panel's manual
    robot and the code generator both make it a float: the panel offers a number, the
    generator refuses ``&&`` on it at its column (the typed language wants ``robot.a != 0``)."""
    from fsc.app.codegen import generate
    from fsc.conditions.fields import infer_fields
    from fsc.run import ManualSource, RunSession

    path = design(tmp_path, cond="robot.a &amp;&amp; robot.a &gt; 1 || robot.b &amp;&amp; "
                  "robot.c &lt; 2")
    opened = open_design(path)
    assert infer_fields(opened.machine) == {"a": "float", "b": "bool", "c": "float"}
    source = ManualSource()
    session = RunSession(opened.machine, None, source)
    source.set("a", 2.5)
    assert session.step().record.transition == "T"
    with pytest.raises(Stop) as refused:
        generate(prepare(path, "cpp", tmp_path / "out"))
    assert refused.value.lines == [f"{path}:4:39: error: transition T: '&&' needs bool "
                                   "operands, but this is float"]

    path.write_text(path.read_text().replace("robot.a &amp;&amp; robot.a &gt; 1",
                                             "robot.a != 0 &amp;&amp; robot.a &gt; 1"))
    result = generate(prepare(path, "cpp", tmp_path / "out"))
    robot = (result.outdir / "robot.hpp").read_text()
    assert all(f"Dynamic<{kind}> {name}" in robot
               for name, kind in (("a", "double"), ("b", "bool"), ("c", "double")))
