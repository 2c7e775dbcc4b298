"""Actuation latency on the 729 grid, with and without the controller's delay compensation.

    python evaluation/analysis/latency.py [CONTROLLER ...] [--vehicle mola|bluerov2_heavy]
                       (default: pid tqc-hp tqc-ea tqc-hp-robust tqc-ea-robust)

CONTROLLER is anything ``python -m evaluation --controllers`` takes: pid, a shipped
policy's name, a PID gains .yaml or a policy .safetensors (a training run's, say). Each
flies the robustness protocol's latency cases (``evaluation.robustness``: 20-30 and
40-50 ms, uniform jitter), as it is and compensating the mean delay
(``controller_node.delay_compensation``, ``controller_node --compensate-delay``), and
the nominal case. Prints one row per controller: settling time and mean power, each
latency case's change against the nominal, and the episodes settled in each case.
"""

from __future__ import annotations

import sys
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.vehicle import load_vehicle
from evaluation.robustness import cases, fly
from power_monitor.model import PowerModel

GROUPS = ("nominal", "latency 25 ms", "latency 25 ms, compensated", "latency 50 ms",
          "latency 50 ms, compensated")
COLUMNS = ("0 ms", "20-30 ms", "20-30 ms, compensated", "40-50 ms", "40-50 ms, compensated")


def latency_runs(name: str, vehicle_name: str = "mola") -> list[dict]:
    """The robustness metrics of controller ``name`` in each case of :data:`GROUPS`, on
    the vehicle's grid."""
    vehicle = load_vehicle(vehicle_name)
    power = PowerModel(vehicle.supply_voltage)
    by_group = {c.group: c for c in cases(vehicle)}
    return [fly(by_group[g], name, power, vehicle) for g in GROUPS]


def row(label: str, runs: list[dict]) -> str:
    t0, p0 = runs[0]["settling_time_s"][0], runs[0]["mean_power_w"][0]
    cells = [f"{t0:.2f} s, {p0:.1f} W"]
    for r in runs[1:]:
        t, p = r["settling_time_s"][0], r["mean_power_w"][0]
        cells.append(f"{100 * (t / t0 - 1):+.1f} % / {100 * (p / p0 - 1):+.1f} %")
    settled = " / ".join(str(r["settled"]) for r in runs)
    return f"| {label} | " + " | ".join(cells) + f" | {settled} of {runs[0]['episodes']} |"


def main(argv: list[str] | None = None) -> int:
    p = OneLineArgumentParser(prog="latency", description=__doc__.split("\n\n")[0])
    p.add_argument("controllers", nargs="*",
                   default=["pid", "tqc-hp", "tqc-ea", "tqc-hp-robust", "tqc-ea-robust"],
                   help="pid, a shipped policy's name, or a gains / policy path")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    args = p.parse_args(argv)

    def body():
        print("| controller | " + COLUMNS[0] + ": t_s, power | " + " | ".join(
            f"{c}: t_s / power" for c in COLUMNS[1:]) + " | settled, case by case |")
        print("|---|" + "---|" * (len(COLUMNS) + 1))
        for name in args.controllers:
            path = Path(name)
            label = path.parent.name if path.suffix == ".safetensors" else name
            print(row(label, latency_runs(name, args.vehicle)), flush=True)

    return run_main("latency", body)


if __name__ == "__main__":
    sys.exit(main())
