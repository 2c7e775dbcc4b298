"""Which grid episodes settle late, and why: a controller's hold at the goal (in-process).

    python evaluation/analysis/late_settling.py [CONTROLLER ...]      (default: pid tqc-hp)

CONTROLLER is anything ``python -m evaluation --controllers`` takes: pid, tqc-hp,
tqc-ea, a PID gains .yaml or a weights-only policy .safetensors.

t_s is the first time after which ‖e_p‖ ≤ 0.25 m and θ ≤ 0.15 rad hold to the end of the
40 s episode (``auvstack.metrics``), so a controller that reaches the goal fast but does
not hold it still gets a late t_s, or none. For each controller this prints

1. how many of the 729 episodes settle after ``LATE_S`` or never, and over all episodes
   the 99th percentile and the largest of each episode's peak ‖e_p‖ and θ in the last
   ``HOLD_WINDOW_S`` (the hold), and the mean depth error e_z over the hold (NED: < 0
   is above the goal; a policy has no integrator to take out a steady offset);
2. the worst of those late episodes: start, t_s, the last time an error was outside its
   band, the hold's peak errors and the errors at 40 s. A hold whose peak θ leaves
   0.15 rad long after the transient, with a small position error, is an attitude
   oscillation about the goal, not a slow approach.
"""

from __future__ import annotations

import sys

import numpy as np

from auvstack import CONTROL_PERIOD_S, metrics
from auvstack.vehicle import load_vehicle
from controller_node.controllers import load_controller
from evaluation.rollout import evaluate, paper_grid, rollout

LATE_S = 12.0  # twice the PID's mean t_s
HOLD_WINDOW_S = 20.0  # the second half of the episode
SHOWN = 8


def hold_report(traj) -> dict:
    """The late episodes of ``traj`` (indices, worst first) and its hold's peak errors."""
    t_s = evaluate(traj).settling_time_s
    e_p = np.linalg.norm(np.asarray(traj.pos_err), axis=-1)  # (K+1, N)
    theta = np.linalg.norm(np.asarray(traj.att_err), axis=-1)
    hold = slice(-round(HOLD_WINDOW_S / CONTROL_PERIOD_S), None)
    peak_e_p, peak_theta = e_p[hold].max(axis=0), theta[hold].max(axis=0)
    last_out = metrics.last_outside_index(e_p, theta)
    late = np.flatnonzero(~np.isfinite(t_s) | (t_s > LATE_S))
    late = late[np.argsort(-last_out[late], kind="stable")]
    hold_e_z = np.asarray(traj.pos_err)[hold, :, 2].mean(axis=0)
    return {"t_s": t_s, "late": late, "peak_e_p": peak_e_p, "peak_theta": peak_theta,
            "hold_e_z": hold_e_z,
            "last_out_s": last_out * CONTROL_PERIOD_S, "end_e_p": e_p[-1],
            "end_theta": theta[-1]}


def main(names: list[str]) -> int:
    vehicle = load_vehicle("mola")
    grid = paper_grid()
    reports = {name: hold_report(rollout(load_controller(name, vehicle), grid, vehicle))
               for name in names}
    print(f"| controller | settled after {LATE_S:g} s or never | hold (last {HOLD_WINDOW_S:g} s): "
          "peak ‖e_p‖ p99 / max (m) | peak θ p99 / max (rad) | mean e_z (m) |")
    print("|---|---|---|---|---|")
    for name, r in reports.items():
        print(f"| {name} | {len(r['late'])}/{len(grid)} | "
              f"{np.percentile(r['peak_e_p'], 99):.3f} / {r['peak_e_p'].max():.3f} | "
              f"{np.percentile(r['peak_theta'], 99):.3f} / {r['peak_theta'].max():.3f} | "
              f"{r['hold_e_z'].mean():+.4f} |")
    for name, r in reports.items():
        if not len(r["late"]):
            continue
        print(f"\n{name}: the {min(SHOWN, len(r['late']))} latest of its late episodes\n")
        print("| start x, y, z (m), roll, pitch, yaw (rad) | t_s (s) | last outside a band (s) "
              "| hold peak ‖e_p‖ (m) / θ (rad) | at 40 s ‖e_p‖ (m) / θ (rad) |")
        print("|---|---|---|---|---|")
        for i in r["late"][:SHOWN]:
            ts = "never" if not np.isfinite(r["t_s"][i]) else f"{r['t_s'][i]:.1f}"
            print(f"| {', '.join(f'{v:.2f}' for v in grid[i])} | {ts} | "
                  f"{r['last_out_s'][i]:.1f} | {r['peak_e_p'][i]:.3f} / "
                  f"{r['peak_theta'][i]:.3f} | {r['end_e_p'][i]:.3f} / {r['end_theta'][i]:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["pid", "tqc-hp"]))
