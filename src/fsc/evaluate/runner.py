"""Where episodes are played: in this process, in local worker processes, or on a Dask cluster.

All three take the same jobs and call ``on_outcome`` once per finished episode, in the order
they finish (the store and the progress bar listen); the report sorts them, so the table does
not depend on the engine or on how many workers ran.

* ``jobs == 1``: in this process, one after the other.
* ``jobs > 1``: :class:`concurrent.futures.ProcessPoolExecutor` with that many processes
  (``forkserver``: workers start from a clean process, not a copy of one that runs a progress
  bar's thread). A worker that dies ends the run with :class:`WorkerLost`; what finished is
  stored, and the next run resumes.
* ``cluster="tcp://HOST:PORT"``: Dask's distributed scheduler at that address
  (``dask scheduler`` and ``dask worker ADDRESS`` on the machines; docs/evaluation.md). Dask
  re-runs the episode of a worker that dies on another worker.

A design (its model and its profile's text, a few kilobytes) travels with each job.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from fsc.evaluate.episodes import EvaluationError, Job, Outcome, play_job
from fsc.model import Machine

Designs = Mapping[str, tuple[Machine, Any]]
"""design hash -> (machine, profile: a PortableProfile, a loaded one or None)."""


class WorkerLost(EvaluationError):
    """A local worker process died (killed, out of memory) before its episode ended."""


def _play(job: Job, machine: Machine, profile: Any) -> Outcome:
    return play_job(job, machine, profile)


def run_here(jobs: Sequence[Job], designs: Designs,
             on_outcome: Callable[[Outcome], None]) -> None:
    for job in jobs:
        machine, profile = designs[job.design]
        on_outcome(play_job(job, machine, profile))


def run_local(jobs: Sequence[Job], designs: Designs, workers: int,
              on_outcome: Callable[[Outcome], None]) -> None:
    """``workers`` processes; at most two episodes per worker are queued at a time, so an
    interruption leaves little half-sent work and the bar moves evenly."""
    if workers <= 1:
        run_here(jobs, designs, on_outcome)
        return
    context = multiprocessing.get_context("forkserver")
    pending = list(reversed(jobs))
    running: set[Future] = set()
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        try:
            while pending or running:
                while pending and len(running) < 2 * workers:
                    job = pending.pop()
                    machine, profile = designs[job.design]
                    running.add(pool.submit(_play, job, machine, profile))
                finished, running = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    on_outcome(future.result())
        except BrokenProcessPool:
            raise WorkerLost("a worker process died before its episode ended; the episodes "
                             "that finished are stored: run the same command again to "
                             "resume") from None
        except BaseException:
            for future in running:
                future.cancel()
            raise


def run_cluster(jobs: Sequence[Job], designs: Designs, address: str,
                on_outcome: Callable[[Outcome], None]) -> None:
    """Every job on the Dask cluster whose scheduler is at ``address``."""
    try:
        from distributed import Client, as_completed
    except ImportError as exc:
        raise EvaluationError(f"--cluster needs Dask's distributed scheduler ({exc}); "
                              "install it with: pip install 'fsc-designer[eval]'") from None
    try:
        client = Client(address, timeout="10s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise EvaluationError(f"--cluster {address}: cannot reach the scheduler: {exc}") \
            from None
    try:
        futures = [client.submit(_play, job, *designs[job.design], pure=False, retries=1)
                   for job in jobs]
        try:
            for future in as_completed(futures, loop=client.loop):
                on_outcome(future.result())
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        client.close()
