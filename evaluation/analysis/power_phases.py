"""Mean power and action change per episode phase on the 729 grid (in-process).

    python evaluation/analysis/power_phases.py pid tqc-hp tqc-ea

For each controller: mean total electrical power (W), mean Σ|a_t − a_{t−1}| (the
action-change term of eq. 5) and mean |a| over steps 0-2 s, 2-6 s, 6-10 s and 20-40 s.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack.vehicle import load_vehicle
from controller_node import task
from controller_node.controllers import load_controller
from evaluation.rollout import paper_grid, rollout
from power_monitor.model import PowerModel

PHASES = ((0, 40), (40, 120), (120, 200), (400, 800))  # control steps of 50 ms


def main(names: list[str]) -> int:
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    for name in names:
        traj = rollout(load_controller(name, vehicle), paper_grid(), vehicle)
        watts = power.watts(traj.pwm).sum(axis=-1)
        action = task.pwm_to_action(traj.pwm)
        change = np.abs(np.diff(action, axis=0)).sum(axis=-1)
        for lo, hi in PHASES:
            span = f"{lo * 0.05:4.0f}-{hi * 0.05:2.0f} s"
            print(f"{name:>8} {span}: power {watts[lo:hi].mean():6.0f} W  sum|da| "
                  f"{change[lo:hi].mean():.3f}  mean|a| {np.abs(action[lo:hi]).mean():.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["pid", "tqc-hp", "tqc-ea"]))
