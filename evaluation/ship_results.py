"""``make ship-results``: copy an evaluation's tables and figures into ``results/``.

    python -m evaluation.ship_results [--vehicle NAME] [--from runs/eval] [--to results]
                                      [--mission RUN ...]

Evaluations write into the git-ignored ``runs/eval/``; the repository's ``results/``
changes only through this command, so that ``git status`` stays clean after every
``make`` target and a shipped table is always one a person chose to ship. ``--mission``
also ships a mission run's ``path.png`` and ``legs.csv`` as
``results/missions/<run folder name without its time>.{png,csv}``. ``--vehicle`` other
than MOLA ships ``runs/eval/<vehicle>/`` into ``results/<vehicle>/`` (where ``make eval
VEHICLE=...`` writes).
"""

from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

from auvstack import REPO_ROOT, RUNS_DIR
from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError

SHIPPED = ("table2.md", "episodes.csv", "summary.json", "energy_polynomial_vs_table.md",
           "robustness.md", "goals_table.md", "goals_episodes.csv", "eval_lcm.json",
           "front.md", "front.png", "front_min_power.md", "front_min_power.png",
           "fig3_episode.png", "fig4_trajectory3d.png",
           "fig5_power.png", "training_curves.png")
RESULTS = REPO_ROOT / "results"


def ship(source: Path, target: Path) -> list[Path]:
    if not source.is_dir():
        raise ConfigError("no evaluation output here: run `make eval` first", source=str(source))
    target.mkdir(parents=True, exist_ok=True)
    copied = []
    for name in SHIPPED:
        if (source / name).is_file():
            shutil.copy2(source / name, target / name)
            copied.append(target / name)
    return copied


def ship_mission(run: Path, target: Path) -> list[Path]:
    if not (run / "legs.csv").is_file():
        raise ConfigError("not a mission run folder (no legs.csv)", source=str(run))
    stem = re.sub(r"-\d{8}-\d{6}$", "", run.name)
    out = target / "missions"
    out.mkdir(parents=True, exist_ok=True)
    copied = []
    for src, suffix in (("path.png", ".png"), ("legs.csv", ".csv")):
        if (run / src).is_file():
            shutil.copy2(run / src, out / f"{stem}{suffix}")
            copied.append(out / f"{stem}{suffix}")
    return copied


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="ship-results", description=__doc__)
    p.add_argument("--vehicle", default="mola",
                   help="mola (default) or another vehicle's evaluation and results folder")
    p.add_argument("--from", dest="source", default=None,
                   help=f"evaluation output (default {RUNS_DIR / 'eval'}[/<vehicle>])")
    p.add_argument("--to", dest="target", default=None,
                   help="default: results/[<vehicle>/]")
    p.add_argument("--mission", action="append", default=[], metavar="RUN",
                   help="also ship this mission run folder's figure and legs (repeatable)")
    p.add_argument("--only-missions", action="store_true", help="ship the missions only")
    args = p.parse_args(argv)

    def body():
        from auvstack.vehicle import load_vehicle
        from evaluation.rollout import vehicle_subdir

        sub = vehicle_subdir(load_vehicle(args.vehicle))
        source = Path(args.source or RUNS_DIR / "eval" / sub)
        target = Path(args.target or RESULTS / sub)
        copied = [] if args.only_missions else ship(source, target)
        for run in args.mission:
            copied += ship_mission(Path(run), target)
        for path in copied:
            print(f"shipped {path}")
        return 0

    return run_main("ship-results", body)


if __name__ == "__main__":
    sys.exit(main())
