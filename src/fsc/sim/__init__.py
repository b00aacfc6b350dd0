"""Simulated robots for the paper's "test" phase.

``fsc.sim.soccer`` puts a design in charge of a BoxHead player in DeepMind's dm-control MuJoCo
soccer (the optional ``soccer`` extra): :mod:`fsc.sim.soccer` fills the ``soccer`` profile's
robot fields and implements its actions, :mod:`fsc.sim.episode` runs seeded episodes,
:mod:`fsc.sim.frame` holds what a top-down picture shows and :mod:`fsc.sim.picture` draws it.

Nothing here imports dm-control or Qt at import time: ``fsc check`` and ``fsc run --inputs``
never pay for MuJoCo, and the model layers stay free of Qt.
"""
