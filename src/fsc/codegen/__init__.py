"""Template-based code generation and push-button build (SPEC section 6).

- :func:`generate` renders a target (a folder of Jinja2 templates with a ``target.toml``; the
  built-in ``cpp`` and ``python``, or a user's own) for a design into an output folder.
- :class:`Build` runs the platform's build command with streaming output, a timeout and
  cancel, and maps compiler diagnostics back to the ``.fsc`` file and the element concerned.
- :func:`fsc.codegen.backends.run_backend` builds and runs the generated program on inputs, for
  ``fsc run --backend python|cpp``.
"""

from fsc.codegen.build import Build, BuildResult, map_compiler_output
from fsc.codegen.generator import GenerateResult, generate
from fsc.codegen.targets import CodegenError, Target, builtin_target_names, load_target

__all__ = [
    "Build",
    "BuildResult",
    "CodegenError",
    "GenerateResult",
    "Target",
    "builtin_target_names",
    "generate",
    "load_target",
    "map_compiler_output",
]
