"""FSC Designer: design robot behaviour as finite state controllers, generate code, build, run.

Layers (each imports only the ones above it):

- ``fsc.model``, ``fsc.diagnostics``, ``fsc.errors``: the design model, plain data, no Qt.
- ``fsc.io``: file formats (the paper's ``.fsc`` dialect, W3C SCXML, pictures).
- ``fsc.conditions``, ``fsc.platform``: the condition language and platform profiles.
- ``fsc.checker``: every rule a design must satisfy, as diagnostics.
- ``fsc.engine``: the planner engine (SPEC section 2).
- ``fsc.codegen``: template-based code generation and push-button build.
- ``fsc.sim``: simulated robots.
- ``fsc.designer``: the Qt GUI, a thin view over the model.
- ``fsc.cli``: the ``fsc`` command line.
"""

from fsc.errors import FscError

__version__ = "0.1.0"
__all__ = ["FscError", "__version__"]
