"""The one configured Jinja2 environment of the code generators.

Templates render a prepared view model (:mod:`fsc.codegen.viewmodel`) and hold no logic beyond
loops and conditionals, so the environment is strict: an undefined name is an error, not an
empty string, and block tags leave no blank lines behind. It is Jinja2's sandbox: a target
folder may come from someone else (a profile names it), and rendering it must not run code, so
templates can loop, branch and print but not reach Python objects' internals
(``cycler.__init__.__globals__``) or call methods that change data. A template that fails (a syntax
error, a misspelt variable, in a user's own target most of all) is a :class:`CodegenError`
naming the template file and line, not a traceback.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

import jinja2
import jinja2.sandbox

from fsc.codegen.targets import CodegenError


@lru_cache(maxsize=16)
def environment(folder: str) -> jinja2.Environment:
    """The environment for one target folder (cached: templates compile once per process)."""
    return jinja2.sandbox.ImmutableSandboxedEnvironment(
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
    except jinja2.sandbox.SecurityError as exc:
        raise _template_error(exc, Path(folder), template, refused=True) from None
    except jinja2.TemplateError as exc:
        raise _template_error(exc, Path(folder), template) from None


def render_string(folder: Path, text: str, view: dict) -> str:
    """Render a short template string (an output path in a target description)."""
    try:
        return environment(str(folder)).from_string(text).render(view)
    except jinja2.TemplateError as exc:
        raise CodegenError(f"{text!r}: {exc}", file=str(Path(folder) / "target.toml")) \
            from None


_PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}\}")


def fill_placeholders(command: str, values: Mapping[str, object]) -> str:
    """A command line from a profile or the command line with ``{{ NAME }}`` replaced for the
    names in ``values`` and every other character kept as it is: a command is not a
    template (``${#VAR}``, ``{{`` and ``{#`` mean what the shell makes of them)."""
    return _PLACEHOLDER.sub(lambda m: str(values[m[1]]) if m[1] in values else m[0], command)


def _template_error(exc: jinja2.TemplateError, folder: Path, template: str, *,
                    refused: bool = False) -> CodegenError:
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
    kind = "syntax error" if isinstance(exc, jinja2.TemplateSyntaxError) else \
        "refused (templates may loop, branch and print, nothing else)" if refused else "error"
    return CodegenError(f"template {kind}: {exc.message or exc}",
                        file=str(filename or folder / template), line=line or None)
