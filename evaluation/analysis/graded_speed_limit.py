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
``--angular-scale A`` the angular limit × A on top of scale; ``--write PATH`` writes the
one member's gains file (its ``graded_limit`` and limits, ``controller_node/pid.py``) for
the PID, a residual's base or ``make front --pids`` instead of flying it.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.vehicle import load_vehicle
from controller_node.controllers import PIDController
from controller_node.pid import (
    TRANSLATIONAL_DOFS,
    CascadedPID,
    GradedLimit,
    PIDGains,
    load_gains,
    save_gains,
)
from evaluation.front import FIVE, STIFF_GAINS, point
from power_monitor.model import PowerModel

DEFAULT_MEMBERS = ("0.75:4:0.67:2", "0.65:3:0.67:2", "0.65:2:0.5:2")


def graded_gains(gains: PIDGains, scale: float, d0: float, exponent: float, cap: float,
                 floor: float = 1.0, per_axis: bool = False, heave_graded: bool = True,
                 angular_scale: float = 1.0) -> PIDGains:
    """``gains`` at ν_max × ``scale``, angular ν_max × ``angular_scale`` on top, with the
    translational limit graded (:class:`controller_node.pid.GradedLimit`): what a gains
    file's ``graded_limit`` flies (module docstring)."""
    if not angular_scale > 0:
        raise ValueError(f"the angular scale must be > 0, got {angular_scale}")
    scaled = gains.with_twist_limit(scale)
    limit = scaled.outer.output_limit.copy()
    limit[3:] *= angular_scale
    dofs = TRANSLATIONAL_DOFS if heave_graded else TRANSLATIONAL_DOFS[:2]
    return replace(scaled, outer=replace(scaled.outer, output_limit=limit),
                   graded_limit=GradedLimit(d0, exponent, cap, floor, per_axis, dofs))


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
    p.add_argument("--write", metavar="PATH", default=None)
    args = p.parse_args(argv)
    gains = load_gains(args.gains)  # a missing or malformed file: one line, before any row
    members = []  # (SCALE, D0, EXPONENT, CAP, FLOOR), its gains
    for text in args.members:
        values = parse_member(text)
        try:
            members.append((values, graded_gains(gains, *values, args.per_axis,
                                                 not args.heave_ungraded,
                                                 args.angular_scale)))
        except ValueError as err:
            raise SystemExit(f"graded_speed_limit: member '{text}': {err}") from None
    if args.write is not None:
        if len(members) != 1:
            raise SystemExit(f"graded_speed_limit: --write takes one member, got "
                             f"{len(members)}")
        [(_, member)] = members
        save_gains(member, args.write, tuning={"graded_from": args.gains,
                                               "member": args.members[0]})
        print(f"wrote {args.write}")
        return 0
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    label = Path(args.gains).stem
    print("| member (scale, D0 m, exponent, cap, floor) | power (W) | x / y / z RMSE (m) "
          "| θ (rad) | t_s (s) | settled |\n|---|---|---|---|---|---|")
    for (scale, d0, exponent, cap, floor), member in members:
        controller = PIDController(vehicle, args.gains, "min-power")
        controller.pid = CascadedPID(vehicle, member, allocation="min-power")
        r = point(controller, vehicle, power)
        x, y, z, theta, t_s = (r[k] for k in FIVE)
        print(f"| {label} ×{scale:g}, graded {d0:g} / {exponent:g} / {cap:g} / {floor:g} "
              f"| {r['power']:.1f} | {x:.3f} / {y:.3f} / {z:.3f} | {theta:.3f} | {t_s:.2f} "
              f"| {r['settled']}/729 |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(run_main("graded_speed_limit.py", lambda: main(sys.argv[1:])))
