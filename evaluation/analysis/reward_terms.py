"""Where each controller's return comes from: eq. 5's terms on the 729 grid (in-process).

    python evaluation/analysis/reward_terms.py [CONTROLLER ...] [--reward tqc-hp|tqc-ea]
                                                    (default: pid tqc-hp, --reward tqc-hp)

For each controller the mean episode return of the paper's reward (eqs. 5a-5e, Table I
weights, × 0.1 as in training: ``evaluation.rollout.paper_return``) split into its
terms α1|e_x|, α2|e_y|, α3|e_z|, α4 θ, α5 Σ|ΔT|, α6 Σ|T|, over the whole 40 s and over
the hold phase after 7 s (every controller here has settled by then on average). The
terms are ``evaluation.rollout.step_reward_terms``, each times its weight, so they add
up to the return TQC maximises. A second table: how fast each one gets there (mean θ
and |e_z| over the grid at 1, 2, 4 and 7 s) and the attitude trim it holds at 40 s (mean
|θ_x|, |θ_y|, |θ_z| of e_θ, eq. 3). A third: the 27 grid starts that are already level
(roll = pitch = yaw = 0), where all θ error is tilt the controller makes while it
translates: its peak θ and the mean ‖e_p‖ at 2, 4 and 6 s.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from auvstack.vehicle import load_vehicle
from controller_node import task
from controller_node.controllers import load_controller
from evaluation.rollout import paper_grid, paper_return, rollout, step_reward_terms

TERMS = ("x", "y", "z", "θ", "Σ|ΔT|", "Σ|T|")
HOLD_FROM_STEP = 140  # 7 s of 50 ms steps
PROFILE_STEPS = (20, 40, 80, 140)  # 1, 2, 4, 7 s
TRANSLATION_STEPS = (40, 80, 120)  # 2, 4, 6 s


def term_returns(traj, weights: task.RewardWeights, scale: float = 0.1,
                 first_step: int = 0) -> np.ndarray:
    """(6,) mean over episodes of each term's return from ``first_step`` on."""
    terms = step_reward_terms(traj)[first_step:].sum(axis=0).mean(axis=0)
    return scale * np.asarray(weights.alpha) * terms


def row(cells) -> str:
    """One Markdown table row; a | inside a cell (Σ|ΔT|) is escaped."""
    return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"


def profile(traj) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean θ and |e_z| at ``PROFILE_STEPS``; mean |e_θ| components at the last step."""
    theta = np.linalg.norm(traj.att_err, axis=-1)
    steps = list(PROFILE_STEPS)
    return (theta[steps].mean(axis=1), np.abs(traj.pos_err[steps, :, 2]).mean(axis=1),
            np.abs(traj.att_err[-1]).mean(axis=0))


def level_translation(traj, starts: np.ndarray) -> tuple[float, float, np.ndarray]:
    """Over the starts with zero roll, pitch and yaw: the mean per-episode peak θ, the
    mean per-episode RMS θ, and the mean ‖e_p‖ at ``TRANSLATION_STEPS``."""
    level = np.flatnonzero(np.all(starts[:, 3:] == 0.0, axis=1))
    if level.size == 0:
        raise ValueError("no start with zero roll, pitch and yaw")
    theta = np.linalg.norm(traj.att_err[:, level], axis=-1)
    distance = np.linalg.norm(traj.pos_err[list(TRANSLATION_STEPS)][:, level], axis=-1)
    return (float(theta.max(axis=0).mean()), float(np.sqrt((theta ** 2).mean(axis=0)).mean()),
            distance.mean(axis=1))


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("controllers", nargs="*", default=["pid", "tqc-hp"],
                        help="pid, tqc-hp, tqc-ea or policy / gains paths (default pid tqc-hp)")
    parser.add_argument("--reward", choices=sorted(task.REWARDS), default="tqc-hp",
                        help="the reward weights (Table I) to score with")
    args = parser.parse_args(argv)
    weights = task.REWARDS[args.reward]
    vehicle = load_vehicle("mola")
    print(row(["controller", "phase", *TERMS, f"return ({args.reward})"]))
    print("|---" * (len(TERMS) + 3) + "|")
    profiles, translations = [], []
    starts = paper_grid()
    for name in args.controllers:
        traj = rollout(load_controller(name, vehicle), starts, vehicle)
        profiles.append((name, profile(traj)))
        translations.append((name, level_translation(traj, starts)))
        total = float(paper_return(traj, weights).mean())
        for phase, first in (("0-40 s", 0), ("7-40 s", HOLD_FROM_STEP)):
            terms = term_returns(traj, weights, first_step=first)
            ret = total if first == 0 else terms.sum()
            print(row([name, phase, *(f"{t:.1f}" for t in terms), f"{ret:.1f}"]))
    times = ", ".join(f"{k * 0.05:g}" for k in PROFILE_STEPS)
    print()
    print(row(["controller", f"mean θ (rad) at {times} s", f"mean |e_z| (m) at {times} s",
               "trim at 40 s: mean |θ_x|, |θ_y|, |θ_z| (rad)"]))
    print("|---|---|---|---|")
    for name, (theta, ez, trim) in profiles:
        print(row([name, " / ".join(f"{v:.2f}" for v in theta),
                   " / ".join(f"{v:.2f}" for v in ez), ", ".join(f"{v:.4f}" for v in trim)]))
    times = ", ".join(f"{k * 0.05:g}" for k in TRANSLATION_STEPS)
    print()
    print(row(["controller (27 level starts)", "peak θ (rad)", "RMS θ (rad)",
               f"mean ‖e_p‖ (m) at {times} s"]))
    print("|---|---|---|---|")
    for name, (peak, rms, distance) in translations:
        print(row([name, f"{peak:.3f}", f"{rms:.3f}", " / ".join(f"{v:.2f}" for v in distance)]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
