"""Running a design, free of Qt: robot sources (manual, recorded inputs, simulators), the one
run session that steps a design whatever drives it, and the simulator interface.

* :mod:`fsc.run.sources`: :class:`RobotSource` and its kinds;
* :mod:`fsc.run.session`: :class:`RunSession` (trace, breakpoints, editing while paused);
* :mod:`fsc.run.simulator`: :class:`Simulator`, :class:`Episode`, the registry;
* :mod:`fsc.run.simulate`: :func:`play` (seeded episodes, as ``fsc run --sim`` plays them).
"""

from fsc.run.session import RunBlocked, RunSession, StepOutcome
from fsc.run.simulator import (
    Episode,
    SimOption,
    Simulator,
    SimulatorError,
    get_simulator,
    register_simulator,
    simulator_names,
)
from fsc.run.sources import (
    ManualSource,
    RecordedSource,
    RobotSource,
    SimulatorSource,
    SourceError,
)

__all__ = ["Episode", "ManualSource", "RecordedSource", "RobotSource", "RunBlocked",
           "RunSession", "SimOption", "Simulator", "SimulatorError", "SimulatorSource",
           "SourceError", "StepOutcome", "get_simulator", "register_simulator",
           "simulator_names"]
