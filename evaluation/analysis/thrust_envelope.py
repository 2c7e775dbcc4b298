"""How hard the vehicle can push in each body direction: its pure-force envelope.

    python evaluation/analysis/thrust_envelope.py [--vehicle mola]

For a body-frame direction d, the largest s such that some thrusts u_i within the T200's
steady range [max reverse, max forward] give the generalised force τ = T u = (s·d, 0, 0, 0)
— a pure force along d, no other force and no moment (Fossen 2021, ch. 11: τ = T u with
T the thrust configuration matrix, ``Vehicle.T``). A linear programme (scipy's HiGHS).

Why it matters for TQC-HP against the PID: MOLA's 8 oblique thrusters push 183 N along body x or y
but 129 N along the body diagonal (x + y)/√2 and 258 N along body z. A controller that holds
the goal attitude while it translates, as the PID's attitude loop does, pushes a
diagonal grid start ((±5, ±5) m) with 129 N; one that turns its strong axes toward the
goal first gets there sooner and pays eq. 5's attitude term (weight 1.8, below 4 for
x and y) for it.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from scipy.optimize import linprog

from auvstack import t200
from auvstack.vehicle import load_vehicle

ANGLES_DEG = (0, 10, 20, 30, 45, 60, 90)
PLANES = {  # direction at angle a from body x (or y) toward the second axis
    "x → y (yaw)": lambda a: (np.cos(a), np.sin(a), 0.0),
    "x → z (pitch)": lambda a: (np.cos(a), 0.0, np.sin(a)),
    "y → z (roll)": lambda a: (0.0, np.cos(a), np.sin(a)),
}


def max_pure_force(configuration: np.ndarray, direction, thrust_min_n: float,
                   thrust_max_n: float) -> float:
    """Largest s ≥ 0 with T u = (s·d̂, 0, 0, 0), thrust_min ≤ u_i ≤ thrust_max (N)."""
    configuration = np.asarray(configuration, dtype=float)
    d = np.asarray(direction, dtype=float)
    if configuration.ndim != 2 or configuration.shape[0] != 6 or d.shape != (3,):
        raise ValueError(f"need a 6 × n configuration matrix and a 3-vector, got "
                         f"{configuration.shape} and {d.shape}")
    if not np.linalg.norm(d) > 0:
        raise ValueError("direction must be non-zero")
    n = configuration.shape[1]
    # Unknowns (u_1 … u_n, s): T u − (s·d̂, 0) = 0, maximise s.
    a_eq = np.zeros((6, n + 1))
    a_eq[:, :n] = configuration
    a_eq[:3, n] = -d / np.linalg.norm(d)
    cost = np.zeros(n + 1)
    cost[n] = -1.0
    result = linprog(cost, A_eq=a_eq, b_eq=np.zeros(6),
                     bounds=[(thrust_min_n, thrust_max_n)] * n + [(0.0, None)],
                     method="highs")
    if result.status != 0:
        raise RuntimeError(f"linprog: {result.message}")
    return float(result.x[n])


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    args = parser.parse_args(argv)
    vehicle = load_vehicle(args.vehicle)
    inverse = t200.ThrustInverse.at_supply(vehicle.supply_voltage)
    lo, hi = inverse.max_reverse_n, inverse.max_forward_n
    print(f"{vehicle.name}: {vehicle.num_thrusters} thrusters, each {lo:.1f} to {hi:.1f} N "
          f"at {vehicle.supply_voltage:g} V; largest pure force (N), no moment:")
    print("| body direction | " + " | ".join(f"{a}°" for a in ANGLES_DEG) + " |")
    print("|---" * (len(ANGLES_DEG) + 1) + "|")
    for plane, direction in PLANES.items():
        cells = [f"{max_pure_force(vehicle.T, direction(np.radians(a)), lo, hi):.0f}"
                 for a in ANGLES_DEG]
        print(f"| {plane} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
