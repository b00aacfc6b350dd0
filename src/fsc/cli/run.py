"""``fsc run FILE --inputs INPUTS.jsonl``: run a design, print or write its trace (SPEC §7).

Three modes, each one function; the stepping itself is :mod:`fsc.run`'s:

* :func:`run_engine`: the Python planner engine (``--backend engine``, the default), a
  :class:`fsc.run.RunSession` over recorded inputs;
* :func:`run_other_backend`: generated Python or C++, through
  ``fsc.codegen.backends.run_backend``;
* :func:`run_simulator`: ``--sim NAME``, any simulator of :mod:`fsc.run.simulator`'s registry,
  played by :func:`fsc.run.simulate.play`.

Inputs are one JSON object per step (dotted names or nested objects); a field keeps its last
value when a line omits it, and with ``--steps`` beyond the last line the last values hold.
Without a platform, actions are recorded in the trace and not run; ``--actions
MODULE:REGISTRY`` binds Python callables (``MODULE`` a module name or a ``.py`` path).

Every input line is checked against the platform's fields before the first step, so a bad
line is reported as ``INPUTS:LINE: error: ...`` whichever back end runs.

Exit status: 0 ran; 1 the design cannot run (errors in it) or a step failed; 2 unusable input
(an unreadable design, inputs or actions module, an output that cannot be written); 130
interrupted (Ctrl-C: the steps done are still written).
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import logging
import re
import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from fsc.app.design import open_design
from fsc.cli.common import (
    CONTEXT_SETTINGS,
    EXIT_ERRORS,
    EXIT_INTERRUPTED,
    EXIT_UNUSABLE,
    check_output_file,
    error_message,
    error_place,
    os_reason,
    refuse_overwriting,
)
from fsc.diagnostics import Diagnostic
from fsc.engine import EngineLoadError, StepError
from fsc.errors import DesignLoadError, FscError
from fsc.model import Machine
from fsc.run import RecordedSource, RunBlocked, RunSession, SourceError
from fsc.run.simulate import play
from fsc.run.simulator import (
    PlayerDesign,
    Simulator,
    SimulatorError,
    design_files,
    get_simulator,
    simulator_names,
)
from fsc.trace import InputRobot, StepRecord, TraceError, read_inputs, write_trace

if TYPE_CHECKING:
    from fsc.link import Publisher


class RunFailed(Exception):
    """Stop ``fsc run`` with a message and an exit status (records: the steps done).

    A message that starts with a location (``FILE:LINE:COL: error: ...``) is printed as it
    is, so editors can jump to it; any other gets the ``fsc run: error:`` prefix.
    """

    def __init__(self, message: str, status: int, records: list[StepRecord] | None = None):
        super().__init__(message)
        self.status = status
        self.records = records or []


def _located(file: str | None, line: int | None, column: int | None, message: str) -> str:
    where = ":".join(str(p) for p in (file, line, column) if p is not None)
    return f"{where}: error: {message}" if where else message


# ---- loading ----------------------------------------------------------------------------


def load_design(path: str) -> tuple[Machine, Any, list[Diagnostic]]:
    """The machine, its profile and the warnings; RunFailed when it cannot run."""
    try:
        opened = open_design(path)
    except DesignLoadError as exc:
        raise RunFailed(_located(exc.file or path, exc.line, exc.column, exc.message),
                        EXIT_UNUSABLE) from None
    if not opened.ok:
        raise RunFailed("\n".join(d.format() for d in opened.refusal()), EXIT_ERRORS)
    return opened.machine, opened.profile, opened.warnings


def load_actions(ref: str) -> Mapping[str, Any]:
    """``MODULE:NAME`` -> the mapping (an ActionRegistry or a dict) it names."""
    module_name, sep, attribute = ref.rpartition(":")
    if not sep or not module_name or not attribute:
        raise RunFailed(f"--actions {ref!r}: expected MODULE:REGISTRY", EXIT_UNUSABLE)
    try:
        if module_name.endswith(".py") or "/" in module_name:
            path = Path(module_name)
            spec = importlib.util.spec_from_file_location(path.stem, path)
            if spec is None or spec.loader is None or not path.is_file():
                raise RunFailed(f"--actions: no file {module_name}", EXIT_UNUSABLE)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
        else:
            if "" not in sys.path:
                sys.path.insert(0, "")  # like `python -m`: modules beside the user resolve
            module = importlib.import_module(module_name)
    except RunFailed:
        raise
    except Exception as exc:
        raise RunFailed(f"--actions: cannot import {module_name}: "
                        f"{type(exc).__name__}: {exc}", EXIT_UNUSABLE) from None
    registry = getattr(module, attribute, None)
    if not isinstance(registry, Mapping):
        raise RunFailed(f"--actions: {module_name} has no mapping named {attribute!r} "
                        "(an ActionRegistry or a dict of action id -> callable)", EXIT_UNUSABLE)
    return registry


def load_inputs(path: str, profile: Any) -> list[dict[str, Any]]:
    """The input lines, each checked against the platform's fields (or, without a platform,
    against the lines before it) before anything runs; RunFailed names ``FILE:LINE``."""
    try:
        inputs = read_inputs(path)
    except TraceError as exc:
        raise RunFailed(_trace_message(exc, path), EXIT_UNUSABLE) from None
    # read_inputs skips blank lines: map each input back to its line in the file
    text = Path(path).read_text(encoding="utf-8")
    linenos = [n for n, line in enumerate(text.splitlines(), 1) if line.strip()]
    robot = InputRobot.for_profile(profile)
    for lineno, line in zip(linenos, inputs, strict=True):
        try:
            robot.apply(line)
        except ValueError as exc:
            message = str(exc)
            if profile is not None and "platform declares" in message:
                message = message.replace("the platform", f"the platform {profile.name!r}")
            raise RunFailed(f"{path}:{lineno}: error: {message}", EXIT_UNUSABLE) from None
    return inputs


def _trace_message(exc: TraceError, path: str) -> str:
    """fsc.trace's ``FILE:LINE[:COL]: message`` as ``FILE:LINE[:COL]: error: message``."""
    cause = exc.__context__
    if isinstance(cause, OSError | UnicodeDecodeError):  # worded "cannot read: [Errno 2] ..."
        reason = os_reason(cause) if isinstance(cause, OSError) else "not UTF-8 text"
        return f"{path}: error: cannot read: {reason}"
    text = str(exc)
    if not text.startswith(f"{path}:"):
        return text
    match = re.match(r"(\d+(?::\d+)?): (.*)", text[len(path) + 1:], re.DOTALL)
    if match is None:
        return f"{path}: error: {text[len(path) + 1:].strip()}"
    return f"{path}:{match[1]}: error: {match[2]}"


