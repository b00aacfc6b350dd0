"""Semantic diff and merge of designs: what changed in the behaviour, not in the XML.

:func:`diff_machines` (:mod:`.semantic`) pairs the two designs' elements by id and, for
renamed ones, by structure (:mod:`.matching`) and lists the changes; :mod:`.render` words them
and prints one design as an outline for ``git diff``; :mod:`.merge` is the three-way merge that
git calls for ``*.fsc`` files and that refuses to write a design the checker rejects.
"""

from fsc.diff.matching import Matching, match
from fsc.diff.render import diff_lines, outline
from fsc.diff.semantic import Change, DesignDiff, LayoutSummary, diff_machines

__all__ = ["Change", "DesignDiff", "LayoutSummary", "Matching", "diff_lines", "diff_machines",
           "match", "outline"]
