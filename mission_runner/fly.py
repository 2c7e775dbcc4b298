"""``make run-mission``: launch the simulated stack and fly a mission file with it.

    python -m mission_runner.fly MISSION.yaml [--controller pid|tqc-hp|tqc-ea|...|PATH]
                                 [--lockstep] [--lcm-url URL] [--prefix MOLA]

Starts ``launch/mission.yaml`` (sim_node, power_monitor, controller_node, the mission
runner; everything recorded into ``runs/logs/``) and exits with the mission's code:
0 all waypoints reached, 1 a leg failed, 2 a bad file or argument. ``--lockstep`` runs
the stack on sim time, as fast as the processes go.
"""

from __future__ import annotations

import sys
from pathlib import Path

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.launcher import add_stack_arguments, launch_stack

PROG = "run-mission"


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    p.add_argument("mission", help="a mission YAML, e.g. missions/survey.yaml")
    p.add_argument("--lockstep", action="store_true", help="sim time, faster than real time")
    p.add_argument("--noise", choices=["on", "off"], default="on", help="sensor noise")
    add_stack_arguments(p)
    args = p.parse_args(argv)

    def body():
        from mission_runner.mission_file import load_mission

        load_mission(args.mission)  # a bad file: one line and exit 2 before anything starts
        return launch_stack("mission.yaml", [
            f"mission:={Path(args.mission).absolute()}",
            f"clock:={'sim' if args.lockstep else 'wall'}", f"noise:={args.noise}"], args)

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
