"""The one configured Jinja2 environment of the code generators.

Templates render a prepared view model (:mod:`fsc.codegen.viewmodel`) and hold no logic beyond
loops and conditionals, so the environment is strict: an undefined name is an error, not an
empty string, and block tags leave no blank lines behind.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import jinja2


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
    return environment(str(folder)).get_template(template).render(view)


def render_string(folder: Path, text: str, view: dict) -> str:
    """Render a short template string (an output path in a target description)."""
    return environment(str(folder)).from_string(text).render(view)
