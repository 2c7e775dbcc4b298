"""What a twist-limit or twist-gain residual policy scales its PID's speed by along a flight.

    python evaluation/analysis/learned_limit.py POLICY.safetensors [--every S]

POLICY is a residual policy in the ``twist-limit`` space (:mod:`controller_node.residual`:
ν_max,eff = ν_max ⊙ 2^(κ_eff a_π)) or the ``twist-gain`` space (ν_d = 2^(κ_eff a_π) ⊙
ν_d,PID: the factor acts on the whole command, below the limit too). It flies four starts
of the 729 grid, in-process and noise off (5 m short of the goal along surge; diagonal,
7.3 m off and 2 m below; level at the goal, rolled 90°; diagonal, pitched and yawed
90°), and prints, every ``--every`` seconds (default 0.5), the distance to the goal and
each DOF's factor 2^(κ_eff a_π): above 1 the policy lets that DOF run faster than its
base PID, below 1 slower.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack import CONTROL_PERIOD_S
from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from auvstack.vehicle import load_vehicle
from controller_node.controllers import load_controller
from controller_node.residual import DOF_NAMES
from evaluation.rollout import rollout

HALF_PI = np.pi / 2
STARTS = np.array([[-5.0, 0.0, 4.0, 0.0, 0.0, 0.0], [5.0, 5.0, 6.0, 0.0, 0.0, 0.0],
                   [0.0, 0.0, 4.0, HALF_PI, 0.0, 0.0], [5.0, -5.0, 2.0, 0.0, HALF_PI, HALF_PI]])
STEPS = 200  # 10 s: past every start's settling


FACTOR_SPACES = ("twist-limit", "twist-gain")  # the residual spaces whose a_π is a factor


def limit_factors(spec: str, starts: np.ndarray = STARTS, steps: int = STEPS):
    """(distance (steps, N), factor (steps, N, 6)) of the twist-limit or twist-gain policy
    ``spec`` flying ``starts`` (rows x, y, z, roll, pitch, yaw) for ``steps`` control
    steps."""
    vehicle = load_vehicle("mola")
    controller = load_controller(spec, vehicle)
    base = getattr(controller, "base", None)
    if base is None or base.spec.space not in FACTOR_SPACES:
        raise ConfigError(f"not a residual policy in the {' or '.join(FACTOR_SPACES)} space",
                          source=spec)
    distance, factor = [], []
    observe, fly = base.action, base.applied

    def observed(position, quaternion, nu, goal_position, goal_quaternion):
        distance.append(np.linalg.norm(np.asarray(position, dtype=float).reshape(-1, 3)
                                       - np.asarray(goal_position, dtype=float), axis=-1))
        return observe(position, quaternion, nu, goal_position, goal_quaternion)

    def flown(base_entries, residual):
        factor.append(2.0 ** (base.spec.scale * base.fade * np.clip(residual, -1.0, 1.0)
                              * base.dof_mask))
        return fly(base_entries, residual)

    base.action, base.applied = observed, flown
    rollout(controller, starts, vehicle, steps=steps)
    return np.array(distance), np.array(factor)


def main(argv: list[str]) -> int:
    p = OneLineArgumentParser(prog="learned_limit.py", description=__doc__.splitlines()[0])
    p.add_argument("policy")
    p.add_argument("--every", type=float, default=0.5, help="seconds between rows")
    args = p.parse_args(argv)
    if not args.every >= CONTROL_PERIOD_S:
        raise ConfigError(f"--every {args.every}: must be at least one control period "
                          f"({CONTROL_PERIOD_S} s)")
    distance, factor = limit_factors(args.policy)
    stride = round(args.every / CONTROL_PERIOD_S)
    for e, start in enumerate(STARTS):
        print(f"\nstart x, y, z {start[:3].tolist()} m, roll, pitch, yaw "
              f"{np.round(start[3:], 2).tolist()} rad")
        print("| t (s) | distance (m) | " + " | ".join(DOF_NAMES) + " |")
        print("|---" * (2 + len(DOF_NAMES)) + "|")
        for k in range(0, len(distance), stride):
            print(f"| {k * CONTROL_PERIOD_S:.1f} | {distance[k, e]:.2f} | "
                  + " | ".join(f"{f:.2f}" for f in factor[k, e]) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(run_main("learned_limit.py", lambda: main(sys.argv[1:])))
