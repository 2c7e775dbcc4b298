"""``make plan``: what a mission file costs each controller, before it flies.

    python -m evaluation.plan MISSION.yaml [--controller pid|tqc-hp|...|PATH]
                              [--vehicle mola|bluerov2_heavy|PATH.yaml]
                              [--supply battery|nominal] [--state-of-charge 1]
                              [--allocation least-squares|min-power] [--compensate-delay auto]
                              [--check [--no-energy-check]] [--json FILE]

Flies the mission in-process (``mission_runner.plan``: the batched core sim_node steps,
the vehicle's battery, no LCM) with every shipped controller of the vehicle (``pid`` and
the policies of ``controller_node.controllers.POLICY_NAMES`` shipped for it) or the one
named, all in one batch, and prints per controller the time, the thrusters' energy, the
state of charge at the end, whether the battery's reserve holds, and the return model the
mission runner keeps its energy for the way home with (``--return-energy``).

``--check`` (``make run-mission`` runs it first): one line, and exit 2 when the reserve
does not hold; with ``--no-energy-check`` a warning line instead, exit 0.

It lives beside the evaluation rather than in ``mission_runner``: it loads controllers,
and the nodes never import each other (pyproject.toml's import contract).
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

# The plan's batches are a few rows per controller, where OpenBLAS's threads only cost:
# measured on 2 busy cores, a policy on 11 rows took 2.8 ms with two threads, 0.15 ms with
# one. Before numpy loads, unless the caller chose.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError

PROG = "plan"


def build(spec: str, vehicle, allocation: str = "least-squares", compensate: str = "auto"):
    """The controller ``spec`` as controller_node flies it with the same ``--allocation``
    and ``--compensate-delay``: ``auto`` compensates the delay a policy records
    (``tqc-ea-front``), else none."""
    from controller_node.controllers import load_controller, recorded_delay
    from controller_node.delay_compensation import check_delay

    controller = load_controller(spec, vehicle, allocation=allocation)
    if compensate == "auto":
        delay = recorded_delay(getattr(controller, "policy", None))
    else:
        try:
            delay = check_delay(float(compensate), "--compensate-delay")
        except ValueError as err:
            raise ConfigError(f"--compensate-delay '{compensate}': {err}") from None
    if delay > 0:
        from controller_node.delay_compensation import DelayCompensated

        controller = DelayCompensated(controller, vehicle, delay)
    return controller


def header(mission, vehicle, supply: str, state_of_charge: float, names) -> str:
    b = vehicle.battery
    where = ("thrusters on the battery's terminal voltage" if supply == "battery"
             else f"thrusters on a {vehicle.supply_voltage:g} V supply")
    north, east = mission.current_ne
    return (f"plan {mission.name} on {vehicle.name}: battery {b.cells_series}S "
            f"{b.chemistry.name} {b.capacity_wh:g} Wh ({b.full_energy_wh:.1f} Wh full, "
            f"reserve {b.reserve_wh:.1f} Wh) from {100 * state_of_charge:g} %, {where}, "
            f"current {north:.2f} N {east:.2f} E m/s; {len(names)} controller(s) in one batch")


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    p.add_argument("mission", help="a mission YAML, e.g. missions/survey.yaml")
    p.add_argument("--controller", default=None,
                   help="one controller (pid, tqc-hp, ..., a policy or gains path); default: "
                        "every shipped controller of the vehicle")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--supply", choices=["battery", "nominal"], default="battery",
                   help="battery (default): the thrusters on the pack's terminal voltage, as "
                        "sim_node --battery; nominal: on the vehicle file's supply_voltage, "
                        "as sim_node without it")
    p.add_argument("--state-of-charge", type=float, default=1.0,
                   help="the battery's state of charge at the start, 0-1 (default 1: full)")
    p.add_argument("--allocation", choices=["least-squares", "min-power"],
                   default="least-squares", help="the PID's thrust allocation, as controller_node")
    p.add_argument("--compensate-delay", default="auto", metavar="SECONDS",
                   help="as controller_node: auto (default, the delay a policy records), 0 or "
                        "seconds up to 0.05")
    p.add_argument("--check", action="store_true",
                   help="one line; exit 2 when the reserve does not hold (make run-mission)")
    p.add_argument("--no-energy-check", action="store_true",
                   help="with --check: a warning line instead of the refusal")
    p.add_argument("--json", default=None, metavar="FILE",
                   help="also write every controller's figures (and return model) as JSON")
    args = p.parse_args(argv)
    if args.no_energy_check and not args.check:
        p.error("--no-energy-check goes with --check")

    def body():
        from auvstack.vehicle import load_vehicle
        from controller_node.controllers import shipped_controllers
        from mission_runner.mission_file import load_mission
        from mission_runner.plan import plan_mission

        mission = load_mission(args.mission)
        vehicle = load_vehicle(args.vehicle)
        if vehicle.battery is None:
            raise ConfigError("no battery block: nothing to plan the energy of",
                              source=vehicle.source)
        if not 0.0 < args.state_of_charge <= 1.0:
            raise ConfigError(f"--state-of-charge {args.state_of_charge:g}: give (0, 1]")
        names = [args.controller] if args.controller else shipped_controllers(vehicle.name)
        t0 = time.perf_counter()
        controllers = {name: build(name, vehicle, args.allocation, args.compensate_delay)
                       for name in names}
        plans = plan_mission(mission, vehicle, controllers, args.supply, args.state_of_charge)
        wall = time.perf_counter() - t0
        if args.json:
            Path(args.json).write_text(json.dumps([plan.summary() for plan in plans], indent=2))
        if args.check:
            return check(plans, args)
        print(header(mission, vehicle, args.supply, args.state_of_charge, names))
        for plan in plans:
            print(f"  {plan.line()}")
        print(f"planned in {wall:.1f} s")
        return 0

    return run_main(PROG, body)


def check(plans, args) -> int:
    """The one line of ``--check``: the plan, a refusal (exit 2) or its warning."""
    broken = [plan for plan in plans if not plan.reserve_holds]
    if not broken:
        for plan in plans:
            print(f"energy check: {plan.line()}", flush=True)
        return 0
    plan = broken[0]
    b = plan.battery
    text = (f"{args.mission}: {plan.controller} would eat into the battery's reserve: its "
            f"{b.reserve_wh:.1f} Wh is reached at t={plan.reserve_reached_s:.1f} s and the "
            f"mission ends at {plan.energy_left_wh:.1f} Wh left")
    if args.no_energy_check:
        sys.stderr.write(f"{PROG}: warning: {text}; flying it anyway (--no-energy-check)\n")
        return 0
    raise ConfigError(f"{text}; --no-energy-check flies it anyway")


if __name__ == "__main__":
    sys.exit(main())
