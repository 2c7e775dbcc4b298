"""python -m power_monitor: T200 power from PWM, live on LCM, from a log, or fit.

    python -m power_monitor [--voltage 16] [--mode polynomial|table]   live
                            [--vehicle mola] [--battery model|measured]
    python -m power_monitor report FILE [--json]                        energy report
    python -m power_monitor fit --voltage 16                            fit + report + PNG
"""

from __future__ import annotations

import json
import signal
import sys

from auvstack.cli import OneLineArgumentParser, add_lcm_arguments, run_main
from auvstack.errors import ConfigError

PROG = "power_monitor"


def do_fit(voltage: float, plot: bool = True) -> dict:
    from auvstack.power import fit_path
    from auvstack.t200 import load_table
    from power_monitor.model import fit, fit_report, save_fit

    if voltage not in (10, 12, 14, 16, 18, 20):
        raise ConfigError(f"--voltage {voltage}: measured tables are 10, 12, 14, 16, 18, 20 V")
    table = load_table(voltage)
    pf = fit(table)
    report = fit_report(pf, table)
    path = fit_path(voltage)
    save_fit(pf, report, path)
    print(f"T200 {voltage:g} V: dead band {pf.dead_band[0]:.0f}-{pf.dead_band[1]:.0f} µs = 0 W; "
          f"RMSE {report['rmse_w']:.2f} W, max error {report['max_error_w']:.2f} W at "
          f"{report['max_error_at_pwm_us']:.0f} µs over {report['points']} points -> {path}")
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np

        from auvstack.t200 import PWM_MAX, PWM_MIN

        grid = np.arange(PWM_MIN, PWM_MAX + 1)
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(table.pwm_us, table.power_w, ".", label="measured (Blue Robotics 2019)")
        ax.plot(grid, pf.watts(grid), "-", label="4th-order fit per half")
        ax.set_xlabel("PWM (µs)")
        ax.set_ylabel("electrical power (W)")
        ax.set_title(f"T200 at {voltage:g} V: RMSE {report['rmse_w']:.2f} W, "
                     f"max {report['max_error_w']:.1f} W")
        ax.legend()
        ax.grid(alpha=0.3)
        png = path.with_suffix(".png")
        fig.tight_layout()
        fig.savefig(png, dpi=110)
        plt.close(fig)
        print(f"plot: {png}")
    return report


def live_battery(args):
    """The battery estimator the live monitor keeps (None for a vehicle file without a
    battery block); a bad value is a one-line ConfigError."""
    from auvstack.vehicle import load_vehicle
    from power_monitor.battery import BatteryEstimator

    if not 0.0 <= args.state_of_charge <= 1.0:
        raise ConfigError(f"--state-of-charge {args.state_of_charge:g}: give 0-1")
    if not args.endurance_window > 0:
        raise ConfigError(f"--endurance-window {args.endurance_window:g}: give seconds > 0")
    vehicle = load_vehicle(args.vehicle)
    if vehicle.battery is None:
        return None
    return BatteryEstimator(vehicle.battery, args.state_of_charge, args.endurance_window,
                            measured_only=args.battery == "measured")


def battery_line(args, battery) -> str:
    """What the start line says of the battery."""
    if battery is None:
        return f"no battery block in {args.vehicle}: no BATTERY, no endurance"
    b = battery.battery
    pack = (f"battery {b.cells_series}S {b.chemistry.name} {b.capacity_wh:g} Wh, reserve "
            f"{b.reserve_wh:.1f} Wh")
    if args.battery == "measured":
        pack += ", measured (waiting for BATTERY)"
    else:
        pack += f", modelled from {100 * args.state_of_charge:g} % until BATTERY is measured"
    return pack


def build_parser() -> OneLineArgumentParser:
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    p.add_argument("command", nargs="?", choices=["live", "fit", "report"], default="live",
                   help="live (default): POWER for every THRUSTER_PWM on the bus; fit: write "
                        "the polynomial YAML for --voltage; report LOG: the energy of an LCM log")
    p.add_argument("log", nargs="?", default=None, help="report: the LCM log file")
    add_lcm_arguments(p)
    p.add_argument("--voltage", type=float, default=16.0,
                   help="bus voltage of the T200 fit, 12-20 V (default 16)")
    p.add_argument("--mode", choices=["polynomial", "table"], default="polynomial",
                   help="the 4th-order fit (default) or the measured table, interpolated")
    p.add_argument("--thrusters", type=int, default=8, help="thrusters per PWM message (8)")
    p.add_argument("--watchdog", type=float, default=0.5,
                   help="cap on one integration interval, s (the ESC watchdog)")
    p.add_argument("--vehicle", default="mola",
                   help="mola, bluerov2_heavy or PATH.yaml: whose battery block to model "
                        "(live; a vehicle file without one: no BATTERY, no endurance)")
    p.add_argument("--battery", choices=["model", "measured"], default="model",
                   help="model (default): publish BATTERY from the battery model until a "
                        "BATTERY from another sender arrives, then take that; measured: wait "
                        "for the measured BATTERY and never publish one")
    p.add_argument("--state-of-charge", type=float, default=1.0,
                   help="the model's state of charge at the start and after each SIM_RESET, "
                        "0-1 (default 1: full)")
    p.add_argument("--endurance-window", type=float, default=30.0,
                   help="seconds of draw that BATTERY_ENDURANCE averages (default 30)")
    p.add_argument("--json", action="store_true", help="report: print the report as JSON")
    p.add_argument("--no-plot", action="store_true", help="fit: skip the PNG of the fit")
    return p


def print_report(args, report: dict) -> None:
    """``report LOG``: the log's energy per thruster, as text or ``--json``."""
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"log {args.log}: {report['pwm_messages']} PWM messages over "
          f"{report['duration_s']:.2f} s, {report['rejected_messages']} rejected, "
          f"{report['clamped_values']} values clamped")
    for i, e in enumerate(report["thruster_energy_j"]):
        print(f"  thruster {i + 1}: {e:.3f} J")
    print(f"  total: {report['total_energy_j']:.3f} J, mean power "
          f"{report['mean_power_w']:.3f} W")


def run_monitor_live(args, monitor, battery) -> None:
    """POWER (and the battery's messages) for every THRUSTER_PWM until SIGTERM or SIGINT."""
    from auvstack import lcmio
    from power_monitor.node import run_live

    lc = lcmio.open_lcm(args.lcm_url, PROG)
    running = [True]

    def stop(signum, frame):
        running[0] = False

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    sys.stderr.write(f"{PROG}: T200 at {args.voltage:g} V ({args.mode}), "
                     f"{battery_line(args, battery)}, prefix {args.prefix}\n")
    run_live(lc, monitor, args.prefix, lambda: running[0])


def main(argv=None) -> int:
    p = build_parser()
    args = p.parse_args(argv)
    if (args.command == "report") != (args.log is not None):
        p.error("a log file goes with report, and only there: power_monitor report LOG")

    def body():
        from power_monitor.model import PowerModel
        from power_monitor.node import PowerMonitor, process_log

        if args.command == "fit":
            do_fit(args.voltage, plot=not args.no_plot)
            return 0
        battery = live_battery(args) if args.command == "live" else None
        monitor = PowerMonitor(PowerModel(args.voltage, args.mode), args.thrusters, args.watchdog,
                               battery)
        if args.command == "report":
            print_report(args, process_log(args.log, monitor, args.prefix))
        else:
            run_monitor_live(args, monitor, battery)
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
