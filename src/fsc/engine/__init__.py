"""The FSC Planner Engine for Python robots (SPEC section 2), compiled once per design.

Public API: :class:`Engine`, :class:`ActionRegistry`, :class:`StepRecord`, and the errors
:class:`EngineLoadError` (the design cannot run here) and :class:`StepError` (an action or a
condition raised during a step). See :mod:`fsc.engine.core` for how a step is run.
"""

from fsc.engine.actions import ActionRegistry
from fsc.engine.core import Engine
from fsc.engine.errors import EngineError, EngineLoadError, StepError
from fsc.trace import StepRecord

__all__ = ["ActionRegistry", "Engine", "EngineError", "EngineLoadError", "StepError",
           "StepRecord"]
