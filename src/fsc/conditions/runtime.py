"""What Python code translated by :func:`fsc.conditions.to_python` refers to.

The translation of a condition is one Python expression whose only free names are:

- ``robot``: the robot; fields are read as plain attributes (``robot.ball.distance``);
- the built-in functions' Python names (``abs``, ``min``, ``max``: see
  :data:`fsc.conditions.functions.BUILTIN_FUNCTIONS`);
- ``_fsc_imod(a, b)``, ``_fsc_fmod(a, b)``, ``_fsc_mod(a, b)``: ``%`` with C semantics on ints,
  on floats (``fmod``) and on operands of unknown type (platform-less designs);
- ``_fsc_unknown(name)``: raises for a constant that a platform-less design never declared;
- ``_fsc_fn_NAME``: the platform's function ``NAME`` (the host supplies it).

Constants are inlined as literals. Condition names can never begin with ``_``, so these helper
names cannot clash with anything a design says. :func:`runtime_globals` builds the namespace to
evaluate translations in; :func:`python_prelude` is the helpers' source, for generated Python
modules that must run without this package.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Iterable, Mapping

from fsc.conditions.errors import ConditionRuntimeError
from fsc.conditions.functions import builtin_implementations


def _fsc_imod(a, b):
    """C's ``%`` on integers: the remainder has the sign of the dividend."""
    if b == 0:
        raise ZeroDivisionError("integer modulo by zero")
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def _fsc_fmod(a, b):
    """``%`` on floats: C's ``fmod`` (Python's math.fmod raises ValueError for 0)."""
    if b == 0:
        raise ZeroDivisionError("float modulo by zero")
    return math.fmod(a, b)


def _fsc_mod(a, b):
    """``%`` when the operand types are only known at run time."""
    if isinstance(a, int) and isinstance(b, int):
        return _fsc_imod(a, b)
    return _fsc_fmod(a, b)


def _fsc_unknown(name):
    raise ConditionRuntimeError(f"'{name}' has no value: declare it as a design constant or use "
                                "a platform that defines it", code="unknown-constant")


HELPERS = (_fsc_imod, _fsc_fmod, _fsc_mod)


def python_prelude() -> str:
    """Source of the ``%`` helpers (needs ``import math``) for stand-alone generated Python."""
    return "\n\n".join(inspect.getsource(f) for f in HELPERS)


def runtime_globals(functions: Mapping[str, Callable] | None = None,
                    declared: Iterable[str] | None = None) -> dict:
    """The namespace translated conditions run in (no other built-ins are reachable).

    ``functions``: implementations of the platform's functions by name; ``declared``: the
    context's functions, so that a missing implementation fails clearly when called."""
    namespace: dict = {"__builtins__": {}, **builtin_implementations(),
                       "_fsc_unknown": _fsc_unknown}
    namespace.update({f.__name__: f for f in HELPERS})
    for name in declared or ():
        namespace[f"_fsc_fn_{name}"] = _missing(name)
    for name, impl in (functions or {}).items():
        namespace[f"_fsc_fn_{name}"] = impl
    return namespace


def _missing(name: str) -> Callable:
    def missing(*args):
        raise ConditionRuntimeError(f"platform function '{name}' has no Python implementation",
                                    code="missing-function")
    return missing
