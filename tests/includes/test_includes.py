"""Designs reused as states (SPEC section 8.3): flattening with full ids, constants and
overrides, and every include error at the ``src`` attribute."""

from pathlib import Path

from fsc.includes import inline_constants, resolve_includes
from fsc.io.fsc_format import read_fsc, read_fsc_bytes
from fsc.platform import load_profile

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"


def flat(name: str):
    path = BEHAVIOUR / name
    return resolve_includes(read_fsc(path).machine, path)


def test_a_file_included_twice_gets_two_sets_of_full_ids():
    result = flat("include_twice.fsc")
    assert result.diagnostics == []
    ids = [s.id for s in result.machine.all_states()]
    assert ids == ["Fall1", "Fall1.Rise", "Fall1.Settle", "Fall2", "Fall2.Rise",
                   "Fall2.Settle", "Play"]
    fall1 = result.machine.state("Fall1")
    assert fall1.initial == "Fall1.Rise" and fall1.src is None
    assert [t.id for t in fall1.children[0].transitions] == ["Fall1.UpT"]
    assert fall1.children[0].transitions[0].target == "Fall1.Settle"
    # the second include overrides settle; the first keeps the sub-design's own value
    assert result.machine.state("Fall1.Rise").transitions[0].cond == \
        "robot.upright && state.steps >= 1"
    assert result.machine.state("Fall2.Rise").transitions[0].cond == \
        "robot.upright && state.steps >= 0"
    assert [i.state for i in result.includes] == ["Fall1", "Fall2"]


def test_includes_two_deep_join_full_ids_recursively():
    result = flat("nested_outer.fsc")
    assert result.diagnostics == []
    ids = [s.id for s in result.machine.all_states()]
    assert ids == ["Match", "Match.Play", "Match.Fallen", "Match.Fallen.Rise",
                   "Match.Fallen.Settle"]
    assert result.machine.state("Match.Fallen").initial == "Match.Fallen.Rise"
    # the middle design's own condition reads its own constant, 5; the inner one gets 2
    back = result.machine.find_transition("Match.BackT")
    assert back is not None and back[1].cond == "robot.upright && state.steps > 5"
    assert result.machine.state("Match.Fallen.Rise").transitions[0].cond == \
        "robot.upright && state.steps >= 2"
    source = result.machine.state("Match.Fallen.Rise").source
    assert source is not None and source.file == str((BEHAVIOUR / "getup.fsc").resolve())


def test_the_including_design_is_not_changed():
    path = BEHAVIOUR / "include_twice.fsc"
    machine = read_fsc(path).machine
    resolve_includes(machine, path)
    assert machine == read_fsc(path).machine


def test_a_design_without_includes_is_returned_as_it_is():
    path = BEHAVIOUR / "getup.fsc"
    machine = read_fsc(path).machine
    assert resolve_includes(machine, path).machine is machine


def design(tmp_path: Path, name: str, body: str, attrs: str = "") -> Path:
    path = tmp_path / name
    path.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"{attrs}>\n'
        f'{body}\n</scxml>\n', encoding="utf-8")
    return path


def errors(path: Path):
    result = resolve_includes(read_fsc(path).machine, path)
    return [(Path(d.file).name, d.line, d.column, d.code, d.message) for d in result.diagnostics]


def test_missing_file_is_an_error_at_src(tmp_path):
    main = design(tmp_path, "main.fsc", '  <state id="A" src="nothere.fsc"/>')
    [(file, line, column, code, message)] = errors(main)
    assert (file, line, column, code) == ("main.fsc", 3, 22, "include-unreadable")
    assert "nothere.fsc" in message


def test_unreadable_file_is_an_error_at_src(tmp_path):
    (tmp_path / "bad.fsc").write_text("<scxml", encoding="utf-8")
    main = design(tmp_path, "main.fsc", '  <state id="A" src="bad.fsc"/>')
    [(_, line, column, code, _)] = errors(main)
    assert (line, column, code) == (3, 22, "include-unreadable")


