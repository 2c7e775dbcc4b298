"""A training run's learning curve on the 729 grid: every snapshot against the tuned PID.

    python -m learning.curve RUN_DIR [--starts grid|validation] [--out FILE.md]

``learning.train`` writes ``RUN_DIR/snapshots/policy_<env steps>.safetensors`` at
each checkpoint (and ``RUN_DIR/policy.safetensors`` at the end). Each one flies the
729 starts in-process (as ``make eval``); the table gives its env steps, wall time,
Table II metrics and whether it beats the PID in RMSE z, RMSE θ and settling time (the
TQC-HP target) — the first row that does is the run's wall time to beat it.
"return HP / EA" is the mean episode return of the paper's reward (eq. 5, Table I
weights, × 0.1 as in training) on the grid, for the PID too: what TQC maximises.
``--starts validation`` flies ``rollout.validation_grid`` instead (the grid's starts,
each moved a little): choosing a snapshot there leaves the grid as an untouched test.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from auvstack.vehicle import load_vehicle
from controller_node import task
from controller_node.controllers import PolicyController, load_controller
from controller_node.policy_export import MLPPolicy
from evaluation.rollout import (
    evaluate,
    paper_grid,
    paper_return,
    rollout,
    scaled_to,
    validation_grid,
)
from learning.snapshots import run_snapshots
from power_monitor.model import PowerModel

STARTS = {"grid": paper_grid, "validation": validation_grid}


def grid_summary(controller, vehicle, power: PowerModel, starts: np.ndarray | None = None
                 ) -> dict:
    """Means over the episodes from ``starts`` (default: the 729 grid;
    ``EpisodeMetrics.summary``: t_s over the settled ones), the episode and settled
    counts and the paper's return under both weightings."""
    starts = paper_grid() if starts is None else starts
    traj = rollout(controller, starts, vehicle)
    summary = evaluate(traj, power).summary()
    out = {k: v[0] for k, v in summary.items() if isinstance(v, tuple)}
    out["settled"], out["episodes"] = summary["settled"], len(starts)
    out["return_hp"] = float(paper_return(traj, task.TQC_HP).mean())
    out["return_ea"] = float(paper_return(traj, task.TQC_EA).mean())
    return out


def beats_pid(s: dict, pid: dict) -> bool:
    """TQC-HP's target: lower RMSE z, RMSE θ and t_s than the PID, and every episode
    settled (a mean t_s over fewer settled episodes would flatter it)."""
    return (s["rmse_z"] < pid["rmse_z"] and s["rmse_theta"] < pid["rmse_theta"]
            and s["settled"] == s["episodes"] and s["settling_time_s"] < pid["settling_time_s"])


def snapshots(run: Path) -> list[Path]:
    """The run's snapshots in env-step order, then its final policy if it has one."""
    final = run / "policy.safetensors"
    return list(run_snapshots(run).values()) + ([final] if final.exists() else [])


def run_vehicle(run: Path) -> str:
    """The vehicle a run trains for: its meta.json's config, else its first snapshot's
    record, else MOLA."""
    meta = run / "meta.json"
    if meta.exists():
        return json.loads(meta.read_text()).get("config", {}).get("env", {}).get(
            "vehicle", "mola")
    return "mola"


def table(run: Path, starts: str = "grid", vehicle_name: str | None = None) -> str:
    """Every snapshot of ``run`` against the vehicle's tuned PID on the vehicle's starts
    (``evaluation.rollout.scaled_to``)."""
    vehicle = load_vehicle(vehicle_name or run_vehicle(run))
    start_rows = scaled_to(vehicle, STARTS[starts]())
    power = PowerModel(vehicle.supply_voltage)
    paths = snapshots(run)
    if not paths:
        raise ConfigError("no snapshots/policy_*.safetensors or policy.safetensors "
                          "(train with learning.train)", source=str(run))
    pid = grid_summary(load_controller("pid", vehicle), vehicle, power, start_rows)
    rows = ["| policy | env steps | wall (min) | RMSE x | RMSE y | RMSE z | RMSE θ | t_s (s) "
            "| settled | power (W) | return HP / EA | beats PID (z, θ, t_s) |", "|" + "---|" * 12]

    def row(label, steps, wall, s, mark):
        return (f"| {label} | {steps} | {wall} | {s['rmse_x']:.2f} | {s['rmse_y']:.2f} | "
                f"{s['rmse_z']:.3f} | {s['rmse_theta']:.3f} | {s['settling_time_s']:.2f} | "
                f"{s['settled']}/{s['episodes']} | {s['mean_power_w']:.0f} | "
                f"{s['return_hp']:.0f} / {s['return_ea']:.0f} | {mark} |")

    rows.append(row("tuned PID", "–", "–", pid, "–"))
    for path in paths:
        policy = MLPPolicy.load(path)
        meta = policy.metadata or {}
        if path.name == "policy.safetensors" and (run / "meta.json").exists():
            meta = json.loads((run / "meta.json").read_text())
        s = grid_summary(PolicyController(policy, path.stem, vehicle), vehicle, power, start_rows)
        wall = meta.get("wall_time_s")
        rows.append(row(path.stem, meta.get("env_steps", "?"),
                        f"{wall / 60:.1f}" if wall is not None else "?", s,
                        "yes" if beats_pid(s, pid) else "no"))
    return "\n".join(rows) + "\n"


def main(argv=None) -> int:
    parser = OneLineArgumentParser(prog="learning.curve", description=__doc__)
    parser.add_argument("run", help="a learning.train output folder")
    parser.add_argument("--starts", choices=sorted(STARTS), default="grid",
                        help="the 729 grid (default) or its moved copy, rollout.validation_grid")
    parser.add_argument("--vehicle", default=None,
                        help="the run's vehicle (default: its meta.json's, else mola)")
    parser.add_argument("--out", default=None, help="also write the table to this file")
    args = parser.parse_args(argv)

    def body():
        run = Path(args.run)
        if not run.is_dir():
            raise ConfigError("not a folder", source=str(run))
        where = "the 729 grid" if args.starts == "grid" else "the validation starts"
        flag = "" if args.starts == "grid" else " --starts validation"
        text = (f"# {run.name} on {where}\n\n"
                f"Command: `python -m learning.curve {run}{flag}`\n\n")
        text += table(run, args.starts, args.vehicle)
        print(text, end="")
        if args.out:
            Path(args.out).write_text(text)

    return run_main("learning.curve", body)


if __name__ == "__main__":
    sys.exit(main())
