"""Profile strings that reach generated code or a command are what they claim to be: a file
name, a header name, a C++ function name, a folder; deep nesting is one clear error."""

from __future__ import annotations

import pytest

from fsc.platform.profile import ProfileError, parse_profile

BASE = 'name = "p"\n'


@pytest.mark.parametrize(("text", "key"), [
    ('[codegen]\nactions_header = "a.hpp\\n\\tall: ; touch pwned"\n', "actions_header"),
    ('[codegen]\nactions_header = "../victim.hpp"\n', "actions_header"),
    ('[codegen]\nactions_header = "$(shell touch pwned).hpp"\n', "actions_header"),
    ('[codegen]\nincludes = ["x.hpp\\"\\n#include \\"/etc/passwd"]\n', "includes"),
    ('[codegen]\nincludes = ["/etc/passwd"]\n', "includes"),
    ('[codegen]\nincludes = ["../../outside.hpp"]\n', "includes"),
    ('[functions.f]\nparams = []\nreturns = "bool"\n'
     'cpp = "(std::system(\\"touch pwned\\"), true) || f"\n', "cpp"),
    ('[functions.f]\nparams = []\nreturns = "bool"\ncpp = "f();\\nint x"\n', "cpp"),
    ('[build]\ncommand = "make\\nrm -rf ~"\n', "command"),
    ('[codegen]\noutput = "out\\nx"\n', "output"),
])
def test_a_string_that_would_break_out_is_refused_at_its_line(text, key):
    with pytest.raises(ProfileError) as caught:
        parse_profile(BASE + text)
    assert key in caught.value.message
    assert caught.value.line is not None and caught.value.line >= 2


@pytest.mark.parametrize("text", [
    '[codegen]\nactions_header = "my_actions.hpp"\nincludes = ["fsc/angles.hpp", "cmath"]\n',
    '[functions.angle]\nparams = ["float"]\nreturns = "float"\ncpp = "::fsc::angle_diff"\n',
])
def test_ordinary_strings_still_pass(text):
    parse_profile(BASE + text)


@pytest.mark.parametrize("text", [
    "a = " + "[" * 3000 + "]" * 3000 + "\n",
    "[robot]\nx = " + "{ a = " * 3000 + "1" + " }" * 3000 + "\n",
    "[robot." + ".".join(["g"] * 3000) + "]\nx = \"bool\"\n",
])
def test_deep_nesting_is_one_error(text):
    with pytest.raises(ProfileError, match="nested more than"):
        parse_profile(BASE + text)
