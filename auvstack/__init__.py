"""Shared building blocks of the MOLA AUV stack.

One source of truth each: vehicle files (:mod:`auvstack.vehicle`), the T200
thrust and power curves (:mod:`auvstack.t200`), rotations (:mod:`auvstack.rotations`),
LCM plumbing (:mod:`auvstack.lcmio`), metrics (:mod:`auvstack.metrics`).
"""

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_DIR = PACKAGE_DIR / "data"
VEHICLES_DIR = PACKAGE_DIR / "vehicles"

#: The paper's goal: x = 0, y = 0, z = 4 m, level, heading north.
DEFAULT_GOAL_POSITION = (0.0, 0.0, 4.0)
#: Control period of the whole stack (the paper's 50 ms, 20 Hz).
CONTROL_PERIOD_S = 0.05
