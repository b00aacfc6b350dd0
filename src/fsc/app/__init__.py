"""The application layer: what the command line and the designer both do, free of Qt and click.

:mod:`fsc.app.design` opens a design (read, load its profile, check); :mod:`fsc.app.codegen` is
the code-generation pipeline (prepare, generate, build command). Running a design lives in
:mod:`fsc.run`. Front ends (``fsc.cli``, ``fsc.designer``) only parse, print and draw.
"""

from fsc.app.design import (
    OpenedDesign,
    design_profile,
    load_platform_option,
    open_design,
    open_engine,
)

__all__ = ["OpenedDesign", "design_profile", "load_platform_option", "open_design",
           "open_engine"]
