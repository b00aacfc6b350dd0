"""What every ``fsc`` subcommand shares: exit codes, the one-line error style, output files.

Messages follow the compiler convention editors understand: ``FILE:LINE:COL: error: message``
when there is a place to point at, ``fsc CMD: error: message`` when there is none. No message
ever carries a Python traceback or an ``[Errno N]`` prefix.
"""

from __future__ import annotations

import errno
import os
import sys
from pathlib import Path
from typing import NoReturn

import click

from fsc.errors import error_message, error_place, not_a_folder, os_reason

__all__ = ["CONTEXT_SETTINGS", "EXIT_ERRORS", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK",
           "EXIT_UNUSABLE", "check_output_file", "error_message", "error_place", "fail",
           "not_a_folder", "os_reason", "refuse_overwriting", "write_file"]

# Every command takes -h as well as --help, however it is invoked: click caches a command's help
# option at its first use, so settings given only to the `fsc` group would be lost whenever the
# command ran on its own first (as in tests and embedding code).
CONTEXT_SETTINGS = {"help_option_names": ["-h", "--help"]}

EXIT_OK = 0
EXIT_ERRORS = 1
"""The design or its data has errors (or a build or step failed)."""
EXIT_UNUSABLE = 2
"""Unusable input: a file that cannot be read or written, a bad option (click uses 2 too)."""
EXIT_INTERNAL = 3
"""A bug in fsc itself (an exception nobody expected)."""
EXIT_INTERRUPTED = 130
"""Ctrl-C, as shells report a process ended by SIGINT (128 + 2)."""


def fail(command: str, message: str, status: int = EXIT_UNUSABLE) -> NoReturn:
    """Print ``fsc COMMAND: error: MESSAGE`` on standard error and exit with ``status``."""
    click.echo(f"fsc {command}: error: {message}", err=True)
    sys.exit(status)


def write_file(path: str | os.PathLike[str], data: bytes, command: str) -> None:
    """Write an output file atomically; an unwritable path exits 2 with the reason."""
    from fsc.io.atomic import atomic_write

    try:
        atomic_write(path, data)
    except OSError as exc:
        fail(command, f"cannot write {path}: {os_reason(exc, path)}")


def check_output_file(path: str | os.PathLike[str] | None, option: str, command: str) -> None:
    """Refuse an output file whose folder cannot hold it, before any work is done."""
    if path is None or str(path) == "-":
        return
    target = Path(path)
    if target.is_dir():
        fail(command, f"{option} {path}: it is a folder; name a file")
    folder = target.parent
    if not folder.is_dir():
        missing = FileNotFoundError(errno.ENOENT, "No such file or directory")
        fail(command, f"{option} {path}: {os_reason(missing, path)}")


def refuse_overwriting(out: str | os.PathLike[str] | None, option: str, command: str,
                       *sources: str | os.PathLike[str] | None) -> None:
    """Exit 2 when the output ``out`` is one of the input files (``--trace design.fsc``
    would replace the design with a trace)."""
    if out is None or str(out) == "-" or not Path(out).exists():
        return
    for source in sources:
        if source is not None and Path(source).exists() and Path(out).samefile(source):
            fail(command, f"{option} {out} is also an input here; writing it would destroy "
                 "it: name another file")
