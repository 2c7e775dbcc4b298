"""How much power the tuned PID saves by cruising slower (729 grid, in-process).

    python learning/pid_speed_limit.py [SCALE ...]        (default 1.0 0.85 0.7 0.5)

Each SCALE multiplies the outer loop's output limit ν_max (the commanded-twist
saturation of the cascade, ``controller_node.pid``) and leaves every gain alone.
Prints Table II's metrics and the power change against SCALE = 1: the trade an
energy-aware controller can make, since drag power grows with speed (quadratic damping,
Fossen 2021 eq. 6.63) and the T200's electrical power faster than its thrust.
"""

from __future__ import annotations

import sys

from auvstack.vehicle import load_vehicle
from evaluation.rollout import evaluate, paper_grid, rollout
from learning.demonstrations import demonstrator
from power_monitor.model import PowerModel

FIELDS = ("rmse_x", "rmse_y", "rmse_z", "rmse_theta", "settling_time_s", "mean_power_w")


def metric_cells(summary: dict) -> str:
    """Table II's metrics of ``EpisodeMetrics.summary()`` as table cells (W to 1 W)."""
    return " | ".join(f"{summary[f][0]:.3f}" if f != "mean_power_w" else
                      f"{summary[f][0]:.0f}" for f in FIELDS)


def main(scales: list[float]) -> int:
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    base_power = None
    print("| ν_max scale | settled | RMSE x | RMSE y | RMSE z | RMSE θ | t_s (s) | power (W) "
          "| power vs tuned |")
    print("|---|---|---|---|---|---|---|---|---|")
    for scale in [1.0] + [s for s in scales if s != 1.0]:
        s = evaluate(rollout(demonstrator(vehicle, scale), paper_grid(), vehicle),
                     power).summary()
        base_power = base_power or s["mean_power_w"][0]
        print(f"| {scale:g} | {s['settled']}/729 | {metric_cells(s)} | "
              f"{100 * (s['mean_power_w'][0] / base_power - 1):+.0f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main([float(a) for a in sys.argv[1:]] or [0.85, 0.7, 0.5]))
