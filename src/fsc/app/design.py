"""Opening a design: read the file, load the platform profile it names, check it.

Every front end (``fsc check``, ``run``, ``generate``, ``build``, ``export``, the designer)
opens a design through :func:`open_design`, so a profile that cannot be loaded is reported one
way everywhere: an error diagnostic, at the line of the profile file when the fault is inside
it, else at the design's ``platform`` attribute.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fsc.diagnostics import Diagnostic, error, has_errors, note, sort_key
from fsc.errors import FscError, error_message, error_place
from fsc.model import Machine

if TYPE_CHECKING:
    from fsc.engine import Engine
    from fsc.platform.profile import Profile

SCXML_HINT = "scxml-input"
"""Code of the note that says how to turn a standard SCXML file into a design."""


@dataclass
class OpenedDesign:
    """A design as read from its file, with its profile and everything said about it."""

    path: Path
    machine: Machine
    """The design to run, generate or export: with its includes resolved (SPEC section 8.3:
    states reused from other files appear as composites with full ids, ``fsc.includes``);
    the design itself when it includes nothing or an include failed (then ``ok`` is False)."""
    profile: Profile | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    """Reader, profile and checker diagnostics in file order (an SCXML hint last)."""
    design: Machine | None = None
    """The design as read from its file, ``src=`` states unresolved (what an editor edits
    and saves); None: the same as :attr:`machine`."""

    @property
    def as_read(self) -> Machine:
        return self.design if self.design is not None else self.machine

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        """Everything that is not an error (warnings and notes)."""
        return [d for d in self.diagnostics if not d.is_error]

    @property
    def ok(self) -> bool:
        return not has_errors(self.diagnostics)

    def refusal(self) -> list[Diagnostic]:
        """What to print when the design cannot be used: its errors and the SCXML hint."""
        return [d for d in self.diagnostics if d.is_error or d.code == SCXML_HINT]


def open_design(path: str | Path, platform: str | Profile | None = None, *,
                check: bool = True, solver: bool = False,
                solver_timeout_ms: int | None = None) -> OpenedDesign:
    """Read, load the profile, check (unless ``check=False``; with ``solver``, the guard
    analysis of :mod:`fsc.analysis` too, each query limited to ``solver_timeout_ms``).

    ``platform`` replaces the design's own: a built-in name or a path (relative to the design,
    as the attribute is), or a profile already loaded (``--platform`` resolves against the
    working folder: :func:`load_platform_option`). Raises :class:`fsc.errors.DesignLoadError`
    when the file cannot be used at all (unreadable, not XML, wrong root).
    """
    from fsc.io.fsc_format import read_fsc

    design = Path(path)
    file = str(path)
    loaded = read_fsc(design)
    machine = loaded.machine
    found: list[Diagnostic]
    profile: Profile | None
    if platform is not None and not isinstance(platform, str):
        profile, found = platform, []
    else:
        if platform is not None:
            machine.platform = platform
        profile, found = design_profile(machine, design, file)
    found += [d.at(file) for d in loaded.diagnostics]
    if check and solver:
        from fsc.analysis import DEFAULT_TIMEOUT_MS
        from fsc.analysis import check as check_with_solver

        found += check_with_solver(machine, profile=profile, file=file,
                                   timeout_ms=solver_timeout_ms or DEFAULT_TIMEOUT_MS)
    elif check:
        from fsc.checker import check as check_machine

        found += check_machine(machine, profile=profile, file=file)
    runnable = machine
    if any(True for _ in machine.includes()):
        from fsc.includes import resolve_includes

        resolution = resolve_includes(machine, design, profile=profile)
        if not check:  # the checker reports them itself (fsc.behaviour_rules)
            found += resolution.diagnostics
        if resolution.ok:
            runnable = resolution.machine
    found.sort(key=sort_key)
    found += scxml_hint(file, found)
    return OpenedDesign(design, runnable, profile, found,
                        None if runnable is machine else machine)


def open_engine(path: str | Path, **kw: Any) -> Engine:
    """Open a design and build the engine on it (``kw`` as :class:`fsc.engine.Engine` takes
    them; ``profile=`` replaces the design's own). A design with errors raises
    :class:`fsc.engine.EngineLoadError` naming the first one."""
    from fsc.engine import Engine, EngineLoadError

    opened = open_design(path, kw.pop("profile", None))
    if not opened.ok:
        first = opened.errors[0]
        raise EngineLoadError(first.message, file=first.file or str(path), line=first.line,
                              column=first.column, element=first.element)
    return Engine(opened.machine, profile=opened.profile, file=str(path), **kw)


def design_profile(machine: Machine, design: Path | None, file: str | None = None
                   ) -> tuple[Profile | None, list[Diagnostic]]:
    """The profile the design's ``platform`` attribute names (None without one) and, when it
    cannot be loaded, the one error that says why."""
    if not machine.platform:
        return None, []
    from fsc.platform import load_profile

    try:
        return load_profile(machine.platform, design_path=design), []
    except FscError as exc:
        message = error_message(exc)
        at_file, at_line, at_column = error_place(exc)
        if at_line is not None and at_file:
            # an error inside the profile file: point at its line there
            return None, [error(f"platform {machine.platform!r}: {message}", file=at_file,
                                line=at_line, column=at_column, code="bad-profile")]
        source = machine.source
        line, column = source.of("platform") if source else (None, None)
        if machine.platform not in message:
            message = f"platform {machine.platform!r}: {message}"
        return None, [error(message, file=file, line=line, column=column,
                            code="unknown-platform")]


class PlatformOptionError(FscError):
    """A ``--platform`` that names no usable profile; ``located`` is the line in the profile
    file that is at fault, when there is one."""

    def __init__(self, message: str, located: str | None = None) -> None:
        super().__init__(message)
        self.located = located


def load_platform_option(ref: str) -> Profile:
    """The profile a ``--platform NAME|PATH`` option names: a built-in name, or a path
    relative to the working folder (not to the design, as the design's own attribute is)."""
    from fsc.platform import load_profile

    try:
        return load_profile(ref)
    except FscError as exc:
        message = error_message(exc)
        file, line, column = error_place(exc)
        if line is not None and file:
            where = ":".join(str(p) for p in (file, line, column) if p is not None)
            raise PlatformOptionError(f"--platform {ref}: the profile has errors",
                                      f"{where}: error: {message}") from None
        raise PlatformOptionError(f"--platform {ref}: {message}") from None


def scxml_hint(path: str, diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """A standard SCXML file given where a design belongs fails with many errors (events,
    executable content): say, after them, how to turn it into a design."""
    if Path(path).suffix.lower() != ".scxml" or not has_errors(diagnostics):
        return []
    return [note(f"this looks like standard SCXML, not an .fsc design: 'fsc import {path}' "
                 "turns it into one", file=path, code=SCXML_HINT)]
