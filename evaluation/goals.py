"""``make eval-goals``: the goal protocol, beside the paper's 729 grid.

    python -m evaluation.goals [--controllers pid,tqc-hp,tqc-ea] [--seed 7] [--out DIR]

1458 (start, goal) pairs from a fixed seed. Goals are level, anywhere in the box
x, y ∈ [-5, 5] m, z ∈ [3, 8] m, with headings uniform in [-π, π). Two halves:

- ``grid``: the 729 grid's offsets and attitudes (the offset from the paper's goal
  (0, 0, 4 m) and the start attitude), expressed in each goal's frame:
  p₀ = p_d + R_d (p_grid − (0, 0, 4)), q₀ = q_d ⊗ q_grid. With no current the dynamics
  are symmetric in yaw, so each pair is its grid episode rotated and moved; its metrics,
  with x and y taken in the goal's frame, must equal the grid's.
- ``random``: 729 starts ±5 m horizontally and ±2 m in depth from their goal, each
  Euler angle (roll, pitch, yaw, NED) uniform in [-π/2, π/2].

For a vehicle other than MOLA (``--vehicle``) both halves take its grid's scale
(``evaluation.rollout.grid_scale``): the grid half starts from its scaled grid, the
random half within the scaled offsets. The goals' box is the same.

Every controller flies every pair for 40 s on the batched core (noise off, ground
truth), as ``make eval`` does. Writes ``goals_table.md`` (a Table II-style table per
half, and each half against the 729 grid) and ``goals_episodes.csv``.
"""

from __future__ import annotations

import csv
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from auvstack import DEFAULT_GOAL_POSITION, metrics
from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.rotations import euler_to_quat, quat_multiply, quat_to_rotmat
from auvstack.vehicle import load_vehicle
from controller_node import task
from controller_node.controllers import load_controller
from evaluation.rollout import (
    Trajectories,
    evaluate,
    grid_scale,
    rollout,
    rollout_poses,
    vehicle_grid,
    vehicle_subdir,
)
from power_monitor.model import PowerModel

GOALS_SEED = 7
GOAL_BOX_XY_M = 5.0  # goals within ±5 m of the origin horizontally: a 10 × 10 m box
GOAL_DEPTH_M = (3.0, 8.0)
RANDOM_OFFSET_M = np.array([5.0, 5.0, 2.0])  # random starts: ±5 m, ±5 m, ±2 m from the goal
COMPARED = ("rmse_position", "rmse_z", "rmse_theta", "settling_time_s", "mean_power_w")
#: the grid half must match the 729 grid within this, relative, on every COMPARED metric
SYMMETRY_TOLERANCE = 0.03


@dataclass(frozen=True)
class GoalPairs:
    """N (start, goal) pairs: starts at rest."""

    start_position: np.ndarray  # (N, 3) NED, m
    start_quaternion: np.ndarray  # (N, 4)
    goal_position: np.ndarray  # (N, 3)
    goal_quaternion: np.ndarray  # (N, 4), level
    half: np.ndarray  # (N,) "grid" or "random"

    def __len__(self) -> int:
        return len(self.half)

    def select(self, idx) -> GoalPairs:
        return GoalPairs(self.start_position[idx], self.start_quaternion[idx],
                         self.goal_position[idx], self.goal_quaternion[idx], self.half[idx])