# ---- modes ------------------------------------------------------------------------------


def run_engine(machine: Machine, profile: Any, inputs: list[dict[str, Any]], steps: int,
               *, file: str, inputs_path: str = "-", explain: bool = False,
               actions: Mapping | None = None, on_error: str = "raise",
               on_record: Callable[[StepRecord], None] | None = None,
               link: Publisher | None = None,
               record_inputs: bool = False) -> list[StepRecord]:
    """Run ``steps`` steps on the Python engine, feeding ``inputs`` line by line. With
    ``on_record`` each record goes there as it is made and none is kept (the list is
    empty): a run of 10^9 steps needs no more memory than one of ten. With ``link`` each
    record is also published to the live link's viewers (SPEC section 9); with
    ``record_inputs`` each record holds the robot's field values of its step."""
    source = RecordedSource(inputs_path, inputs, steps=steps)
    kept: list[StepRecord] = []
    if on_record is None and record_inputs:  # the records kept are the ones with inputs
        on_record = kept.append
    keep_records = on_record is None
    if link is not None:
        from fsc.link.run import publishing

        on_record = publishing(link, profile, on_record, inputs=inputs)
    session: RunSession | None = None
    if record_inputs and on_record is not None:
        then = on_record

        def on_record(record: StepRecord) -> None:  # the values the step's conditions saw
            assert session is not None
            then(record._replace(inputs=session.input_values()))
    try:
        session = RunSession(machine, profile, source, file=file, explain=explain,
                             actions=actions, on_error=on_error,
                             keep_records=keep_records, on_record=on_record)
    except RunBlocked as exc:
        cause = exc.__cause__
        if isinstance(cause, EngineLoadError):
            raise RunFailed(_located(cause.file, cause.line, cause.column, cause.message),
                            EXIT_ERRORS) from None
        raise RunFailed(f"{file}: error: {exc}", EXIT_ERRORS) from None
    try:
        session.run()
    except RunBlocked as exc:
        cause = exc.__cause__
        if isinstance(cause, SourceError):  # checked by load_inputs: an action reshaped it
            raise RunFailed(f"{file}: error: step {source.position}: its input no longer fits "
                            f"the robot an action changed: {cause.__cause__}", EXIT_ERRORS,
                            session.records) from None
        raise RunFailed(f"{file}: error: {exc}", EXIT_ERRORS, kept or session.records) \
            from None
    except KeyboardInterrupt:
        raise RunFailed(f"interrupted after {session.steps_made} steps", EXIT_INTERRUPTED,
                        kept or session.records) from None
    return kept or session.records


