"""``generate()``: render a target's templates for a design into an output folder.

Output is deterministic (no timestamps, stable order), is written only inside the output folder
(every path is checked after rendering, all of them before the first file is written, and each
file is replaced atomically, never through a link planted in the folder), and follows the
generation-gap pattern: files the target marks ``user_owned`` (action implementations, the
Makefile) are created once and never overwritten. Files whose content did not change are not
rewritten, so ``make`` rebuilds only what changed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from fsc.codegen.cabsl import build_cabsl_view
from fsc.codegen.environment import render, render_string
from fsc.codegen.targets import CodegenError, Target, load_target
from fsc.codegen.viewmodel import LINE_RESET, SITES_PLACEHOLDER, build_view
from fsc.io.atomic import atomic_write
from fsc.model import Machine


@dataclass
class GenerateResult:
    outdir: Path
    target: Target
    written: list[Path] = field(default_factory=list)
    """Files created or changed by this run."""
    unchanged: list[Path] = field(default_factory=list)
    kept: list[Path] = field(default_factory=list)
    """User-owned files that already existed and were left alone (generation gap)."""
    view: dict = field(default_factory=dict, repr=False)

    @property
    def files(self) -> list[Path]:
        return sorted(self.written + self.unchanged + self.kept)

    @property
    def program(self) -> str:
        return self.view["program"]


def inside(outdir: Path, relative: str) -> Path:
    """``outdir / relative``, refusing anything that would land outside ``outdir``."""
    rel = Path(relative)
    if rel.is_absolute() or not relative.strip() or ".." in rel.parts:
        raise CodegenError(f"output path {relative!r} is not a path inside the output folder")
    path = outdir / rel
    root = outdir.resolve()
    if not path.resolve().is_relative_to(root):
        raise CodegenError(f"output path {relative!r} leads outside the output folder {outdir}")
    return path


def resolve_line_resets(text: str, relative: str) -> str:
    """Replace each ``LINE_RESET`` marker by ``#line`` to the line after it in this file."""
    if LINE_RESET not in text:
        return text
    lines = text.split("\n")
    for i, line in enumerate(lines):
        if line.strip() == LINE_RESET:
            lines[i] = f'#line {i + 2} "{relative}"'
    return "\n".join(lines)


_SITE = re.compile(r"# (action|transition) ([A-Za-z_][\w.]*) of state ([A-Za-z_][\w.]*)\s*$")


def resolve_sites(text: str) -> str:
    """Replace ``SITES_PLACEHOLDER`` by a Python dict: line number -> (kind, id, state) of
    every line before it that ends with ``# action ID of state S`` or ``# transition ID of
    state S``; entries one a line, indented like the placeholder's line."""
    if SITES_PLACEHOLDER not in text:
        return text
    lines = text.split("\n")
    at = next(i for i, line in enumerate(lines) if SITES_PLACEHOLDER in line)
    indent = " " * (len(lines[at]) - len(lines[at].lstrip()))
    entries = []
    for number, line in enumerate(lines[:at], 1):
        found = _SITE.search(line)
        if found:
            kind, ident, owner = found.groups()
            entries.append(f'{indent}    {number}: ("{kind}", "{ident}", "{owner}"),')
    table = "{\n" + "\n".join(entries) + f"\n{indent}}}" if entries else "{}"
    lines[at] = lines[at].replace(SITES_PLACEHOLDER, table)
    return "\n".join(lines)


def render_outputs(machine: Machine, target: Target, outdir: Path, *, profile=None,
                   design_path: Path | None = None, namespace: str | None = None
                   ) -> tuple[dict, list[tuple[str, str, bool]]]:
    """The view and every (relative path, text, user_owned) without writing anything."""
    builder = build_cabsl_view if target.extra.get("view") == "cabsl" else build_view
    view = builder(machine, target, profile=profile, design_path=design_path, outdir=outdir,
                   namespace=namespace)
    rendered = []
    for output in target.outputs:
        relative = render_string(target.folder, output.path, view).strip()
        inside(outdir, relative)
        text = render(target.folder, output.template, view)
        text = resolve_sites(resolve_line_resets(text, relative))
        rendered.append((relative, text, output.user_owned))
    return view, rendered


def generate(machine: Machine, target: Target | str | Path, outdir: str | Path, *,
             design_path: str | Path | None = None, profile=None,
             namespace: str | None = None) -> GenerateResult:
    """Generate ``machine`` for ``target`` (a Target, a built-in name or a folder) into
    ``outdir``; raises :class:`CodegenError` when the design cannot be generated."""
    if not isinstance(target, Target):
        target = load_target(target)
    outdir = Path(outdir)
    design = Path(design_path) if design_path is not None else None
    view, rendered = render_outputs(machine, target, outdir, profile=profile,
                                    design_path=design, namespace=namespace)
    result = GenerateResult(outdir, target, view=view)
    planned = [(inside(outdir, relative), text.encode("utf-8"), user_owned)
               for relative, text, user_owned in rendered]
    if target.static is not None and target.static.is_dir():
        for source in sorted(p for p in target.static.rglob("*") if p.is_file()):
            relative = source.relative_to(target.static).as_posix()
            planned.append((inside(outdir, relative), source.read_bytes(), False))
    for path, _data, _user_owned in planned:  # every path is checked before anything is written
        _check_writable(path, outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for path, data, user_owned in planned:
        if user_owned and path.exists():
            result.kept.append(path)
            continue
        _write(path, data, result)
    return result


def _check_writable(path: Path, outdir: Path) -> None:
    """Refuse a path that is a folder or whose folders are files, before any file is written
    (``inside`` has refused every link that leads out of the output folder)."""
    if path.is_dir():
        raise CodegenError(f"cannot write {path}: it is a folder")
    for folder in path.parents:
        if folder == outdir or outdir.is_relative_to(folder):
            break
        if folder.exists() and not folder.is_dir():
            raise CodegenError(f"cannot write {path}: {folder} is a file, not a folder")


def _write(path: Path, data: bytes, result: GenerateResult) -> None:
    if path.is_file() and path.read_bytes() == data:
        result.unchanged.append(path)
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    # a fresh unnamed (or randomly named) temporary, never a name someone could plant
    atomic_write(path, data)
    result.written.append(path)
