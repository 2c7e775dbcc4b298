"""Shared building blocks of the MOLA AUV stack.

One source of truth each: vehicle files (:mod:`auvstack.vehicle`), the T200
thrust and power curves (:mod:`auvstack.t200`), rotations (:mod:`auvstack.rotations`),
LCM plumbing (:mod:`auvstack.lcmio`), metrics (:mod:`auvstack.metrics`).
"""

import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
#: The checkout this package runs from: where the launch files, the LCM type sources, the
#: shipped results and the lab's configs live (the tools that work on a checkout).
REPO_ROOT = PACKAGE_DIR.parent
DATA_DIR = PACKAGE_DIR / "data"
VEHICLES_DIR = PACKAGE_DIR / "vehicles"

#: The paper's goal: x = 0, y = 0, z = 4 m, level, heading north.
DEFAULT_GOAL_POSITION = (0.0, 0.0, 4.0)
#: Control period of the whole stack (the paper's 50 ms, 20 Hz).
CONTROL_PERIOD_S = 0.05
#: The paper's episode: 40 s, 800 control steps.
EPISODE_STEPS = 800
#: The paper's Fig. 3 start: x, y, z (m), roll, pitch, yaw (rad).
FIG3_START = (-5.0, -5.0, 6.0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966)

#: Where runs, trainings, evaluations and sweeps write: ``runs/`` under the working
#: directory (git-ignored in the repository), or ``$MOLA_RUNS_DIR``. Shipping into
#: ``models/`` or ``results/`` is an explicit command.
RUNS_DIR = Path(os.environ.get("MOLA_RUNS_DIR", "runs"))
