"""python -m mission_runner MISSION.yaml: fly a waypoint mission over LCM.

Publishes GOAL for each waypoint in turn (and SIM_RESET at the file's ``start``, when
it has one), prints one line per leg (time, energy from POWER, the largest errors while
holding) and a summary, and writes ``legs.csv``, ``path.csv`` and ``path.png`` into
its run folder. Exit 0: every waypoint reached; 1: a leg failed, the stack went
silent, or the battery called the return home; 2: a bad mission file or argument (one
line naming it); 3: an ABORT stopped it.

``--return-energy FIXED_WH,WH_PER_M`` (the return model ``make plan`` prints for the
controller flying) keeps enough energy to come home: the runner compares it with
``BATTERY_ENDURANCE`` at every NAV and flies home when they meet
(``mission_runner.energy``). Without it the runner does not watch the battery.

The file format is in ``mission_runner.mission_file`` and docs/missions.md.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from auvstack import RUNS_DIR
from auvstack.cli import OneLineArgumentParser, add_auth_argument, add_lcm_arguments, run_main

PROG = "mission_runner"


def build_parser() -> OneLineArgumentParser:
    p = OneLineArgumentParser(prog=PROG, description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mission", help="a mission YAML, e.g. missions/survey.yaml")
    add_lcm_arguments(p)
    p.add_argument("--clock", choices=["wall", "sim"], default="wall",
                   help="sim: the stack runs in lockstep (match sim_node and controller_node)")
    p.add_argument("--out", default=None,
                   help=f"run folder (default {RUNS_DIR / 'missions'}/NAME-CONTROLLER-TIME)")
    p.add_argument("--label", default="", help="a tag for the run folder's name, e.g. pid")
    p.add_argument("--nav-timeout", type=float, default=5.0,
                   help="end the mission when no NAV arrives for this many seconds (default 5)")
    p.add_argument("--no-plot", action="store_true", help="skip path.png")
    p.add_argument("--return-energy", default=None, metavar="FIXED_WH,WH_PER_M",
                   help="the plan's return model for this controller (make plan prints it): "
                        "fly home when the battery's energy above its reserve no longer "
                        "covers the return; default: the battery is not watched")
    add_auth_argument(p)
    return p


def write_outputs(args, mission, result, runner) -> None:
    """The run folder (logs and, unless ``--no-plot``, path.png) and the summary lines."""
    label = Path(args.label).stem  # a policy path names its run by the file's stem
    tag = "-".join(x for x in (mission.name, label, time.strftime("%Y%m%d-%H%M%S")) if x)
    out = Path(args.out) if args.out else RUNS_DIR / "missions" / tag
    from mission_runner.runner import write_logs

    write_logs(result, out)
    if not args.no_plot and result.path:
        try:
            from mission_runner.plot import plot_path
        except ImportError:
            print("path.png skipped: matplotlib is not installed", flush=True)
        else:
            plot_path(result, out / "path.png")
    print(result.summary(), flush=True)
    print(f"mission log: {out}", flush=True)
    if runner.rejects.count:
        print(f"rejected {runner.rejects.count} message(s): "
              + ", ".join(f"{n} on {c}" for c, n in sorted(runner.rejects.by_channel.items())),
              flush=True)


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)

    def body():
        from auvstack import auth, lcmio
        from mission_runner.energy import ReturnModel
        from mission_runner.mission_file import load_mission
        from mission_runner.runner import MissionRunner

        mission = load_mission(args.mission)
        return_model = (ReturnModel.parse(args.return_energy) if args.return_energy
                        else None)
        if args.nav_timeout <= 0:
            from auvstack.errors import ConfigError

            raise ConfigError("--nav-timeout must be > 0")
        key = auth.key_from_args(args.auth_key)
        lc = lcmio.open_lcm(args.lcm_url, PROG)
        watch = (f", return home kept: {return_model.describe()}" if return_model
                 else ", battery not watched")
        print(f"mission {mission.name}: {len(mission.waypoints)} waypoints, clock "
              f"{args.clock}{watch}", flush=True)
        runner = MissionRunner(lc, args.prefix, mission, args.clock, args.nav_timeout,
                               say=lambda line: print(line, flush=True),
                               signer=auth.Signer(key) if key else None,
                               return_model=return_model,
                               verifier=auth.Verifier(key) if key else None)
        result = runner.run()
        write_outputs(args, mission, result, runner)
        return result.exit_code

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