def test_a_cycle_names_the_chain_of_files(tmp_path):
    design(tmp_path, "a.fsc", '  <state id="InB" src="b.fsc"/>')
    design(tmp_path, "b.fsc", '  <state id="X"/>\n  <state id="InC" src="c.fsc"/>')
    design(tmp_path, "c.fsc", '  <state id="InA" src="a.fsc"/>')
    [(file, line, column, code, message)] = errors(tmp_path / "a.fsc")
    assert (file, line, column, code) == ("c.fsc", 3, 24, "include-cycle")
    assert "a.fsc -> b.fsc -> c.fsc -> a.fsc" in message


def test_including_itself_is_a_cycle(tmp_path):
    main = design(tmp_path, "main.fsc", '  <state id="A" src="main.fsc"/>')
    [(_, _, _, code, message)] = errors(main)
    assert code == "include-cycle" and "main.fsc -> main.fsc" in message


def test_platform_mismatch_is_an_error(tmp_path):
    design(tmp_path, "sub.fsc", '  <state id="X"/>', ' platform="soccer"')
    main = design(tmp_path, "main.fsc", '  <state id="A" src="sub.fsc"/>')
    [(_, line, column, code, message)] = errors(main)
    assert (line, column, code) == (3, 22, "include-platform")
    assert "'soccer'" in message


def test_a_sub_design_without_platform_fits_any(tmp_path):
    design(tmp_path, "sub.fsc", '  <state id="X"/>')
    main = design(tmp_path, "main.fsc", '  <state id="A" src="sub.fsc"/>', ' platform="soccer"')
    assert errors(main) == []


def test_overrides_must_be_declared_and_of_the_constant_type(tmp_path):
    design(tmp_path, "sub.fsc", '  <datamodel>\n    <data id="n" expr="2"/>\n'
           '    <data id="f" expr="0.5"/>\n  </datamodel>\n  <state id="X"/>')
    main = design(tmp_path, "main.fsc",
                  '  <state id="A" src="sub.fsc">\n'
                  '    <param name="m" expr="1"/>\n'
                  '    <param name="n" expr="1.5"/>\n'
                  '    <param name="n" expr="true"/>\n'
                  '    <param name="f" expr="3"/>\n'
                  '    <param name="n" expr="robot.x"/>\n'
                  '  </state>')
    found = errors(main)
    assert [(line, column, code) for _, line, column, code, _ in found] == [
        (4, 18, "unknown-override"), (5, 27, "override-type"), (6, 27, "override-type"),
        (8, 27, "bad-override")]
    assert "declares no constant 'm'" in found[0][4]
    assert "is a float '1.5', but the constant is an int" in found[1][4]


def test_platform_constants_reach_a_sub_design_even_when_the_includer_shadows_them(tmp_path):
    design(tmp_path, "sub.fsc", '  <state id="X">\n    <transition id="T" event="" '
           'cond="robot.ball.distance &lt; threshold" target="X"/>\n  </state>',
           ' platform="soccer"')
    main = design(tmp_path, "main.fsc", '  <datamodel>\n    <data id="threshold" expr="5"/>\n'
                  '  </datamodel>\n  <state id="A" src="sub.fsc"/>', ' platform="soccer"')
    result = resolve_includes(read_fsc(main).machine, main, profile=load_profile("soccer"))
    assert result.diagnostics == []
    assert result.machine.state("A.X").transitions[0].cond == "robot.ball.distance < 0.3"


def test_inline_constants_replaces_names_only():
    consts = {"k": "-2", "t": "0.5"}
    assert inline_constants("robot.k > k && abs(t) < t2", consts) == \
        "robot.k > (-2) && abs(0.5) < t2"
    assert inline_constants("if (k < 1) return true;", consts) == \
        "if ((-2) < 1) return true;"
    assert inline_constants("k <", consts) == "k <"  # does not parse: left for the check


def test_include_of_a_state_with_children_is_refused(tmp_path):
    design(tmp_path, "sub.fsc", '  <state id="X"/>')
    main = design(tmp_path, "main.fsc",
                  '  <state id="A" src="sub.fsc">\n    <state id="C"/>\n  </state>')
    assert [code for *_, code, _ in errors(main)] == ["include-children"]
    assert read_fsc_bytes((tmp_path / "sub.fsc").read_bytes()).diagnostics == []
