"""A run publishing its steps: the hook :class:`fsc.run.RunSession` (``on_record``) calls, and
the publisher of a design opened for running."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from fsc.link.protocol import hello_for
from fsc.link.publisher import Publisher
from fsc.platform.profile import DEFAULT_PERIOD
from fsc.trace import TIME_KEY, StepRecord


def period_of(profile) -> float:
    """Seconds per step: the profile's period, else SPEC 8.1's default."""
    return getattr(profile, "period", None) or DEFAULT_PERIOD


def publisher_for(machine, profile, port: int, *, file: str | Path | None,
                  host: str = "127.0.0.1", **options) -> Publisher:
    """A publisher on ``host:port`` saying hello for ``machine`` built from ``file``."""
    hello = hello_for(machine, file=file, period=period_of(profile))
    return Publisher(port, hello, host=host, **options)


def publishing(publisher: Publisher, profile,
               then: Callable[[StepRecord], None] | None = None, *,
               inputs: Sequence[Mapping[str, Any]] = ()) -> Callable[[StepRecord], None]:
    """An ``on_record`` hook publishing each record, then passing it to ``then``. Its
    ``"@time"`` is the ``"@time"`` of the step's line in ``inputs`` when the host gave one,
    else step x period (SPEC 8.1's clock)."""
    period = period_of(profile)
    given = [line.get(TIME_KEY) for line in inputs]
    publish = publisher.publish

    def time_of(step: int) -> float:
        at = given[step] if step < len(given) else None
        return step * period if at is None else at

    if then is None:
        def on_record(record: StepRecord) -> None:
            publish(record, time_of(record.step))
    else:
        def on_record(record: StepRecord) -> None:
            publish(record, time_of(record.step))
            then(record)
    return on_record
