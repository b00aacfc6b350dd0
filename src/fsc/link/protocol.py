"""The lines of the live link (SPEC section 9), one JSON object per line, UTF-8.

From the controller to each viewer, in this order:

* ``{"hello": {"protocol": 1, "machine": NAME, "sha256": HEX | null, "states": [...],
  "transitions": [...], "period": SECONDS}}`` once, on connecting: the full ids (SPEC 8.3) of
  every state and transition, so a viewer can tell whether the controller runs the design it
  has open (the SHA-256 of the design file's bytes) and map ids without it;
* one SPEC section 7 record per step, with ``"checked"`` (when the controller explains) and
  ``"@time"`` (the step's time in seconds, SPEC 8.1: the host's when it gave one) and, when
  asked for, ``"inputs"`` last (the robot's field values the step saw, dotted name -> value);
* ``{"dropped": N}`` before the next record when the viewer's queue was full and the N oldest
  records were dropped (a viewer that reads slower than the robot steps);
* ``{"heartbeat": {"steps": N}}`` when no line was sent for a while (N: steps published so far),
  so a viewer tells an idle controller from a dead connection.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from fsc.trace import TIME_KEY, StepRecord

PROTOCOL_VERSION = 1

HELLO = "hello"
DROPPED = "dropped"
HEARTBEAT = "heartbeat"


def file_sha256(path: str | Path | None) -> str | None:
    """The SHA-256 of a design file's bytes (None without a file or when it cannot be read:
    the viewer then cannot compare, which it says)."""
    if path is None:
        return None
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def hello_for(machine, *, file: str | Path | None = None, period: float | None = None,
              sha256: str | None = None) -> dict[str, Any]:
    """The hello object of a controller running ``machine`` (flattened: full ids) built from
    the design file ``file``."""
    return {
        "protocol": PROTOCOL_VERSION,
        "machine": machine.name,
        "sha256": sha256 if sha256 is not None else file_sha256(file),
        "states": [state.id for state in machine.all_states()],
        "transitions": [transition.id for _, transition in machine.all_transitions()],
        "period": period,
    }


def encode(obj: dict[str, Any]) -> bytes:
    return (json.dumps(obj, separators=(",", ":")) + "\n").encode("utf-8")


def record_line(record: StepRecord, time: float | None) -> bytes:
    """One step as a line: the SPEC section 7 record with ``"@time"``."""
    line = record.to_json_dict()
    inputs = line.pop("inputs", None)
    if time is not None:
        line[TIME_KEY] = time
    if inputs is not None:  # the last key, after "@time"
        line["inputs"] = inputs
    return encode(line)