def run_other_backend(backend: str, machine: Machine, profile: Any,
                      inputs: list[dict[str, Any]], steps: int, *, file: str,
                      explain: bool = False, record_inputs: bool = False,
                      link: tuple[int | None, str, int] = (None, "127.0.0.1", 0)
                      ) -> list[StepRecord]:
    """Run on generated code: ``fsc.codegen.backends.run_backend`` returns trace dicts.
    ``link`` (port, host, viewers to wait for): the generated program itself publishes its
    steps live (SPEC section 9) and says where on stderr."""
    from fsc.codegen.backends import run_backend

    port, host, wait = link
    extra = ["--record-inputs"] if record_inputs else []
    if port is not None:
        extra += ["--link", str(port), "--link-host", host, "--link-wait", str(wait)]
        explain = True  # the link's records say 'checked'
    try:
        lines = run_backend(backend, machine, profile, inputs, steps, Path(file), explain,
                            extra=extra, stderr_through=port is not None)
        return [StepRecord.from_json_dict(line) for line in lines]
    except FscError as exc:
        message = f"--backend {backend}: {error_message(exc)}"
        at_file, line, column = error_place(exc)
        if line is not None:  # the element that cannot run there
            raise RunFailed(_located(at_file or file, line, column, message),
                            EXIT_ERRORS) from None
        raise RunFailed(f"{file}: error: {message}", EXIT_ERRORS) from None
    except ValueError as exc:
        raise RunFailed(f"--backend {backend} gave a bad trace line: {exc}",
                        EXIT_ERRORS) from None


# ---- output -----------------------------------------------------------------------------


def emit(records: list[StepRecord], trace: str | None, pretty: bool) -> None:
    if trace is not None:
        import io

        from fsc.io.atomic import atomic_write

        text = io.StringIO()
        write_trace(records, text)
        try:
            atomic_write(trace, text.getvalue().encode("utf-8"))
        except OSError as exc:
            raise RunFailed(f"cannot write --trace {trace}: {os_reason(exc, trace)}",
                            EXIT_UNUSABLE) from None
    elif pretty:
        print_table(records)
    else:
        write_trace(records, sys.stdout)


def print_table(records: list[StepRecord]) -> None:
    from rich.console import Console
    from rich.table import Table

    explain = any(r.checked is not None for r in records)
    table = Table("step", "state", "active", "actions", "transition")
    if explain:
        table.add_column("checked")
    for r in records:
        row = [str(r.step), r.state, " > ".join(r.active), ", ".join(r.actions),
               r.transition or "-"]
        if explain:
            row.append(", ".join(f"{t}={'?' if v is None else str(v).lower()}"
                                 for t, v in r.checked or ()))
        table.add_row(*row)
    Console().print(table)


# ---- the command ------------------------------------------------------------------------


EPILOG = """\b
Examples:
  fsc run striker.fsc --inputs inputs.jsonl
  fsc run striker.fsc --inputs inputs.jsonl --steps 100 --trace trace.jsonl
  fsc run striker.fsc --inputs inputs.jsonl --explain --pretty
  fsc run striker.fsc --inputs inputs.jsonl --backend cpp
  fsc run striker.fsc --inputs inputs.jsonl --link 5555 --link-wait 1
  fsc run striker.fsc --sim soccer --episodes 3 --picture episode.png
  fsc run striker.fsc --sim soccer --sim-option opponent=baseline
  fsc run striker.fsc --sim soccer2 --sim-option teammate=keeper.fsc --trace-dir traces
  fsc run --home striker.fsc,keeper.fsc --away baseline --trace-dir traces

\b
INPUTS.jsonl holds one JSON object per step, e.g.
  {"ballknown": true, "ball": {"distance": 0.4}}
  {"ball.distance": 0.2}
A field keeps its last value when a line leaves it out.
Exit status: 0 ran, 1 the design cannot run or a step failed, 2 unusable input
or usage, 130 interrupted (the steps done are still written)."""


@click.command("run", epilog=EPILOG, context_settings=CONTEXT_SETTINGS)
@click.argument("file", type=click.Path(dir_okay=False), required=False)
@click.option("--inputs", "inputs_path", type=click.Path(dir_okay=False), metavar="INPUTS.jsonl",
              help="JSON Lines: one object of robot field values per step.")
@click.option("--steps", type=click.IntRange(min=1), metavar="N",
              help="Number of steps (default: one per input line; last values hold).")
@click.option("--trace", "trace_path", type=click.Path(dir_okay=False), metavar="OUT.jsonl",
              help="Write the trace here instead of printing it.")
@click.option("--home", "home", metavar="A.fsc[,B.fsc]",
              help="Two a side (--sim soccer2) instead of FILE: the home players' designs "
                   "(one: it plays both).")
@click.option("--away", "away", metavar="still|baseline|C.fsc[,D.fsc]",
              help="--home / --sim soccer2: the away players (default still).")
@click.option("--trace-dir", "trace_dir", type=click.Path(file_okay=False), metavar="DIR",
              help="--sim with a team: write each controller's trace to DIR/PLAYER.jsonl "
                   "(home1 is FILE's design; PLAYER-2.jsonl ... for later episodes).")
@click.option("--explain", is_flag=True,
              help="Record every condition evaluated in each step, with its value.")
@click.option("--actions", "actions_ref", metavar="MODULE:REGISTRY",
              help="Bind Python actions (an ActionRegistry or a dict in MODULE).")
@click.option("--backend", type=click.Choice(["engine", "python", "cpp"]), default="engine",
              show_default=True, help="Run on the engine or on generated code.")