def goal_pairs(seed: int = GOALS_SEED, vehicle=None) -> GoalPairs:
    """The protocol's 1458 pairs (module docstring): the grid half first, in grid order;
    scaled to ``vehicle`` (default MOLA's, the paper's)."""
    rng = np.random.default_rng(seed)
    grid = vehicle_grid(vehicle)
    scale = grid_scale(vehicle)
    n = len(grid)

    def goals():
        xy = rng.uniform(-GOAL_BOX_XY_M, GOAL_BOX_XY_M, (n, 2))
        z = rng.uniform(*GOAL_DEPTH_M, n)
        yaw = rng.uniform(-np.pi, np.pi, n)
        return np.column_stack([xy, z]), euler_to_quat(0.0 * yaw, 0.0 * yaw, yaw)

    g_pos, g_quat = goals()
    R_d = quat_to_rotmat(g_quat)
    offset = grid[:, :3] - np.asarray(DEFAULT_GOAL_POSITION)
    grid_pos = g_pos + np.einsum("nij,nj->ni", R_d, offset)
    grid_quat = quat_multiply(g_quat, euler_to_quat(grid[:, 3], grid[:, 4], grid[:, 5]))

    r_pos, r_quat = goals()
    rand_pos = r_pos + rng.uniform(-1.0, 1.0, (n, 3)) * RANDOM_OFFSET_M * scale
    rpy = rng.uniform(-np.pi / 2, np.pi / 2, (n, 3))
    rand_quat = euler_to_quat(rpy[:, 0], rpy[:, 1], rpy[:, 2])
    return GoalPairs(
        start_position=np.concatenate([grid_pos, rand_pos]),
        start_quaternion=np.concatenate([grid_quat, rand_quat]),
        goal_position=np.concatenate([g_pos, r_pos]),
        goal_quaternion=np.concatenate([g_quat, r_quat]),
        half=np.array(["grid"] * n + ["random"] * n),
    )


def fly(controller, pairs: GoalPairs, vehicle, steps: int | None = None) -> Trajectories:
    kw = {} if steps is None else {"steps": steps}
    return rollout_poses(controller, pairs.start_position, pairs.start_quaternion, vehicle,
                         goal=pairs.goal_position, goal_quaternion=pairs.goal_quaternion, **kw)


def goal_frame_metrics(traj: Trajectories, pairs: GoalPairs,
                       power: PowerModel) -> metrics.EpisodeMetrics:
    """Table II metrics with the position error in each goal's frame (x forward of the
    goal, y to its right, z down), so that a pair compares with its grid episode."""
    e_goal = task.in_goal_frame(traj.pos_err, pairs.goal_quaternion)
    frame = Trajectories(position=traj.position, quaternion=traj.quaternion, pos_err=e_goal,
                         att_err=traj.att_err, pwm=traj.pwm)
    return evaluate(frame, power)


def summary_of(m: metrics.EpisodeMetrics, idx) -> dict:
    sub = metrics.EpisodeMetrics(**{f: getattr(m, f)[idx] for f in m.FIELDS})
    return sub.summary()


ROWS = [("rmse_x", "x RMSE, goal frame (m)"), ("rmse_y", "y RMSE, goal frame (m)"),
        ("rmse_z", "z RMSE (m)"), ("rmse_position", "‖e_p‖ RMSE (m)"),
        ("rmse_theta", "θ RMSE (rad)"), ("settling_time_s", "t_s (s), settled"),
        ("mean_power_w", "average power (W)")]


def table(results: dict, grid: dict, pairs: GoalPairs) -> str:
    """Per controller: the grid half, the random half, all pairs and the 729 grid."""
    names = list(results)
    halves = [("grid", pairs.half == "grid"), ("random", pairs.half == "random"),
              ("all", np.ones(len(pairs), bool))]
    head = ["metric"] + [f"{n} {h}" for n in names for h in ("grid half", "random half", "all")]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    summaries = {n: [summary_of(results[n], idx) for _, idx in halves] for n in names}
    for key, label in ROWS:
        cells = [f"{s[key][0]:.3f} ± {s[key][1]:.3f}" for n in names for s in summaries[n]]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    cells = [f"{s['settled']}/{s['episodes']}" for n in names for s in summaries[n]]
    lines.append("| settled | " + " | ".join(cells) + " |")
    out = ("\n".join(lines) + "\n\nGrid half against the 729 grid (relative difference of "
           "the means):\n\n")
    head = ["controller", *COMPARED, "within 3 %"]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    for n in names:
        g = summaries[n][0]
        rel = [relative_difference(g[k][0], grid[n][k][0]) for k in COMPARED]
        ok = all(abs(r) <= SYMMETRY_TOLERANCE for r in rel)
        lines.append(f"| {n} | " + " | ".join(f"{100 * r:+.2f} %" for r in rel)
                     + f" | {'yes' if ok else 'no'} |")
    return out + "\n".join(lines) + "\n"


