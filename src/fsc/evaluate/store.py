"""The results of played episodes in a local SQLite file, one row per (design hash, seed,
opponent, episode length, simulator).

Each outcome is committed as soon as it arrives, so a run that is interrupted (Ctrl-C, a
killed worker, a lost cluster) keeps every episode finished before, and the next run with the
same designs and seeds plays only what is missing. A design changed in any way but its layout
has another hash, so its old results are simply not found (and stay in the file).
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterable
from pathlib import Path

from fsc.evaluate.episodes import Job, Outcome, job_key

SCHEMA = """
CREATE TABLE IF NOT EXISTS episodes (
    design TEXT NOT NULL,
    seed INTEGER NOT NULL,
    opponent TEXT NOT NULL,
    steps INTEGER NOT NULL,
    sim TEXT NOT NULL,
    goals_for INTEGER NOT NULL,
    goals_against INTEGER NOT NULL,
    first_touch REAL,
    state_steps TEXT NOT NULL,
    seconds REAL NOT NULL,
    PRIMARY KEY (design, seed, opponent, steps, sim)
);
CREATE TABLE IF NOT EXISTS designs (
    design TEXT PRIMARY KEY,
    name TEXT NOT NULL,
    path TEXT NOT NULL
);
"""


class ResultStore:
    """See the module docstring. Use as a context manager, or call :meth:`close`."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._db = sqlite3.connect(self.path)
        self._db.execute("PRAGMA journal_mode=WAL")  # a reader never blocks the writer
        self._db.executescript(SCHEMA)

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._db.close()

    def name_design(self, design: str, name: str, path: str) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO designs VALUES (?, ?, ?)",
                             (design, name, path))

    def add(self, outcome: Outcome) -> None:
        with self._db:  # one transaction per episode: nothing finished is ever lost
            self._db.execute(
                "INSERT OR REPLACE INTO episodes VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (*outcome.key, outcome.goals_for, outcome.goals_against,
                 outcome.first_touch, json.dumps(outcome.state_steps), outcome.seconds))

    def done(self, jobs: Iterable[Job]) -> dict[tuple, Outcome]:
        """The stored outcome of each job that has one (by its key)."""
        wanted = {job_key(j) for j in jobs}
        found = {}
        for design in {key[0] for key in wanted}:  # the rows of these designs only
            for row in self._db.execute("SELECT * FROM episodes WHERE design = ?", (design,)):
                outcome = Outcome(row[0], row[1], row[2], row[3], row[4], row[5], row[6],
                                  row[7], json.loads(row[8]), row[9])
                if outcome.key in wanted:
                    found[outcome.key] = outcome
        return found

    def count(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM episodes").fetchone()[0])
