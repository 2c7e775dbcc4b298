"""The attitude-stiff PID with its speed limit graded by the distance to the goal, on the grid.

    python evaluation/analysis/graded_speed_limit.py [--gains PATH] [--per-axis]
        [--heave-ungraded] [--angular-scale A] [SCALE:D0:EXPONENT:CAP[:FLOOR] ...]

The PID family of the front (``make front``) cruises at ν_max × scale whatever the
distance. With drag-dominated power (P ∝ v³) and an accuracy cost ∫e² dt, the speed
that minimises ∫(e² + λ P) dt for a straight run grows with the distance, v ∝ e^(2/3)
(the Hamiltonian of the free-end-time problem is 0: e² = 2 λ c v³), not a constant. A
PID with that shape is outside the family: each member here keeps the family's gains
and min-power allocation, and its outer loop's translational limit is

    ν_max,lin × scale × clip((‖p_d − p‖ / D0)^EXPONENT, FLOOR, CAP),

FLOOR 1 unless given (the PID itself within D0; below 1 it runs slower than the family
on the middle metres), the angular limit ν_max,ang × scale as in the family. Each
argument is one member (default: the three of docs/training.md); each prints its power
and Table II's five metrics on the 729 grid, min-power allocation, in-process and noise
off. Options: ``--gains`` another PID gains file (default the attitude-stiff one);
``--per-axis`` grades each body axis on its own error |e_i| instead of ‖p_d − p‖ (the
grid's RMSE is per axis); ``--heave-ungraded`` leaves heave at ν_max × scale;
``--angular-scale A`` the angular limit × A on top of scale.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from auvstack.cli import OneLineArgumentParser, run_main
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
                 cap: float, allocation: str = "min-power", floor: float = 1.0,
                 per_axis: bool = False, heave_graded: bool = True,
                 angular_scale: float = 1.0):
        if not (d0 > 0 and exponent >= 0 and cap >= 1 and 0 < floor <= 1
                and angular_scale > 0):
            raise ValueError(f"graded limit needs D0 > 0, EXPONENT >= 0, CAP >= 1, "
                             f"0 < FLOOR <= 1 and an angular scale > 0, got {d0}, {exponent}, "
                             f"{cap}, {floor}, {angular_scale}")
        super().__init__(vehicle, gains, allocation=allocation)
        self.d0, self.exponent, self.cap, self.floor = d0, exponent, cap, floor
        self.per_axis, self.heave_graded = per_axis, heave_graded
        self.angular_scale = angular_scale

    def graded_limit(self, position, quaternion, goal_position, goal_quaternion) -> np.ndarray:
        """Each row's ν_max (N, 6): translational × clip((d / d0)^exponent, floor, cap),
        d the distance to the goal or, per axis, that body axis's |e_i|."""
        if self.per_axis:
            e_body = self.pose_error_body(position, quaternion, goal_position,
                                          goal_quaternion)[:, :3]
            distance = np.abs(e_body)
        else:
            distance = np.linalg.norm(np.asarray(goal_position, float)
                                      - np.asarray(position, float), axis=-1)[:, None]
        factor = np.clip((distance / self.d0) ** self.exponent, self.floor, self.cap)
        grade = np.ones((len(factor), 6))
        grade[:, :3] = factor
        if not self.heave_graded:
            grade[:, 2] = 1.0
        grade[:, 3:] = self.angular_scale
        return self.gains.outer.output_limit * grade

    def twist_command(self, position, quaternion, nu, goal_position, goal_quaternion,
                      twist_limit=None) -> np.ndarray:
        limit = self.graded_limit(position, quaternion, goal_position, goal_quaternion) \
            if twist_limit is None else twist_limit
        return super().twist_command(position, quaternion, nu, goal_position,
                                     goal_quaternion, limit)


def parse_member(text: str) -> tuple[float, float, float, float, float]:
    """SCALE:D0:EXPONENT:CAP[:FLOOR] as numbers, FLOOR 1 where it is left out."""
    try:
        values = [float(v) for v in text.split(":")]
        if len(values) not in (4, 5):
            raise ValueError
    except ValueError:
        raise SystemExit(f"graded_speed_limit: member '{text}': use "
                         f"SCALE:D0:EXPONENT:CAP[:FLOOR], e.g. 0.75:4:0.67:2") from None
    return tuple(values + [1.0] * (5 - len(values)))


def main(argv: list[str]) -> int:
    p = OneLineArgumentParser(prog="graded_speed_limit.py",
                              description=__doc__.splitlines()[0])
    p.add_argument("members", nargs="*", default=list(DEFAULT_MEMBERS))
    p.add_argument("--gains", default=str(STIFF_GAINS))
    p.add_argument("--per-axis", action="store_true")
    p.add_argument("--heave-ungraded", action="store_true")
    p.add_argument("--angular-scale", type=float, default=1.0)
    args = p.parse_args(argv)
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    members = [parse_member(m) for m in args.members]
    gains = load_gains(args.gains)  # a missing or malformed file: one line, before any row
    label = Path(args.gains).stem
    print("| member (scale, D0 m, exponent, cap, floor) | power (W) | x / y / z RMSE (m) "
          "| θ (rad) | t_s (s) | settled |\n|---|---|---|---|---|---|")
    for scale, d0, exponent, cap, floor in members:
        controller = PIDController(vehicle, args.gains, "min-power")
        controller.pid = GradedLimitPID(vehicle, gains.with_twist_limit(scale), d0, exponent,
                                        cap, floor=floor, per_axis=args.per_axis,
                                        heave_graded=not args.heave_ungraded,
                                        angular_scale=args.angular_scale)
        r = point(controller, vehicle, power)
        x, y, z, theta, t_s = (r[k] for k in FIVE)
        print(f"| {label} ×{scale:g}, graded {d0:g} / {exponent:g} / {cap:g} / {floor:g} "
              f"| {r['power']:.1f} | {x:.3f} / {y:.3f} / {z:.3f} | {theta:.3f} | {t_s:.2f} "
              f"| {r['settled']}/729 |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(run_main("graded_speed_limit.py", lambda: main(sys.argv[1:])))
