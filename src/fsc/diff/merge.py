"""Three-way merge of designs, as git's merge driver for ``*.fsc`` files.

The three versions are first written back in the one canonical form (:func:`write_fsc`: one
element per line, fixed attribute order), so two sides that only re-saved the file do not
collide; then git's own line merge (``git merge-file``) joins them. The result is used only
when it is a design the checker accepts: a merge that conflicts, or that is clean as text but
not as a design (the same id added twice, a transition into a state the other side removed),
is refused, and the caller keeps its file as it was.
"""

from __future__ import annotations

import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from fsc.diagnostics import Diagnostic, error
from fsc.errors import DesignLoadError, FscError


class MergeUnavailable(FscError):
    """``git`` (its ``merge-file``) cannot be run here."""


@dataclass
class MergeResult:
    data: bytes | None
    """The merged design; None when the merge is refused."""
    conflicts: int = 0
    """Regions both sides changed differently (the text merge's count)."""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    """The checker's errors in the merged design, when that is why it was refused."""

    @property
    def ok(self) -> bool:
        return self.data is not None


def canonical(data: bytes, file: str) -> bytes:
    """The design re-written in the writer's form (raises DesignLoadError when unusable)."""
    from fsc.io.fsc_format import read_fsc_bytes, write_fsc

    return write_fsc(read_fsc_bytes(data, file=file).machine)


def text_merge(base: bytes, ours: bytes, theirs: bytes) -> tuple[bytes, int]:
    """``git merge-file``: the merged bytes (with conflict markers) and the conflict count."""
    with tempfile.TemporaryDirectory(prefix="fsc-merge-") as folder:
        paths = []
        for name, data in (("ours", ours), ("base", base), ("theirs", theirs)):
            path = Path(folder) / f"{name}.fsc"
            path.write_bytes(data)
            paths.append(str(path))
        try:
            done = subprocess.run(
                ["git", "merge-file", "-p", "-L", "ours", "-L", "base", "-L", "theirs", *paths],
                capture_output=True, check=False, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise MergeUnavailable(f"cannot run git merge-file: {exc}") from None
    if done.returncode < 0 or done.returncode > 127:
        raise MergeUnavailable("git merge-file failed: "
                               + done.stderr.decode("utf-8", "replace").strip())
    return done.stdout, done.returncode


def merge_designs(base: bytes, ours: bytes, theirs: bytes, *, path: str) -> MergeResult:
    """Merge ``theirs`` into ``ours`` since ``base``; ``path`` is where the design lives (its
    platform profile is found from there). Raises DesignLoadError when a side is unusable."""
    from fsc.app.design import design_profile
    from fsc.checker import check
    from fsc.io.fsc_format import read_fsc_bytes

    sides = [canonical(data, f"{path} ({name})")
             for data, name in ((base, "base"), (ours, "ours"), (theirs, "theirs"))]
    merged, conflicts = text_merge(*sides)
    if conflicts:
        return MergeResult(None, conflicts)
    try:
        loaded = read_fsc_bytes(merged, file=path)
    except DesignLoadError as exc:  # clean as lines, yet no longer a design file
        return MergeResult(None, 0, [error(exc.message, file=path, line=exc.line,
                                           column=exc.column)])
    machine = loaded.machine
    profile, found = design_profile(machine, Path(path), path)
    found += [d.at(path) for d in loaded.diagnostics]
    found += check(machine, profile=profile, file=path)
    errors = [d for d in found if d.is_error]
    if errors:
        return MergeResult(None, 0, errors)
    return MergeResult(merged)