@click.option("--on-error", type=click.Choice(["raise", "log"]), default="raise",
              show_default=True, help="A failing action or condition: stop, or log and go on.")
@click.option("--pretty", is_flag=True, help="Print a table instead of JSON Lines.")
@click.option("--sim", metavar="NAME",
              help="Play episodes on a simulated robot instead of inputs (built in: "
                   f"{', '.join(simulator_names())}); --steps is then the episode length "
                   "(soccer: 1800 steps = 45 s).")
@click.option("--episodes", type=click.IntRange(min=1), default=1, show_default=True, metavar="N",
              help="--sim: how many episodes (seeds S, S+1, ...).")
@click.option("--seed", type=int, default=0, show_default=True, help="--sim: the first seed.")
@click.option("--sim-option", "sim_option", multiple=True, metavar="NAME=VALUE",
              help="--sim: an option of the simulator (soccer: opponent=still|baseline; "
                   "soccer2: teammate=same|still|baseline|DESIGN.fsc, "
                   "opponent=still|baseline|DESIGN.fsc[,DESIGN.fsc]); repeat for several.")
@click.option("--picture", "picture_path", type=click.Path(dir_okay=False), metavar="OUT.png",
              help="--sim: write a top-down PNG of the episode (paths coloured by state).")
@click.option("--link", "link_port", type=click.IntRange(0, 65535), metavar="PORT",
              help="Publish each step live to viewers (fsc monitor, the designer) on this "
                   "TCP port (0: any free port, printed); records then have 'checked'.")
@click.option("--link-host", default="127.0.0.1", show_default=True, metavar="HOST",
              help="--link: the address to listen on (0.0.0.0: every network).")
@click.option("--link-wait", type=click.IntRange(min=0), default=0, show_default=True,
              metavar="N", help="--link: wait until N viewers are connected before the "
                                "first step.")
@click.option("--record-inputs", is_flag=True,
              help="Each record also holds the robot's field values of its step "
                   "(\"inputs\": the input columns of a trace table), on every back end.")
@click.option("--save-test", "test_path", type=click.Path(dir_okay=False), metavar="OUT.jsonl",
              help="Also save the run as a regression test (the trace with each step's "
                   "inputs) for fsc test.")
def command(file: str, inputs_path: str | None, steps: int | None, trace_path: str | None,
            explain: bool, actions_ref: str | None, backend: str, on_error: str,
            pretty: bool, sim: str | None = None, episodes: int = 1, seed: int = 0,
            sim_option: tuple[str, ...] = (), picture_path: str | None = None,
            trace_dir: str | None = None,
            test_path: str | None = None, link_port: int | None = None,
            link_host: str = "127.0.0.1", link_wait: int = 0,
            record_inputs: bool = False, home: str | None = None,
            away: str | None = None) -> None:
    """Run FILE on robot inputs and print or write its trace (JSON Lines)."""
    logging.basicConfig(format="fsc run: %(message)s", stream=sys.stderr)
    try:
        file, sim, sim_option = team_spelling(file, home, away, sim, sim_option)
    except RunFailed as exc:
        _report(exc)
        sys.exit(exc.status)
    records: list[StepRecord] = []
    # an output that cannot be written is refused before the run, not after it
    check_output_file(trace_path, "--trace", "run")
    check_output_file(picture_path, "--picture", "run")
    check_output_file(test_path, "--save-test", "run")
    refuse_overwriting(trace_path, "--trace", "run", file, inputs_path)
    refuse_overwriting(picture_path, "--picture", "run", file, inputs_path)
    refuse_overwriting(test_path, "--save-test", "run", file, inputs_path)
    try:
        machine, profile, warnings = load_design(file)
        for w in warnings:
            click.echo(w.format(), err=True)
        if sim is not None:
            if inputs_path or actions_ref:
                raise RunFailed("--sim drives the design from the simulator, with its own "
                                "actions: leave out --inputs and --actions", EXIT_UNUSABLE)
            run_simulator(machine, profile, file=file, sim=sim, episodes=episodes, seed=seed,
                          options=sim_options(sim_option), steps=steps, trace=trace_path,
                          picture=picture_path, explain=explain, save_test=test_path,
                          link=(link_port, link_host, link_wait), trace_dir=trace_dir,
                          backend=backend, record_inputs=record_inputs)
            return
        if trace_dir is not None:
            raise RunFailed("--trace-dir writes one trace per player of a --sim team: "
                            "use --trace", EXIT_UNUSABLE)
        inputs = load_inputs(inputs_path, profile) if inputs_path else []
        if steps is None:
            if not inputs_path:
                raise RunFailed("nothing to run: give --inputs INPUTS.jsonl or --steps N",
                                EXIT_UNUSABLE)
            if not inputs:
                raise RunFailed(f"nothing to run: {inputs_path} has no input lines "
                                "(give --steps N to run on the fields' defaults)",
                                EXIT_UNUSABLE)
            steps = len(inputs)
        refuse_overwriting(trace_path, "--trace", "run", getattr(profile, "path", None),
                           _module_file(actions_ref))
        if backend == "engine":
            actions = load_actions(actions_ref) if actions_ref else None
            with _linked(link_port, link_host, link_wait, machine, profile, file) as link:
                explain = explain or link is not None  # the link's records say 'checked'
                if not pretty and test_path is None:  # nothing needs the records afterwards
                    _stream_engine(machine, profile, inputs, steps, file=file,
                                   explain=explain, actions=actions, on_error=on_error,
                                   trace=trace_path, link=link, record_inputs=record_inputs)
                    return
                records = run_engine(machine, profile, inputs, steps, file=file,
                                     explain=explain, actions=actions, on_error=on_error,
                                     link=link, record_inputs=record_inputs)
        else:
            if actions_ref:
                raise RunFailed(f"--actions binds Python actions for --backend engine only, "
                                f"not --backend {backend}", EXIT_UNUSABLE)
            records = run_other_backend(backend, machine, profile, inputs, steps, file=file,
                                        explain=explain, record_inputs=record_inputs,
                                        link=(link_port, link_host, link_wait))
    except RunFailed as exc:
        if exc.records:  # the steps before the failure, for debugging it
            _emit_or_exit(exc.records, trace_path, pretty)
        _report(exc)
        if exc.records and trace_path is not None:
            _written(exc.records, trace_path)
        sys.exit(exc.status)
    _emit_or_exit(records, trace_path, pretty)
    if trace_path is not None:
        _written(records, trace_path)
    if test_path is not None:
        _save_test(test_path, machine, records, inputs, f"inputs {inputs_path or 'none'}")


