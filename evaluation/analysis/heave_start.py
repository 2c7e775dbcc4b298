"""Where a controller's z RMSE comes from on the 729 grid (in-process, noise off).

    python evaluation/analysis/heave_start.py [CONTROLLER ...]      (default: pid tqc-hp)

CONTROLLER is anything ``python -m evaluation --controllers`` takes: pid, tqc-hp,
tqc-ea, a PID gains .yaml or a weights-only policy .safetensors. Prints

1. the mean z RMSE over the grid's starts at the goal depth (z = 4 m) and over those
   2 m above or below it, with the mean |e_z| on the offset starts at 0.5, 1 and 2 s:
   how fast the controller gets going in heave;
2. the PWM of the eight thrusters in the first control step of a pure heave start
   (level, at the goal's x, y, 2 m above it): a pseudo-inverse allocation drives them in
   symmetric pairs; an uneven command wastes thrust on moments it must then cancel.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack import CONTROL_PERIOD_S, DEFAULT_GOAL_POSITION
from auvstack.vehicle import load_vehicle
from controller_node.controllers import load_controller
from evaluation.rollout import evaluate, paper_grid, rollout

GOAL_DEPTH_M = float(DEFAULT_GOAL_POSITION[2])
TIMES_S = (0.5, 1.0, 2.0)
PURE_HEAVE_START = np.array([[0.0, 0.0, GOAL_DEPTH_M - 2.0, 0.0, 0.0, 0.0]])


def heave_split(traj, starts: np.ndarray) -> dict:
    """Mean z RMSE at and off the goal depth; mean |e_z| of the offset starts at TIMES_S."""
    rmse_z = evaluate(traj).rmse_z
    offset = ~np.isclose(starts[:, 2], GOAL_DEPTH_M)
    e_z = np.abs(np.asarray(traj.pos_err)[:, offset, 2])  # (steps, episodes)
    return {"at_goal_depth": float(rmse_z[~offset].mean()),
            "offset_2m": float(rmse_z[offset].mean()),
            "e_z_offset": [float(e_z[round(t / CONTROL_PERIOD_S)].mean()) for t in TIMES_S]}


def main(names: list[str]) -> int:
    vehicle = load_vehicle("mola")
    grid = paper_grid()
    print("| controller | z RMSE, starts at the goal depth (m) | z RMSE, starts 2 m off (m) | "
          "mean \\|e_z\\| of those at " + ", ".join(f"{t:g}" for t in TIMES_S) + " s (m) |")
    print("|---|---|---|---|")
    # The pure heave start is one of the grid's: its first command comes from the same rollout.
    heave_index = int(np.flatnonzero(np.all(np.isclose(grid, PURE_HEAVE_START), axis=1))[0])
    firsts = []
    for name in names:
        traj = rollout(load_controller(name, vehicle), grid, vehicle)
        split = heave_split(traj, grid)
        print(f"| {name} | {split['at_goal_depth']:.3f} | {split['offset_2m']:.3f} | "
              + " / ".join(f"{v:.2f}" for v in split["e_z_offset"]) + " |")
        firsts.append((name, np.asarray(traj.pwm)[0, heave_index]))
    print("\n| controller | first-step PWM of thrusters 1-8 (µs), pure heave start |")
    print("|---|---|")
    for name, pwm in firsts:
        print(f"| {name} | " + " ".join(f"{p:.0f}" for p in pwm) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["pid", "tqc-hp"]))
