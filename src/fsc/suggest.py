""""Did you mean ...?": the closest known name to a misspelt one, for error messages."""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable


def suggest(word: str, candidates: Iterable[str]) -> str | None:
    """The candidate closest to ``word`` (a differently-cased exact match first), or None."""
    candidates = list(candidates)
    lowered = {c.lower(): c for c in candidates}
    if word.lower() in lowered:
        return lowered[word.lower()]
    close = difflib.get_close_matches(word, candidates, n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(word: str, candidates: Iterable[str],
                 shown: Callable[[str], str] = lambda c: c) -> str:
    """``"; did you mean 'X'?"`` for the closest candidate, or "" when none is close."""
    best = suggest(word, candidates)
    return f"; did you mean '{shown(best)}'?" if best else ""
