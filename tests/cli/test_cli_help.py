"""``fsc --help``, ``fsc CMD --help`` and ``fsc --version`` read well for a first-time user."""

from __future__ import annotations

from importlib.metadata import version

import pytest
from cli_cases import fsc

from fsc.cli.main import SUBCOMMANDS

COMMANDS = sorted(SUBCOMMANDS)


@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_top_help_lists_commands_examples_and_exit_codes(flag):
    result = fsc(flag)
    assert result.exit_code == 0
    out = result.stdout
    assert out.startswith("Usage: fsc [OPTIONS] COMMAND")
    for name in COMMANDS:
        assert f"\n  {name} " in out
    examples = out[out.index("Examples:"):]
    assert "fsc check examples/striker.fsc" in examples
    assert "130 interrupted" in out and "2 unusable input" in out


@pytest.mark.parametrize("name", COMMANDS)
def test_each_command_has_a_one_line_summary_and_examples_of_itself(name):
    result = fsc(name, "--help")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].startswith(f"Usage: fsc {name} ")
    # the summary is one sentence right under the usage line, then a blank line
    assert lines[1] == "" and lines[2].strip() and lines[3] == ""
    examples = result.stdout[result.stdout.index("Examples:"):].splitlines()[1:]
    shown = [line.strip() for line in examples if line.startswith("    fsc ")]
    assert len(shown) >= 2 and all(line.startswith(f"fsc {name}") for line in shown)
    assert "Exit status:" in result.stdout
    assert fsc(name, "-h").stdout == result.stdout


@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version_names_the_installed_package(flag):
    result = fsc(flag)
    assert result.exit_code == 0
    assert result.stdout.strip() == f"fsc {version('fsc-designer')}"


def test_an_unknown_command_is_a_usage_error_with_the_list():
    result = fsc("chek", "x.fsc")
    assert result.exit_code == 2
    assert "No such command 'chek'" in result.stderr
    assert "Traceback" not in result.output