@contextlib.contextmanager
def _linked(port: int | None, host: str, wait: int, machine: Machine, profile: Any,
            file: str) -> Iterator[Publisher | None]:
    """``--link PORT``: a publisher for the run (None without), closed when it ends after
    sending what is queued."""
    if port is None:
        yield None
        return
    from fsc.link.run import publisher_for

    try:
        publisher = publisher_for(machine, profile, port, file=file, host=host)
    except OSError as exc:
        raise RunFailed(f"--link {port}: cannot listen on {host}:{port}: {os_reason(exc)}",
                        EXIT_UNUSABLE) from None
    click.echo(f"fsc run: publishing on {host}:{publisher.port}", err=True)
    try:
        if wait:
            click.echo(f"fsc run: waiting for {wait} viewer(s)", err=True)
            publisher.wait_for_viewers(wait)
        yield publisher
    finally:
        publisher.close(timeout=2.0)


@contextlib.contextmanager
def _team_linked(simulator: Simulator, link: tuple[int | None, str, int], machine: Machine,
                 profile: Any, file: str, options: Mapping[str, Any]
                 ) -> Iterator[dict[str, Publisher]]:
    """``--link PORT`` on a team simulator: a publisher for each other player that plays a
    design, on PORT+1, PORT+2, ... in player order (PORT 0: any free port each, printed), so
    a viewer can follow every controller at once; FILE's player is on PORT itself."""
    port, host, wait = link
    if port is None or not simulator.players:
        yield {}
        return
    from fsc.link.run import publisher_for

    publishers: dict[str, Publisher] = {}
    try:
        designs = simulator.player_designs(machine, profile, file, options)
        for offset, (key, design) in enumerate(list(designs.items())[1:], 1):
            at = port + offset if port else 0
            try:
                publishers[key] = publisher_for(design.machine, design.profile, at,
                                                file=design.file, host=host)
            except OSError as exc:
                raise RunFailed(f"--link {port}: {key} cannot listen on {host}:{at}: "
                                f"{os_reason(exc)}", EXIT_UNUSABLE) from None
            click.echo(f"fsc run: {key} publishing on {host}:{publishers[key].port}",
                       err=True)
        for key, publisher in publishers.items():
            if wait:
                click.echo(f"fsc run: {key}: waiting for {wait} viewer(s)", err=True)
                publisher.wait_for_viewers(wait)
        yield publishers
    finally:
        for publisher in publishers.values():
            publisher.close(timeout=2.0)


@contextlib.contextmanager
def _generated(backend: str, machine: Machine, profile: Any, file: str) -> Iterator[Any]:
    """``--sim`` with ``--backend python|cpp``: the planner that runs the generated program
    in lockstep with the simulator (None for the engine)."""
    if backend == "engine":
        yield None
        return
    from fsc.run.sil import generated_planner

    click.echo(f"fsc run: building the {backend} controller", err=True)
    with generated_planner(backend, machine, profile, file=file) as planner:
        yield planner


TEAM_SIMULATOR = "soccer2"


