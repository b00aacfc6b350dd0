"""Entry point of ``fsc``. Subcommands live in their own modules and are imported only when
used, so ``fsc check`` never pays for Qt or MuJoCo.

The group is also the last line of defence for the user: Ctrl-C ends any subcommand with a
one-line message and exit 130, and an exception nobody expected (a bug) with a one-line
message and exit 3 instead of a traceback (``FSC_DEBUG=1`` shows the traceback).
"""

from __future__ import annotations

import importlib
import os
import sys

import click

from fsc.cli.common import CONTEXT_SETTINGS, EXIT_INTERNAL, EXIT_INTERRUPTED

# name -> (module, attribute, one-line help shown by `fsc --help`)
SUBCOMMANDS: dict[str, tuple[str, str, str]] = {
    "check": ("fsc.cli.check", "command", "Parse and check designs."),
    "run": ("fsc.cli.run", "command", "Run a design on inputs, a back end or a simulator."),
    "generate": ("fsc.cli.generate", "command", "Generate code from a design."),
    "build": ("fsc.cli.build", "command", "Generate, then build with the platform's command."),
    "export": ("fsc.cli.export", "command", "Export to SCXML, Graphviz or pictures."),
    "import": ("fsc.cli.import_", "command", "Import SCXML or XABSL into .fsc designs."),
    "designer": ("fsc.cli.designer", "command", "Open the visual designer."),
    "diff": ("fsc.cli.diff", "command", "Show what changed between two designs."),
    "merge": ("fsc.cli.merge", "command", "Three-way merge of designs (git's merge driver)."),
    "test": ("fsc.cli.test", "command", "Replay saved runs of a design as regression tests."),
    "eval": ("fsc.cli.eval", "command", "Play designs on the same seeds and compare them."),
    "monitor": ("fsc.cli.monitor", "command", "Follow running controllers over the live link."),
}


class LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(SUBCOMMANDS))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in SUBCOMMANDS:
            module_name, attribute, _ = SUBCOMMANDS[name]
            return getattr(importlib.import_module(module_name), attribute)
        return super().get_command(ctx, name)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            # on a terminal the shell's "^C" echo has no newline: start a fresh line
            click.echo(("\n" if sys.stderr.isatty() else "") + f"{_who(ctx)}: interrupted",
                       err=True)
            raise click.exceptions.Exit(EXIT_INTERRUPTED) from None
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise
        except BrokenPipeError:
            raise  # the reader went away (`fsc run ... | head`): click ends quietly
        except Exception as exc:
            if os.environ.get("FSC_DEBUG"):
                raise
            click.echo(f"{_who(ctx)}: internal error: {type(exc).__name__}: {exc} "
                       "(a bug in fsc: please report it; FSC_DEBUG=1 shows the traceback)",
                       err=True)
            raise click.exceptions.Exit(EXIT_INTERNAL) from None

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, SUBCOMMANDS[name][2]) for name in sorted(SUBCOMMANDS)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


def _who(ctx: click.Context) -> str:
    return f"fsc {ctx.invoked_subcommand}" if ctx.invoked_subcommand else "fsc"


EPILOG = """\b
Examples:
  fsc check examples/striker.fsc
  fsc run examples/striker.fsc --inputs inputs.jsonl --trace trace.jsonl
  fsc generate examples/striker.fsc --target python -o striker-py
  fsc build examples/striker.fsc
  fsc export examples/striker.fsc --to png striker.png
  fsc designer examples/striker.fsc

\b
Exit status: 0 done, 1 the design or its data has errors (or the build or a step
failed), 2 unusable input or usage, 3 a bug in fsc, 130 interrupted (Ctrl-C).
Run 'fsc COMMAND --help' for the options of one command."""


@click.group("fsc", cls=LazyGroup, epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.version_option(None, "-V", "--version", package_name="fsc-designer",
                      message="%(prog)s %(version)s")
def cli() -> None:
    """FSC Designer: design robot behaviour as finite state controllers, check it, run it,
    generate code from it."""


def main() -> None:
    cli()


if __name__ == "__main__":
    main()
