"""Platform profiles: the built-in ones, loading by name or by path, and schema and TOML
errors that name the line."""

from __future__ import annotations

import pytest

from fsc.platform import ProfileError, builtin_profile_names, load_profile, parse_profile

PAPER_USES = {"ballknown", "ball.distance"}


def test_builtin_profiles():
    assert builtin_profile_names() == ["empty", "soccer"]
    empty = load_profile("empty")
    assert (empty.fields, empty.constants, empty.actions) == ({}, {}, {})
    assert set(empty.functions) == {"abs", "min", "max"}
    assert empty.builtin and empty.path.name == "empty.platform.toml"


def test_soccer_has_what_the_paper_and_a_soccer_robot_need():
    soccer = load_profile("soccer")
    types = {name: f.type for name, f in soccer.fields.items()}
    assert PAPER_USES <= set(types)
    for name, t in {"ballknown": "bool", "fallen": "bool", "ball.distance": "float",
                    "ball.angle": "float", "goal.distance": "float", "goal.angle": "float",
                    "pose.x": "float", "pose.y": "float", "pose.theta": "float"}.items():
        assert types[name] == t, name
    assert soccer.constants["threshold"].type == "float"
    assert soccer.constants["threshold"].value == 0.3
    for action in ("SearchObject", "GoToPose", "Kick", "Stand", "TurnToBall", "AlignToGoal",
                   "LookAtBall", "Dive", "StandUp"):
        description = soccer.actions[action].description
        assert description and "\n" not in description, action
    assert soccer.fields["ball.distance"].initial == 10.0
    assert soccer.fields["fallen"].initial is False
    assert (soccer.target, soccer.output, soccer.build_command) == ("cpp", "generated", "make")


def test_load_by_path_relative_to_the_design(tmp_path):
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "mine.platform.toml").write_text(
        'name = "mine"\n[codegen]\ntarget = "templates"\nheader = "mine.hpp"\n')
    design = tmp_path / "d.fsc"
    a = load_profile("robots/mine.platform.toml", design_path=design)
    b = load_profile("robots/mine", design_path=design)  # the suffix may be left out
    assert a == b and a.name == "mine"
    assert a.target == "templates" and a.path == tmp_path / "robots" / "mine.platform.toml"
    assert a.codegen["header"] == "mine.hpp"  # unknown [codegen] keys are kept


def test_unknown_profile_suggests_a_builtin(tmp_path):
    with pytest.raises(ProfileError, match="did you mean 'soccer'"):
        load_profile("Soccer ", design_path=tmp_path / "d.fsc")
    with pytest.raises(ProfileError, match="no file"):
        load_profile("nowhere.platform.toml", design_path=tmp_path / "d.fsc")


FULL = '''name = "full"
description = "every section"

[robot]
ready = "bool"
count = { type = "int", default = 2 }
arm.angle = "float"

[robot.wheel]
speed = { type = "float", description = "m/s" }

[constants]
limit = 4
gain = { type = "float", value = 1, description = "an int literal for a float" }
on = true

[functions.clamp]
params = ["float", "float", "float"]
returns = "float"
cpp = "fsc::clamp"
description = "clamp x to [lo, hi]"

[actions]
Go = "go"
Stop = { description = "stop", cpp_class = "StopAction" }

[codegen]
target = "python"
output = "out"

[build]
command = "make -j2"
cwd = "out"
'''


def test_every_section():
    p = parse_profile(FULL)
    assert {n: f.type for n, f in p.fields.items()} == {
        "ready": "bool", "count": "int", "arm.angle": "float", "wheel.speed": "float"}
    assert p.fields["count"].default == 2 and p.fields["wheel.speed"].description == "m/s"
    assert {n: (c.type, c.value) for n, c in p.constants.items()} == {
        "limit": ("int", 4), "gain": ("float", 1.0), "on": ("bool", True)}
    assert type(p.constants["gain"].value) is float
    clamp = p.functions["clamp"]
    assert (clamp.params, clamp.returns, clamp.cpp, clamp.builtin) == (
        ("float", "float", "float"), "float", "fsc::clamp", False)
    assert p.actions["Stop"].extra == {"cpp_class": "StopAction"}
    assert (p.target, p.output, p.build_command, p.build_dir) == ("python", "out", "make -j2",
                                                                  "out")


def _error(text: str) -> ProfileError:
    with pytest.raises(ProfileError) as info:
        parse_profile(text)
    return info.value


@pytest.mark.parametrize(("text", "line", "words"), [
    ('name = "x"\n[robot]\nready = "boolean"\n', 3, "unknown type 'boolean'"),
    ('name = "x"\n[robot]\nspeed = "flaot"\n', 3, "did you mean 'float'?"),
    ('name = "x"\n\n[robot.ball]\nangle = { type = "dbl" }\n', 4, "robot.ball.angle.type"),
    ('name = "x"\n[robot]\n_secret = "bool"\n', 3, "not a valid name"),
    ('name = "x"\n[robot]\nready = 3\n', 3, "a field is a type"),
    ('name = "x"\n[robot]\nready = { type = "bool", defualt = true }\n', 3,
     "did you mean 'default'?"),
    ('name = "x"\n[robot]\nready = { type = "bool", default = 1 }\n', 3, "not a bool"),
    ('name = "x"\n[constants]\nlimit = "four"\n', 3, "a constant is a number"),
    ('name = "x"\n[constants]\nlimit = { type = "int", value = 1.5 }\n', 3, "not an int"),
    ('name = "x"\n[constants]\nlimit = { type = "int" }\n', 3, "needs a value"),
    ('name = "x"\n[constants]\nabs = 1\n', 3, "name of a function"),
    ('name = "x"\n\n[functions.min]\nreturns = "int"\n', 3, "built-in function"),
    ('name = "x"\n[functions.f]\nparams = ["float"]\n', 2, "needs a return type"),
    ('name = "x"\n[functions.f]\nparams = "float"\nreturns = "int"\n', 3, "list of types"),
    ('name = "x"\n[actions]\nKick = 3\n', 3, "an action is a description"),
    ('name = "x"\n[actions]\n"Go Now" = "go"\n', 3, "not a valid name"),
    ('name = "x"\n[biuld]\ncommand = "make"\n', 2, "did you mean 'build'?"),
    ('name = "x"\n[build]\ncommand = 3\n', 3, "must be a string"),
    ('name = "x"\n[build]\ncmd = "make"\n', 3, "unknown key"),
    ('description = "no name"\n', 1, "needs a name"),
    ('name = "x"\nrobot = 3\n', 2, "must be a table"),
])
def test_schema_errors_name_the_line(text, line, words):
    err = _error(text)
    assert err.line == line, err
    assert words in err.message


def test_toml_syntax_errors_carry_line_and_column(tmp_path):
    path = tmp_path / "bad.platform.toml"
    path.write_text('name = "x"\n[robot]\nready = bool\n')
    with pytest.raises(ProfileError) as info:
        load_profile(str(path))
    err = info.value
    assert (err.file, err.line, err.column) == (str(path), 3, 9)
    assert str(err).startswith(f"{path}:3:9: invalid TOML:")
    assert _error('name = "x"\n[robot\n').line == 2
