"""Entry point of ``fsc``. Subcommands live in their own modules and are imported only when
used, so ``fsc check`` never pays for Qt or MuJoCo."""

from __future__ import annotations

import importlib
import sys

import click

# name -> (module, attribute, one-line help shown by `fsc --help`)
SUBCOMMANDS: dict[str, tuple[str, str, str]] = {
    "check": ("fsc.cli.check", "command", "Parse and check designs."),
    "run": ("fsc.cli.run", "command", "Run a design on inputs, a back end or a simulator."),
    "generate": ("fsc.cli.generate", "command", "Generate code from a design."),
    "build": ("fsc.cli.build", "command", "Generate, then build with the platform's command."),
    "export": ("fsc.cli.export", "command", "Export to SCXML, Graphviz or pictures."),
    "import": ("fsc.cli.import_", "command", "Import standard SCXML into an .fsc design."),
    "designer": ("fsc.cli.designer", "command", "Open the visual designer."),
}


class LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(SUBCOMMANDS))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in SUBCOMMANDS:
            module_name, attribute, _ = SUBCOMMANDS[name]
            try:
                module = importlib.import_module(module_name)
            except ModuleNotFoundError as exc:
                if exc.name != module_name:
                    raise
                return _unavailable(name)
            return getattr(module, attribute)
        return super().get_command(ctx, name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, SUBCOMMANDS[name][2]) for name in sorted(SUBCOMMANDS)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


def _unavailable(name: str) -> click.Command:
    @click.command(name, context_settings={"ignore_unknown_options": True})
    @click.argument("args", nargs=-1, type=click.UNPROCESSED)
    def stub(args: tuple[str, ...]) -> None:
        click.echo(f"fsc {name}: not available in this version yet", err=True)
        sys.exit(2)

    return stub


@click.group(cls=LazyGroup)
@click.version_option(package_name="fsc-designer")
def cli() -> None:
    """FSC Designer: visual finite state controllers for robots."""


def main() -> None:
    cli()


if __name__ == "__main__":
    main()
