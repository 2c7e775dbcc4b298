"""How much power a PID saves by cruising slower (729 grid, in-process).

    python learning/pid_speed_limit.py [--gains GAINS.yaml] [SCALE ...]
                                                        (default 1.0 0.85 0.7 0.5)

Each SCALE multiplies the outer loop's output limit ν_max (the commanded-twist
saturation of the cascade, ``controller_node.pid``) and leaves every gain alone; the
gains are MOLA's tuned ones unless ``--gains`` names another file (e.g. a demonstrator's,
``learning/config/pid_demo_hp_robust.yaml``). Prints Table II's metrics and the power
change against SCALE = 1: the trade an energy-aware controller can make, since drag power
grows with speed (quadratic damping, Fossen 2021 eq. 6.63) and the T200's electrical
power faster than its thrust.
"""

from __future__ import annotations

import sys

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from auvstack.metrics import TABLE_II_METRICS

DEFAULT_SCALES = (0.85, 0.7, 0.5)


def metric_cells(summary: dict) -> str:
    """Table II's metrics of ``EpisodeMetrics.summary()`` as table cells (W to 1 W)."""
    return " | ".join(f"{summary[f][0]:.3f}" if f != "mean_power_w" else
                      f"{summary[f][0]:.0f}" for f in TABLE_II_METRICS)


def speed_limit_table(scales: list[float], gains: str | None = None) -> int:
    """Print the table of the module docstring for ``scales`` (1 first, always)."""
    from auvstack.vehicle import load_vehicle
    from evaluation.rollout import evaluate, paper_grid, rollout
    from learning.demonstrations import demonstrator
    from power_monitor.model import PowerModel

    for scale in scales:
        if not scale > 0:
            raise ConfigError(f"SCALE must be > 0, got {scale:g}")
    vehicle = load_vehicle("mola")
    # Every PID built before the table starts: a missing or malformed gains file is one
    # line naming it, not a table cut short.
    pids = {scale: demonstrator(vehicle, scale, gains)
            for scale in [1.0] + [s for s in scales if s != 1.0]}
    power = PowerModel(vehicle.supply_voltage)
    base_power = None
    print("| ν_max scale | settled | RMSE x | RMSE y | RMSE z | RMSE θ | t_s (s) | power (W) "
          "| power vs scale 1 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for scale, pid in pids.items():
        s = evaluate(rollout(pid, paper_grid(), vehicle), power).summary()
        base_power = base_power or s["mean_power_w"][0]
        print(f"| {scale:g} | {s['settled']}/729 | {metric_cells(s)} | "
              f"{100 * (s['mean_power_w'][0] / base_power - 1):+.0f} % |")
    return 0


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="learning/pid_speed_limit.py", description=__doc__)
    p.add_argument("scales", nargs="*", type=float, metavar="SCALE",
                   help=f"ν_max factors (default {' '.join(map(str, DEFAULT_SCALES))})")
    p.add_argument("--gains", default=None,
                   help="a PID gains file, relative to the repository (default: the tuned)")
    args = p.parse_args(argv)
    return run_main("pid_speed_limit",
                    lambda: speed_limit_table(args.scales or list(DEFAULT_SCALES), args.gains))


if __name__ == "__main__":
    sys.exit(main())