def relative_difference(a: float, b: float) -> float:
    return (a - b) / b if b else float("inf")


def write_csv(results: dict, pairs: GoalPairs, path: Path) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        fields = list(metrics.EpisodeMetrics.FIELDS)
        w.writerow(["controller", "pair", "half", "x0", "y0", "z0", "qx0", "qy0", "qz0", "qw0",
                    "goal_x", "goal_y", "goal_z", "goal_yaw", *fields])
        yaw = 2 * np.arctan2(pairs.goal_quaternion[:, 2], pairs.goal_quaternion[:, 3])
        for name, m in results.items():
            for i, row in enumerate(m.rows()):
                w.writerow([name, i, pairs.half[i],
                            *[f"{v:.6g}" for v in pairs.start_position[i]],
                            *[f"{v:.6g}" for v in pairs.start_quaternion[i]],
                            *[f"{v:.6g}" for v in pairs.goal_position[i]], f"{yaw[i]:.6g}",
                            *[f"{row[k]:.9g}" for k in fields]])


def main(argv=None) -> int:
    from evaluation.__main__ import DEFAULT_CONTROLLERS, LABELS, RUNS_EVAL

    p = OneLineArgumentParser(prog="evaluation.goals", description=__doc__)
    p.add_argument("--controllers", default=DEFAULT_CONTROLLERS,
                   help="comma-separated: pid, tqc-hp, tqc-ea or policy/gains paths")
    p.add_argument("--seed", type=int, default=GOALS_SEED, help="the pairs' seed (default 7)")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--out", default=None,
                   help=f"output folder (default {RUNS_EVAL}, or {RUNS_EVAL}/<vehicle>)")
    args = p.parse_args(argv)

    def body():
        names = [n.strip() for n in args.controllers.split(",") if n.strip()]
        vehicle = load_vehicle(args.vehicle)
        sub = vehicle_subdir(vehicle)
        out = Path(args.out or RUNS_EVAL / sub)
        out.mkdir(parents=True, exist_ok=True)
        power = PowerModel(vehicle.supply_voltage)
        pairs = goal_pairs(args.seed, vehicle)
        results, grid_summary, walls = {}, {}, []
        for name in names:
            label = LABELS.get(name, name)
            t0 = time.perf_counter()
            results[label] = goal_frame_metrics(
                fly(load_controller(name, vehicle), pairs, vehicle), pairs, power)
            walls.append(f"{label} {time.perf_counter() - t0:.1f} s")
            grid_summary[label] = evaluate(rollout(
                load_controller(name, vehicle), vehicle_grid(vehicle), vehicle), power).summary()
        text = table(results, grid_summary, pairs)
        on = f", {vehicle.name}, offsets scaled to it" if sub else ""
        command = "make eval-goals" + (f" VEHICLE={args.vehicle}" if sub else "")
        if args.controllers != DEFAULT_CONTROLLERS:  # the command that wrote this table
            command += f" ARGS=--controllers={args.controllers}"
        header = (f"# The goal protocol (1458 pairs, level goals at any heading{on})\n\n"
                  f"Command: `{command}` (python -m evaluation.goals --seed {args.seed})."
                  " Goals in x, y ∈ [-5, 5] m, z ∈ [3, 8] m, heading uniform; settling as in "
                  "Table II.\n\n")
        (out / "goals_table.md").write_text(header + text + f"\nWall time: {', '.join(walls)}.\n")
        write_csv(results, pairs, out / "goals_episodes.csv")
        print(text)
        print(f"goal protocol, {len(pairs)} pairs: {', '.join(walls)}; wrote "
              f"{out / 'goals_table.md'} and {out / 'goals_episodes.csv'}")
        return 0

    return run_main("evaluation.goals", body)


if __name__ == "__main__":
    sys.exit(main())
