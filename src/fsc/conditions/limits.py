"""How big a condition may be: one limit that the checker, the engine and every generator share.

A condition nested deeper than :data:`MAX_DEPTH` (operators inside operators, not counting
redundant parentheses) is refused when it is parsed, so nothing that passes ``fsc check`` can
later overflow Python's parser (generated Python and the engine compile conditions to Python;
its parser gives up near 200 levels), a C++ compiler or a JavaScript engine. A condition longer
than :data:`MAX_LENGTH` characters is refused before it is parsed, so checking stays fast
(a 1 MB condition took 25 s). Both are far beyond any condition a person writes.
"""

from __future__ import annotations

MAX_DEPTH = 100
"""Deepest nesting of operators, calls and operands in one condition's syntax tree (a chain
``a || b || ...`` of N operands is N deep). Translated to Python, a tree this deep needs at most
about as many nested parentheses, half of what Python's parser takes (200)."""

MAX_LENGTH = 10_000
"""Longest condition text, in characters (raw target code included)."""
