"""The attitude-stiff PID with its speed limit graded by the distance to the goal, on the grid.

    python evaluation/analysis/graded_speed_limit.py [SCALE:D0:EXPONENT:CAP ...]

The PID family of the front (``make front``) cruises at ν_max × scale whatever the
distance. With drag-dominated power (P ∝ v³) and an accuracy cost ∫e² dt, the speed
that minimises ∫(e² + λ P) dt for a straight run grows with the distance, v ∝ e^(2/3)
(the Hamiltonian of the free-end-time problem is 0: e² = 2 λ c v³), not a constant. A
PID with that shape is outside the family: each member here keeps the family's gains
and min-power allocation, and its outer loop's translational limit is

    ν_max,lin × scale × clip((‖p_d − p‖ / D0)^EXPONENT, 1, CAP),

the angular limit ν_max,ang × scale as in the family. Each argument is one member
(default: the three of docs/training.md); each prints its power and Table II's five
metrics on the 729 grid, min-power allocation, in-process and noise off.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack.vehicle import Vehicle, load_vehicle
from controller_node.controllers import PIDController
from controller_node.pid import CascadedPID, PIDGains, load_gains
from evaluation.front import FIVE, STIFF_GAINS, point
from power_monitor.model import PowerModel

DEFAULT_MEMBERS = ("0.75:4:0.67:2", "0.65:3:0.67:2", "0.65:2:0.5:2")


class GradedLimitPID(CascadedPID):
    """A cascaded PID whose translational ν_max grows with the distance to the goal
    (module docstring); at ‖p_d − p‖ ≤ ``d0`` it is the PID with ``gains`` itself."""

    def __init__(self, vehicle: Vehicle, gains: PIDGains, d0: float, exponent: float,
                 cap: float, allocation: str = "min-power"):
        if not (d0 > 0 and exponent >= 0 and cap >= 1):
            raise ValueError(f"graded limit needs D0 > 0, EXPONENT >= 0 and CAP >= 1, got "
                             f"{d0}, {exponent}, {cap}")
        super().__init__(vehicle, gains, allocation=allocation)
        self.d0, self.exponent, self.cap = d0, exponent, cap

    def graded_limit(self, position, goal_position) -> np.ndarray:
        """Each row's ν_max (N, 6): translational × clip((d / d0)^exponent, 1, cap)."""
        distance = np.linalg.norm(np.asarray(goal_position, float) - np.asarray(position, float),
                                  axis=-1)
        factor = np.clip((distance / self.d0) ** self.exponent, 1.0, self.cap)
        grade = np.ones((len(distance), 6))
        grade[:, :3] = factor[:, None]
        return self.gains.outer.output_limit * grade

    def twist_command(self, position, quaternion, nu, goal_position, goal_quaternion,
                      twist_limit=None) -> np.ndarray:
        limit = self.graded_limit(position, goal_position) if twist_limit is None \
            else twist_limit
        return super().twist_command(position, quaternion, nu, goal_position,
                                     goal_quaternion, limit)


def parse_member(text: str) -> tuple[float, float, float, float]:
    try:
        scale, d0, exponent, cap = (float(v) for v in text.split(":"))
    except ValueError:
        raise SystemExit(f"graded_speed_limit: member '{text}': use SCALE:D0:EXPONENT:CAP, "
                         f"e.g. 0.75:4:0.67:2") from None
    return scale, d0, exponent, cap


def main(argv: list[str]) -> int:
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    print("| member (scale, D0 m, exponent, cap) | power (W) | x / y / z RMSE (m) | θ (rad) "
          "| t_s (s) | settled |\n|---|---|---|---|---|---|")
    for scale, d0, exponent, cap in (parse_member(m) for m in argv or DEFAULT_MEMBERS):
        controller = PIDController(vehicle, STIFF_GAINS, "min-power")
        controller.pid = GradedLimitPID(vehicle, load_gains(STIFF_GAINS).with_twist_limit(scale),
                                        d0, exponent, cap)
        r = point(controller, vehicle, power)
        x, y, z, theta, t_s = (r[k] for k in FIVE)
        print(f"| attitude-stiff ×{scale:g}, graded {d0:g} / {exponent:g} / {cap:g} "
              f"| {r['power']:.1f} | {x:.3f} / {y:.3f} / {z:.3f} | {theta:.3f} | {t_s:.2f} "
              f"| {r['settled']}/729 |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
