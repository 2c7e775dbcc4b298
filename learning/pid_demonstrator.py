"""Write the attitude-stiff PID that seeds TQC-HP, and compare it with the tuned PID.

    python learning/pid_demonstrator.py [--out learning/config/pid_demo_hp.yaml]

TQC-HP is seeded by cloning a PID (``learning.demonstrations``), and the clone
starts a little behind its demonstrator (README, "Ablation"). Issue #6 asks TQC-HP to
beat the tuned PID in RMSE z and θ, so its demonstrator should be better than the tuned
PID there. The tuned gains (``config/pid_tuned.yaml``, ``make tune-pid``) minimise
RMSE_x + RMSE_y + RMSE_z + RMSE_θ + 0.02 t_s; this variant keeps them and stiffens the
attitude and heave loops of the cascade (``controller_node.pid``):

- angular outer loop: kp × 1.5 and the commanded-rate limit ν_max × 1.5;
- angular inner loop: kp and kd × 2;
- heave (z) inner loop: kp and kd × 2.

It is a demonstrator, not the baseline: Table II's PID stays the tuned one. Prints both
on the 729 grid (in-process, the paper's metrics) and writes the gains file.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

from auvstack.vehicle import load_vehicle
from controller_node.pid import TUNED_GAINS, PIDGains, load_gains, save_gains
from learning import CONFIG_DIR

OUT = CONFIG_DIR / "pid_demo_hp.yaml"
ANGULAR = slice(3, 6)
HEAVE = 2
OUTER_ANGULAR_KP = 1.5
OUTER_ANGULAR_RATE_LIMIT = 1.5
INNER_ANGULAR_KP_KD = 2.0
INNER_HEAVE_KP_KD = 2.0


def stiff_gains(tuned: PIDGains) -> PIDGains:
    """The tuned gains with the multipliers of the module docstring."""
    def scaled(v: np.ndarray, factors: list) -> np.ndarray:
        v = v.copy()
        for index, factor in factors:
            v[index] *= factor
        return v

    outer = dataclasses.replace(
        tuned.outer, kp=scaled(tuned.outer.kp, [(ANGULAR, OUTER_ANGULAR_KP)]),
        output_limit=scaled(tuned.outer.output_limit, [(ANGULAR, OUTER_ANGULAR_RATE_LIMIT)]))
    inner_factors = [(ANGULAR, INNER_ANGULAR_KP_KD), (HEAVE, INNER_HEAVE_KP_KD)]
    inner = dataclasses.replace(tuned.inner, kp=scaled(tuned.inner.kp, inner_factors),
                                kd=scaled(tuned.inner.kd, inner_factors))
    return PIDGains(outer=outer, inner=inner)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", default=str(OUT))
    args = p.parse_args(argv)
    from pid_speed_limit import metric_cells  # the same table cells as its ν_max table

    from controller_node.controllers import PIDController
    from evaluation.rollout import evaluate, paper_grid, rollout
    from power_monitor.model import PowerModel

    save_gains(stiff_gains(load_gains(TUNED_GAINS)), args.out, tuning={
        "derived_from": "controller_node/config/pid_mola.yaml",
        "by": "python learning/pid_demonstrator.py (angular outer kp x1.5, angular outer "
              "output_limit x1.5, angular and heave inner kp, kd x2)",
        "use": "demonstrator of TQC-HP (config/train_tqc_hp.yaml), not the baseline"})
    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    print("| PID | settled | RMSE x | RMSE y | RMSE z | RMSE θ | t_s (s) | power (W) |")
    print("|---|---|---|---|---|---|---|---|")
    for label, path in (("tuned", TUNED_GAINS), ("attitude-stiff", Path(args.out))):
        s = evaluate(rollout(PIDController(vehicle, path), paper_grid(), vehicle),
                     power).summary()
        print(f"| {label} | {s['settled']}/729 | {metric_cells(s)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