def team_spelling(file: str | None, home: str | None, away: str | None, sim: str | None,
                  sim_option: tuple[str, ...]) -> tuple[str, str | None, tuple[str, ...]]:
    """``--home A.fsc,B.fsc [--away X]`` as what it stands for: FILE ``A.fsc`` with
    ``--sim soccer2 --sim-option teammate=B.fsc [--sim-option opponent=X]``."""
    given = {pair.partition("=")[0].strip() for pair in sim_option}
    if home is not None:
        if file is not None:
            raise RunFailed(f"give the home designs either as FILE or with --home, not both "
                            f"({file} and --home {home})", EXIT_UNUSABLE)
        if sim not in (None, TEAM_SIMULATOR):
            raise RunFailed(f"--home plays --sim {TEAM_SIMULATOR}, not --sim {sim}",
                            EXIT_UNUSABLE)
        files = design_files(home)
        if not 1 <= len(files) <= 2:
            raise RunFailed(f"--home {home}: one or two design files (two a side)",
                            EXIT_UNUSABLE)
        if len(files) == 2:
            if "teammate" in given:
                raise RunFailed("--home names the teammate: leave out --sim-option teammate=",
                                EXIT_UNUSABLE)
            sim_option += (f"teammate={files[1]}",)
        file, sim = files[0], TEAM_SIMULATOR
    if away is not None:
        if sim != TEAM_SIMULATOR:
            raise RunFailed(f"--away goes with --home (or --sim {TEAM_SIMULATOR})",
                            EXIT_UNUSABLE)
        if "opponent" in given:
            raise RunFailed("--away names the opponents: leave out --sim-option opponent=",
                            EXIT_UNUSABLE)
        sim_option += (f"opponent={away}",)
    if file is None:
        raise click.UsageError("Missing argument 'FILE' (or --home A.fsc,B.fsc).")
    return file, sim, sim_option


def _module_file(actions_ref: str | None) -> str | None:
    """The ``.py`` file ``--actions FILE.py:NAME`` reads, if it names one."""
    module = (actions_ref or "").rpartition(":")[0]
    return module if module.endswith(".py") or "/" in module else None


def _stream_engine(machine: Machine, profile: Any, inputs: list[dict[str, Any]], steps: int,
                   *, file: str, explain: bool, actions: Mapping | None, on_error: str,
                   trace: str | None, link: Publisher | None = None,
                   record_inputs: bool = False) -> None:
    """Run on the engine writing each trace line as the step is made, to ``trace`` (replaced
    atomically when the run ends, the steps done included when it fails) or stdout."""
    import io

    from fsc.io.atomic import atomic_open

    done: list[StepRecord] = []  # the last record only, for the closing message
    count = [0]

    def run_into(write: Callable[[str], object]) -> RunFailed | None:
        def on_record(record: StepRecord) -> None:
            write(record.to_json() + "\n")
            done[:] = [record]
            count[0] += 1
        try:
            run_engine(machine, profile, inputs, steps, file=file, explain=explain,
                       actions=actions, on_error=on_error, on_record=on_record, link=link,
                       record_inputs=record_inputs)
        except RunFailed as exc:
            return exc
        return None

    failed: RunFailed | None
    if trace is None:
        failed = run_into(sys.stdout.write)
    else:
        try:
            with atomic_open(trace) as handle:
                text = io.TextIOWrapper(handle, encoding="utf-8", newline="\n")
                failed = run_into(text.write)
                text.detach()  # flushed into the file atomic_open commits
        except OSError as exc:
            _report(RunFailed(f"cannot write --trace {trace}: {os_reason(exc, trace)}",
                              EXIT_UNUSABLE))
            sys.exit(EXIT_UNUSABLE)
    if failed is not None:
        _report(failed)
    if trace is not None and (failed is None or done):
        _written(done, trace, count=count[0])
    if failed is not None:
        sys.exit(failed.status)


def _save_test(path: str | Path, machine: Machine, records: list[StepRecord],
               inputs: list[dict[str, Any]], source: str) -> None:
    """``--save-test``: the run and its inputs as a test for ``fsc test``."""
    from fsc.regression import write_test

    try:
        write_test(path, machine, records, inputs, source=source)
    except OSError as exc:
        _report(RunFailed(f"cannot write --save-test {path}: {os_reason(exc, path)}",
                          EXIT_UNUSABLE))
        sys.exit(EXIT_UNUSABLE)
    click.echo(f"fsc run: test of {len(records)} steps saved to {path}", err=True)


def _written(records: list[StepRecord], trace_path: str, count: int | None = None) -> None:
    last = records[-1].state if records else "-"
    count = len(records) if count is None else count
    click.echo(f"fsc run: {count} steps written to {trace_path} (last state {last})",
               err=True)


def _emit_or_exit(records: list[StepRecord], trace: str | None, pretty: bool) -> None:
    try:
        emit(records, trace, pretty)
    except RunFailed as exc:
        _report(exc)
        sys.exit(exc.status)


def _report(exc: RunFailed) -> None:
    """A located message as it is (FILE:LINE:COL first); any other after ``fsc run:``."""
    message = str(exc)
    if exc.status == EXIT_INTERRUPTED:
        click.echo(f"fsc run: {message}", err=True)
    elif _located_message(message):
        click.echo(message, err=True)
    else:
        click.echo(f"fsc run: error: {message}", err=True)


