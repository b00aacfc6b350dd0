"""The `fsc` entry point lists every SPEC section 7 subcommand."""

from click.testing import CliRunner

from fsc.cli.main import cli


def test_help_lists_every_subcommand():
    result = CliRunner().invoke(cli, ["--help"])
    assert result.exit_code == 0
    for name in ("check", "run", "generate", "build", "export", "designer"):
        assert name in result.output
