"""How many of a controller's watts its allocation costs (in-process, 729 grid, noise off).

    python evaluation/analysis/reallocation.py [CONTROLLER ...] [--every K]
                                               (default: pid tqc-hp tqc-ea
                                                tqc-hp-robust tqc-ea-robust, K = 1)

CONTROLLER is anything ``python -m evaluation --controllers`` takes. Each flies the grid
(every K-th start); each step's eight PWM give eight steady thrusts (the T200 curve),
hence the wrench τ = T f the thrusters applied; the min-power allocation
(:mod:`controller_node.allocation`) gives that same wrench on the fewest watts. The
ratio of the two powers is what the controller's own allocation costs: a static,
step-by-step figure (the flight is not re-flown), for the PID and for a policy alike.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack.t200 import load_table, thrust_from_pwm
from auvstack.vehicle import Vehicle, load_vehicle
from controller_node.allocation import Allocator
from controller_node.controllers import load_controller
from evaluation.rollout import paper_grid, rollout
from power_monitor.model import PowerModel

DEFAULT_CONTROLLERS = ("pid", "tqc-hp", "tqc-ea", "tqc-hp-robust", "tqc-ea-robust")
CHUNK_STEPS = 8192  # rows per min-power search: its lattice holds 225 × 8 forces per row


def reallocated_watts(pwm: np.ndarray, vehicle: Vehicle, power: PowerModel,
                      allocator: Allocator) -> tuple[float, float]:
    """(mean watts of ``pwm``, mean watts of the same wrenches min-power allocated);
    ``pwm`` (..., 8)."""
    pwm = np.asarray(pwm, dtype=float).reshape(-1, vehicle.T.shape[1])
    tau = thrust_from_pwm(pwm, load_table(vehicle.supply_voltage)) @ vehicle.T.T
    own = power.watts(pwm).sum(-1).mean()
    best = np.concatenate([power.watts(allocator.pwm(tau[i:i + CHUNK_STEPS])).sum(-1)
                           for i in range(0, len(tau), CHUNK_STEPS)])
    return float(own), float(best.mean())


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    every = 1
    if "--every" in args:
        i = args.index("--every")
        every = int(args[i + 1])
        del args[i:i + 2]
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    allocator = Allocator(vehicle, "min-power")
    starts = paper_grid()[::every]
    print(f"{len(starts)} grid starts; the same wrenches, min-power allocated:")
    for name in args or DEFAULT_CONTROLLERS:
        traj = rollout(load_controller(name, vehicle), starts, vehicle)
        own, best = reallocated_watts(traj.pwm, vehicle, power, allocator)
        print(f"  {name:14s} {own:6.1f} W own allocation, {best:6.1f} W min-power: "
              f"{100 * (1 - best / own):4.1f} % of its watts in the allocation", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
