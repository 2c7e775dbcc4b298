"""``make run-mission``: launch the simulated stack and fly a mission file with it.

    python -m mission_runner.fly MISSION.yaml [--controller pid|tqc-hp|tqc-ea|PATH]
                                 [--lockstep] [--lcm-url URL] [--prefix MOLA]

Starts ``launch/mission.yaml`` (sim_node, power_monitor, controller_node, the mission
runner; everything recorded into ``runs/logs/``) and exits with the mission's code:
0 all waypoints reached, 1 a leg failed, 2 a bad file or argument. ``--lockstep`` runs
the stack on sim time, as fast as the processes go.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, add_auth_argument, run_main

PROG = "run-mission"


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mission", help="a mission YAML, e.g. missions/survey.yaml")
    p.add_argument("--controller", default="pid",
                   help="pid (default), tqc-hp, tqc-ea, or a policy / gains path")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--lockstep", action="store_true", help="sim time, faster than real time")
    p.add_argument("--noise", choices=["on", "off"], default="on", help="sensor noise")
    p.add_argument("--lcm-url", default=None, help="LCM URL (default: LCM's own)")
    p.add_argument("--prefix", default="MOLA", help="channel prefix (default MOLA)")
    p.add_argument("--foxglove", action="store_true",
                   help="also serve the run to Foxglove on ws://localhost:8765")
    add_auth_argument(p)
    args = p.parse_args(argv)

    def body():
        from auvstack.launcher import ROOT
        from auvstack.launcher import main as launch_main
        from mission_runner.mission_file import load_mission

        load_mission(args.mission)  # a bad file: one line and exit 2 before anything starts
        launch_args = [str(ROOT / "launch" / "mission.yaml"),
                       f"mission:={Path(args.mission).absolute()}",
                       f"controller:={args.controller}", f"vehicle:={args.vehicle}",
                       f"clock:={'sim' if args.lockstep else 'wall'}", f"noise:={args.noise}",
                       "--log", "--prefix", args.prefix]
        if args.lcm_url:
            launch_args += ["--lcm-url", args.lcm_url]
        if args.auth_key:
            launch_args += ["--auth-key", args.auth_key]
        if args.foxglove:
            launch_args.append("--foxglove")
        return launch_main(launch_args)

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
