"""``make run-sim``: launch sim + controller + power monitor, fly the Fig. 3 run, report.

    python -m auvstack.run_sim [--controller pid|tqc-hp|tqc-ea|...|PATH] [--vehicle ...]
                               [--foxglove] [--auth-key FILE] [--lcm-url URL]

The launch file is ``launch/sim.yaml`` with ``controller:=...``; everything is recorded
with lcm-logger into ``runs/logs/``.
"""

from __future__ import annotations

import sys

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.launcher import add_stack_arguments, launch_stack


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog="run-sim", description=__doc__)
    add_stack_arguments(p)
    args = p.parse_args(argv)

    def body():
        print(f"run-sim: controller {args.controller}", flush=True)
        return launch_stack("sim.yaml", [], args)

    return run_main("run-sim", body)


if __name__ == "__main__":
    sys.exit(main())
