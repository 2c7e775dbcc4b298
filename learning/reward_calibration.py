"""What each term of eq. 5 adds up to over a residual recipe's base PID, in both forms.

    python -m learning.reward_calibration RECIPE.yaml [--episodes 128] [--seed 7]
                                          [--paper-alpha=A1,...,A6] [--set KEY=VALUE ...]

Flies the recipe's training environment (its start distribution, episode length, model,
latency and residual base, ``learning.env.AUVBatch``) with the policy's output held at 0,
so the base PID alone flies, for ``--episodes`` episodes, and prints for each term of eq. 5
the mean over episodes of its sum over the episode before its weight (``S``): in the
paper form |e_x|, |e_y|, |e_z|, ‖e_θ‖, Σ|Δa|, Σ|a|; in the metric form e_x², e_y², e_z²,
‖e_θ‖², Σ|Δa|, Σ P_i / P_full (``controller_node.task.reward_terms``).

From the paper-form weights α (``--paper-alpha``, else the recipe's own if its form is
paper, else Table I's weights of its ``env.reward``) it prints the metric-form weights
that make each term add up to what it does in the paper form over these flights,
α_metric,i = α_i · S_paper,i / S_metric,i: eq. 5 in Table II's units with the paper's
balance between the terms (docs/training.md, "Towards the front"). About 1-1.5 min for
128 episodes on one core.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from controller_node import task

DEFAULT_EPISODES = 128
DEFAULT_SEED = 7


def term_sums(env_config, episodes: int, seed: int) -> np.ndarray:
    """(6,) the mean over ``episodes`` of each eq. 5 term's episode sum (α and scale not
    applied) with the policy's output held at 0: the residual's base PID alone."""
    from learning.env import AUVBatch

    batch = AUVBatch(episodes, env_config, seed=seed)
    batch.reset_indices(np.arange(episodes))
    zero = np.zeros((episodes, env_config.action_dim))
    total = np.zeros((episodes, len(task.REWARD_TERM_NAMES)))
    for _ in range(env_config.episode_steps):
        batch.step(zero)
        total += batch.reward_terms
    return total.mean(axis=0)


def matching_metric_alpha(paper_alpha, paper_sums: np.ndarray,
                          metric_sums: np.ndarray) -> np.ndarray:
    """α_metric,i = α_i · S_paper,i / S_metric,i: each metric-form term adds up to its
    paper-form term's total. A term whose metric sum is 0 keeps weight 0."""
    alpha = np.asarray(paper_alpha, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(metric_sums > 0, alpha * paper_sums / metric_sums, 0.0)
    return out


def parse_alpha(text: str) -> tuple[float, ...]:
    """``--paper-alpha``: six numbers <= 0, comma-separated."""
    try:
        return task.RewardWeights(tuple(float(v) for v in text.split(","))).alpha
    except ValueError:
        raise ConfigError(f"--paper-alpha '{text}': give six numbers <= 0, comma-separated "
                          f"(α1..α6 of eq. 5), e.g. -4,-4,-3,-1.7,-0.8,-0.3") from None


def calibrate(recipe: str, episodes: int, seed: int, paper_alpha: tuple | None,
              overrides: list[str]) -> int:
    """Print the table of the module docstring for ``recipe``."""
    from learning.env import EnvConfig
    from learning.train import load_config

    if episodes < 1:
        raise ConfigError(f"--episodes {episodes}: must be at least 1")
    env = load_config(recipe, overrides)["env"]
    if env.get("residual") is None:
        raise ConfigError(f"{recipe}: env.residual missing: the calibration flies a "
                          f"residual recipe's base PID (the policy's output held at 0)")
    if paper_alpha is None:
        paper_alpha = (EnvConfig(**env).weights.alpha if env.get("reward_form", "paper")
                       == "paper" else task.REWARDS[env.get("reward", "tqc-hp")].alpha)
    start = time.perf_counter()
    sums = {form: term_sums(EnvConfig(**{**env, "reward_form": form}), episodes, seed)
            for form in task.REWARD_FORMS}
    metric_alpha = matching_metric_alpha(paper_alpha, sums["paper"], sums["metric"])
    print(f"{recipe}: the base PID alone over {episodes} episodes (seed {seed}), "
          f"{time.perf_counter() - start:.0f} s\n")
    print("| term | S paper form | S metric form | α paper | α·S | α metric matching |")
    print("|---|---|---|---|---|---|")
    for i, name in enumerate(task.REWARD_TERM_NAMES):
        print(f"| {name.replace('|', chr(92) + '|')} | {sums['paper'][i]:.4g} | "
              f"{sums['metric'][i]:.4g} | {paper_alpha[i]:g} | "
              f"{paper_alpha[i] * sums['paper'][i]:.4g} | {metric_alpha[i]:.3g} |")
    print(f"\nenv.reward_form: metric with env.reward_weights: "
          f"[{', '.join(f'{a:.3g}' for a in metric_alpha)}]")
    return 0


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="python -m learning.reward_calibration",
                              description=__doc__)
    p.add_argument("recipe", help="a training config with env.residual")
    p.add_argument("--episodes", type=int, default=DEFAULT_EPISODES,
                   help=f"episodes flown side by side (default {DEFAULT_EPISODES})")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED,
                   help=f"the starts' and model draws' seed (default {DEFAULT_SEED})")
    p.add_argument("--paper-alpha", default=None,
                   help="α1..α6 of the paper form, comma-separated after '=' "
                        "(--paper-alpha=-4,-4,-3,-1.7,-0.8,-0.3; default: the recipe's if "
                        "its form is paper, else Table I's of its env.reward)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config key, as learning.train's --set")
    args = p.parse_args(argv)

    def body():
        alpha = None if args.paper_alpha is None else parse_alpha(args.paper_alpha)
        return calibrate(args.recipe, args.episodes, args.seed, alpha, args.set)

    return run_main("reward_calibration", body)


if __name__ == "__main__":
    sys.exit(main())
