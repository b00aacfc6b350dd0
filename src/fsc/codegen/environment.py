"""The one configured Jinja2 environment of the code generators.

Templates render a prepared view model (:mod:`fsc.codegen.viewmodel`) and hold no logic beyond
loops and conditionals, so the environment is strict: an undefined name is an error, not an
empty string, and block tags leave no blank lines behind. A template that fails (a syntax
error, a misspelt variable, in a user's own target most of all) is a :class:`CodegenError`
naming the template file and line, not a traceback.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import jinja2

from fsc.codegen.targets import CodegenError


@lru_cache(maxsize=16)
def environment(folder: str) -> jinja2.Environment:
    """The environment for one target folder (cached: templates compile once per process)."""
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(folder),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,  # generated source code, not HTML
    )


def render(folder: Path, template: str, view: dict) -> str:
    try:
        return environment(str(folder)).get_template(template).render(view)
    except jinja2.TemplateError as exc:
        raise _template_error(exc, Path(folder), template) from None


def render_string(folder: Path, text: str, view: dict) -> str:
    """Render a short template string (an output path in a target description)."""
    try:
        return environment(str(folder)).from_string(text).render(view)
    except jinja2.TemplateError as exc:
        raise CodegenError(f"{text!r}: {exc}", file=str(Path(folder) / "target.toml")) \
            from None


def _template_error(exc: jinja2.TemplateError, folder: Path, template: str) -> CodegenError:
    """``FILE:LINE: error: message`` for the template line that failed: the syntax error's
    own position, or else the innermost template frame of the traceback (Jinja2 rewrites it
    to point at template lines; an {% include %} fails in the included file)."""
    where = (exc.filename, exc.lineno) if isinstance(exc, jinja2.TemplateSyntaxError) \
        else (None, None)
    if where[0] is None:
        tb, root = exc.__traceback__, folder.resolve()
        while tb is not None:
            name = tb.tb_frame.f_code.co_filename
            if Path(name).resolve().is_relative_to(root):
                where = (name, tb.tb_lineno)
            tb = tb.tb_next
    filename, line = where
    kind = "syntax error" if isinstance(exc, jinja2.TemplateSyntaxError) else "error"
    return CodegenError(f"template {kind}: {exc.message or exc}",
                        file=str(filename or folder / template), line=line or None)