def _located_message(message: str) -> bool:
    """Whether ``message`` starts with ``FILE[:LINE[:COL]]: error: `` (FILE may hold spaces,
    not ``": "``; an option such as ``--trace X: ...`` is no location)."""
    where, sep, _ = message.partition(": error: ")
    return bool(sep) and bool(where) and ": " not in where and "\n" not in where \
        and not where.startswith("-")


def run_simulator(machine: Machine, profile: Any, *, file: str, sim: str, episodes: int,
                  seed: int, options: dict[str, str], steps: int | None, trace: str | None,
                  picture: str | None, explain: bool, save_test: str | None = None,
                  link: tuple[int | None, str, int] = (None, "127.0.0.1", 0),
                  trace_dir: str | None = None, backend: str = "engine",
                  record_inputs: bool = False) -> None:
    """``--sim NAME``: play the episodes, print the summary of each (and a total), write
    traces, pictures and tests (``OUT-2.jsonl`` ... for the episodes after the first), and
    with ``trace_dir`` each player's trace of a team simulator. ``backend`` python or cpp:
    software in the loop, the generated controller plays (:mod:`fsc.run.sil`)."""
    try:
        simulator = get_simulator(sim)
        simulator.option_values(options)  # a bad option is refused before anything runs
        simulator.check_design(machine, profile)
        if picture is not None and simulator.draws is None:
            raise SimulatorError(f"--picture: the {sim} simulator draws no pictures")
        if backend != "engine" and simulator.players:
            raise SimulatorError(f"--backend {backend}: the {sim} simulator plays several "
                                 "designs; generated controllers play a simulator of one "
                                 "(--backend engine here)")
        if trace_dir is not None:
            if not simulator.players:
                raise SimulatorError(f"--trace-dir: the {sim} simulator plays one design: "
                                     "use --trace")
            try:
                Path(trace_dir).mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise RunFailed(f"--trace-dir {trace_dir}: {os_reason(exc, trace_dir)}",
                                EXIT_UNUSABLE) from None
        given = open_design_options(simulator, options)
        _play(simulator, machine, profile, file=file, episodes=episodes, seed=seed,
              options=given, steps=steps, trace=trace, picture=picture, explain=explain,
              save_test=save_test, link=link, trace_dir=trace_dir, backend=backend,
              record_inputs=record_inputs)
    except EngineLoadError as exc:
        raise RunFailed(_located(exc.file, exc.line, exc.column, exc.message),
                        EXIT_ERRORS) from None
    except StepError as exc:
        raise RunFailed(f"{file}: error: {exc}", EXIT_ERRORS) from None
    except SimulatorError as exc:
        raise RunFailed(f"{exc}", EXIT_UNUSABLE) from None
    except OSError as exc:  # the trace or picture could not be written after all
        raise RunFailed(f"cannot write: {os_reason(exc, exc.filename)}",
                        EXIT_UNUSABLE) from None
    except FscError as exc:
        raise RunFailed(f"{exc}", EXIT_UNUSABLE) from None


def open_design_options(simulator: Simulator, options: dict[str, str]) -> dict[str, Any]:
    """``options`` with each value that names design files (a ``SimOption.designs`` option,
    not one of its choices) replaced by the opened designs; RunFailed (``FILE:LINE:COL:
    error: ...``) for one that cannot run."""
    given: dict[str, Any] = dict(options)
    for option in simulator.options:
        value = options.get(option.name)
        if not option.designs or value is None or value in option.choices:
            continue
        designs = []
        for path in design_files(value):
            machine, profile, warnings = load_design(path)
            for w in warnings:
                click.echo(w.format(), err=True)
            simulator.check_design(machine, profile)
            designs.append(PlayerDesign(machine, profile, path))
        if not designs:
            raise RunFailed(f"--sim-option {option.name}=: name a design file or one of "
                            f"{', '.join(option.choices)}", EXIT_UNUSABLE)
        given[option.name] = tuple(designs)
    return given


