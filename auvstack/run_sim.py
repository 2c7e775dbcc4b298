"""``make run-sim``: launch sim + controller + power monitor, fly the Fig. 3 run, report.

    python -m auvstack.run_sim [--controller pid|tqc-hp|tqc-ea|PATH] [--lcm-url URL]

The launch file is ``launch/sim.yaml`` with ``controller:=...``; everything is recorded
with lcm-logger into ``runs/logs/``.
"""

from __future__ import annotations

import sys

from auvstack.cli import OneLineArgumentParser, add_auth_argument, run_main
from auvstack.launcher import ROOT
from auvstack.launcher import main as launch_main


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="run-sim", description=__doc__)
    p.add_argument("--controller", default="pid",
                   help="pid (default), tqc-hp, tqc-ea, or a policy / gains path")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--lcm-url", default=None, help="LCM URL (default: LCM's own)")
    p.add_argument("--prefix", default="MOLA", help="channel prefix (default MOLA)")
    p.add_argument("--foxglove", action="store_true",
                   help="also serve the run to Foxglove on ws://localhost:8765")
    add_auth_argument(p)
    args = p.parse_args(argv)

    def body():
        print(f"run-sim: controller {args.controller}", flush=True)
        launch_args = [str(ROOT / "launch" / "sim.yaml"), f"controller:={args.controller}",
                       f"vehicle:={args.vehicle}", "--log", "--prefix", args.prefix]
        if args.lcm_url:
            launch_args += ["--lcm-url", args.lcm_url]
        if args.auth_key:
            launch_args += ["--auth-key", args.auth_key]
        if args.foxglove:
            launch_args.append("--foxglove")
        return launch_main(launch_args)

    return run_main("run-sim", body)


if __name__ == "__main__":
    sys.exit(main())
