"""``make run-sim``: launch sim + controller + power monitor, fly one mission, report.

    python -m auvstack.run_sim [--controller best|pid|tqc-hp|tqc-ea] [--lcm-url URL]
"""

from __future__ import annotations

import sys

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.launcher import ROOT
from auvstack.launcher import main as launch_main

LAUNCH_FILES = {"pid": "sim_pid.yaml", "tqc-hp": "sim_tqc_hp.yaml", "tqc-ea": "sim_tqc_ea.yaml"}


def best_controller() -> str:
    """The best shipped controller on the committed 729-episode results
    (``results/summary.json``): most settled episodes, then the lowest summed RMSE of
    x, y, z and θ. The PID when there are no results."""
    import json

    from controller_node.controllers import SHIPPED_POLICIES

    path = ROOT / "results" / "summary.json"
    if not path.exists():
        return "pid"
    summary = json.loads(path.read_text())
    keys = {"PID": "pid", "TQC-HP": "tqc-hp", "TQC-EA": "tqc-ea"}
    candidates = []
    for label, name in keys.items():
        s = summary.get(label)
        if s is None or (name != "pid" and not SHIPPED_POLICIES[name].exists()):
            continue
        rmse = sum(s[k][0] for k in ("rmse_x", "rmse_y", "rmse_z", "rmse_theta"))
        candidates.append((-s["settled"], rmse, name))
    return min(candidates)[2] if candidates else "pid"


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="run-sim", description=__doc__)
    p.add_argument("--controller", default="best", choices=["best", *LAUNCH_FILES])
    p.add_argument("--lcm-url", default=None)
    p.add_argument("--prefix", default="MOLA")
    args = p.parse_args(argv)

    def body():
        controller = best_controller() if args.controller == "best" else args.controller
        if controller != "pid":
            from auvstack.errors import ConfigError
            from controller_node.controllers import SHIPPED_POLICIES

            if not SHIPPED_POLICIES[controller].exists():
                raise ConfigError(f"controller {controller}: no shipped policy at "
                                  f"{SHIPPED_POLICIES[controller]} (make train-*)")
        print(f"run-sim: controller {controller}", flush=True)
        launch_args = [str(ROOT / "launch" / LAUNCH_FILES[controller]), "--log",
                       "--prefix", args.prefix]
        if args.lcm_url:
            launch_args += ["--lcm-url", args.lcm_url]
        return launch_main(launch_args)

    return run_main("run-sim", body)


if __name__ == "__main__":
    sys.exit(main())