def _play(simulator: Simulator, machine, profile, *, file, episodes, seed, options, steps,
          trace, picture, explain, save_test=None, trace_dir: str | None = None,
          link: tuple[int | None, str, int] = (None, "127.0.0.1", 0),
          backend: str = "engine", record_inputs: bool = False) -> None:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    if profile is None and machine.platform is None:
        profile = simulator.default_profile()
    per_episode = steps or simulator.default_steps
    console = Console(stderr=True)
    # a bar only on a screen (stderr and stdout both terminals): never in logs and pipes
    live = console.is_terminal and sys.stdout.isatty()

    def say(line: str, err: bool = False) -> None:
        if live:  # above the bar, not through it (same screen either way)
            console.print(line, markup=False, highlight=False, soft_wrap=True)
        else:
            click.echo(line, err=err)

    bar = Progress(TextColumn(f"[bold]{simulator.name}[/] {{task.description}}"), BarColumn(),
                   MofNCompleteColumn(), TextColumn("steps"), console=console,
                   disable=not live, transient=True)
    done = [0]
    publish: Callable[[StepRecord], None] | None = None
    recorders: dict[int, Any] = {}  # seed -> the inputs read off the robot, for --save-test

    with_inputs: dict[int, list[StepRecord]] = {}  # seed -> its records with "inputs"
    names = list(profile.fields) if profile is not None else []
    # a team's other controllers: each one's profile fields, and its records with "inputs"
    team_names = {key: list(d.profile.fields) if d.profile is not None else []
                  for key, d in simulator.player_designs(machine, profile, file,
                                                         options).items()
                  } if record_inputs else {}
    team_inputs: dict[tuple[int, str], list[StepRecord]] = {}

    def team_record(episode, key: str, engine) -> StepRecord:
        """A team player's record of this step (with "inputs" when they are recorded)."""
        if key not in team_names:
            return engine.last_record
        from fsc.run.session import robot_values

        done = engine.last_record._replace(inputs=robot_values(engine.robot, team_names[key]))
        team_inputs.setdefault((episode.seed, key), []).append(done)
        return done

    def on_step(episode) -> None:
        record = episode.engine.last_record
        if record_inputs:  # the robot's values as the step's conditions read them
            from fsc.run.session import robot_values

            record = record._replace(inputs=robot_values(episode.engine.robot, names))
            with_inputs.setdefault(episode.seed, []).append(record)
        others = {key: team_record(episode, key, engine)
                  for key, engine in episode.controllers().items()
                  if key in team_names or key in team_publish}
        if publish is not None:
            publish(record)
            for key, other in others.items():
                if key in team_publish:  # the other players of a team, each on its port
                    team_publish[key](other)
        if save_test is not None:
            if episode.seed not in recorders:
                from fsc.regression import recorder_for

                recorders[episode.seed] = recorder_for(machine, profile)
            recorders[episode.seed].capture(episode.engine.robot)
        done[0] += 1
        if done[0] % 20 == 0 or episode.done:
            index = episode.seed - seed
            bar.update(task, completed=done[0],
                       description=f"episode {index + 1}/{episodes} (seed {episode.seed})")

    def on_episode(result) -> None:
        index = result.seed - seed
        for line in simulator.summary([result])[:-1]:  # the last is the total
            say(line)
        if trace is not None:
            out = numbered(trace, index, episodes)
            write_trace(with_inputs.pop(result.seed, result.records), out)
            say(f"fsc run: {len(result.records)} steps written to {out}", err=True)
        if trace_dir is not None:
            for key, records in simulator.player_traces(result).items():
                records = team_inputs.pop((result.seed, key), records)
                out = numbered(str(Path(trace_dir) / f"{key}.jsonl"), index, episodes)
                write_trace(records, out)
                say(f"fsc run: {key}: {len(records)} steps written to {out}", err=True)
        if picture is not None:
            out = simulator.save_picture(result, numbered(picture, index, episodes))
            say(f"fsc run: picture written to {out}", err=True)
        if save_test is not None:
            from fsc.regression import write_test

            out = numbered(save_test, index, episodes)
            write_test(out, machine, result.records, recorders.pop(result.seed).lines,
                       source=f"{simulator.name} seed {result.seed}")
            say(f"fsc run: test of {len(result.records)} steps saved to {out}", err=True)

    team_publish: dict[str, Callable[[StepRecord], None]] = {}
    with _linked(*link, machine, profile, file) as publisher, \
            _team_linked(simulator, link, machine, profile, file, options) as team, \
            _generated(backend, machine, profile, file) as planner, bar:
        if publisher is not None:  # each episode's steps follow the last one's
            from fsc.link.run import publishing

            publish = publishing(publisher, profile)
            team_publish = {key: publishing(p, profile) for key, p in team.items()}
            explain = True
        task = bar.add_task(f"episode 1/{episodes} (seed {seed})", total=episodes * per_episode)
        results = play(simulator, machine, profile, episodes=episodes, seed=seed, steps=steps,
                       options=options, explain=explain, file=file, on_step=on_step,
                       on_episode=on_episode, planner=planner)
    if episodes > 1:
        click.echo(simulator.summary(results)[-1])


def numbered(path: str, index: int, count: int) -> Path:
    """``path`` itself for a single episode; ``OUT-2.jsonl`` etc. for the others of many
    (the first episode keeps the name given, so a script that reads it finds it)."""
    p = Path(path)
    if count == 1 or index == 0:
        return p
    return p.with_name(f"{p.stem}-{index + 1}{p.suffix}")


def sim_options(pairs: tuple[str, ...]) -> dict[str, str]:
    """``--sim-option NAME=VALUE`` pairs as a dict; RunFailed for one without ``=``."""
    options = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise RunFailed(f"--sim-option {pair!r}: expected NAME=VALUE", EXIT_UNUSABLE)
        options[name.strip()] = value.strip()
    return options
