"""The attitude-stiff PID with a softer translational outer loop, on the grid.

    python learning/pid_outer_gain.py [SCALE:KP ...]

The PID family of the front (``make front``) varies one thing, the outer loop's speed
limit ν_max × scale. Each member here also multiplies the translational outer-loop gain
kp (the position loop, Boré et al. eq. 1, ``controller_node.pid``) by KP, as
``learning/pid_demonstrator.py --outer-linear KP`` writes it: ν_d = sat(KP kp e_p,
ν_max × scale). Below 1 the vehicle starts to brake further out and more gently, so it
draws less power at the same cruise speed and settles later; a higher cruise speed buys
the time back. Each argument is one member (default: the members of docs/training.md,
"The outer loop's gain"); each prints its power and Table II's five metrics on the 729
grid, min-power allocation, in-process and noise off, about 85 s a member on one core.
"""

from __future__ import annotations

import sys

from auvstack.vehicle import load_vehicle
from controller_node.controllers import PIDController
from controller_node.pid import MAX_TWIST_LIMIT_SCALE, TUNED_GAINS, PIDGains, load_gains
from evaluation.front import FIVE, STIFF_GAINS, point
from learning.pid_demonstrator import stiff_gains
from power_monitor.model import PowerModel

DEFAULT_MEMBERS = ("0.7:1", "0.7:1.25", "0.7:1.5", "0.72:0.8", "0.74:0.8", "0.75:0.75",
                   "0.76:0.8", "0.8:0.6", "0.8:0.75")


def parse_member(text: str) -> tuple[float, float]:
    try:
        scale, kp = (float(v) for v in text.split(":"))
    except ValueError:
        raise SystemExit(f"pid_outer_gain: member '{text}': use SCALE:KP, e.g. 0.75:0.75") from None
    if not (0 < scale <= MAX_TWIST_LIMIT_SCALE and kp > 0):
        raise SystemExit(f"pid_outer_gain: member '{text}': SCALE must lie in "
                         f"(0, {MAX_TWIST_LIMIT_SCALE:g}] and KP be > 0")
    return scale, kp


def soft_gains(scale: float, kp: float) -> PIDGains:
    """The attitude-stiff gains as ``learning/pid_demonstrator.py --outer-linear kp``
    derives them from the tuned ones, with ν_max × ``scale``."""
    return stiff_gains(load_gains(TUNED_GAINS), outer_linear=kp).with_twist_limit(scale)


def main(argv: list[str]) -> int:
    members = [parse_member(m) for m in argv or DEFAULT_MEMBERS]
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    print("| member (scale, translational outer kp ×) | power (W) | x / y / z RMSE (m) "
          "| θ (rad) | t_s (s) | settled |\n|---|---|---|---|---|---|")
    for scale, kp in members:
        controller = PIDController(vehicle, STIFF_GAINS, "min-power")
        controller.pid.gains = soft_gains(scale, kp)  # as make front flies its members
        r = point(controller, vehicle, power)
        x, y, z, theta, t_s = (r[k] for k in FIVE)
        print(f"| attitude-stiff ×{scale:g}, kp ×{kp:g} | {r['power']:.1f} | {x:.3f} / "
              f"{y:.3f} / {z:.3f} | {theta:.3f} | {t_s:.2f} | {r['settled']}/729 |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
