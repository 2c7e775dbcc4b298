"""python -m controller_node: navigation + PID or TQC policy -> T200 PWM on LCM."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

from auvstack.cli import (
    OneLineArgumentParser,
    add_auth_argument,
    add_lcm_arguments,
    parse_numbers,
    run_main,
)
from auvstack.errors import ConfigError
from controller_node.allocation import ALLOCATIONS

PROG = "controller_node"


AUTO = "auto"  # --compensate-delay: the delay the policy records, else none


def requested_delay(text: str) -> float | None:
    """``--compensate-delay``: None for ``auto``, else the delay in seconds, checked (a
    ConfigError in one line)."""
    if text == AUTO:
        return None
    try:
        delay = float(text)
    except ValueError:
        raise ConfigError(f"--compensate-delay '{text}': give seconds (0-0.05) or auto") \
            from None
    if delay == 0:
        return 0.0
    from controller_node.delay_compensation import check_delay

    try:
        return check_delay(delay, "--compensate-delay")
    except ValueError as err:
        raise ConfigError(str(err)) from None


def build_parser() -> OneLineArgumentParser:
    """controller_node's command line."""
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    add_lcm_arguments(p)
    p.add_argument("--controller", default="pid",
                   help="pid, tqc-hp, tqc-ea, tqc-hp-robust, tqc-ea-front, tqc-ea-robust, or PATH "
                        "(.safetensors policy or .yaml PID gains)")
    p.add_argument("--allocation", choices=ALLOCATIONS, default="least-squares",
                   help="the PID's thrust allocation: least-squares (default) or min-power, "
                        "the same wrench on the fewest watts (docs/vehicle.md)")
    p.add_argument("--clock", choices=["wall", "sim"], default="wall",
                   help="wall: own 20 Hz timer (hardware, run-sim); sim: one step per SIM_TICK")
    p.add_argument("--nav", choices=["ground-truth", "dead-reckoning"], default="ground-truth",
                   help="ground-truth: SIM_STATE (simulation only); dead-reckoning: DVL + IMU "
                        "+ depth, as on the vehicle")
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--stale-timeout", type=float, default=0.5,
                   help="seconds after which navigation data is stale (default 0.5)")
    p.add_argument("--initial-fix", default="0,0,0",
                   help="dead reckoning: initial x,y,z on hardware (a SIM_RESET re-fixes)")
    p.add_argument("--workspace-radius", type=float, default=200.0,
                   help="refuse a GOAL farther than this horizontally from the origin, m "
                        "(default 200)")
    p.add_argument("--max-depth", type=float, default=100.0,
                   help="refuse a GOAL deeper than this, m (default 100)")
    p.add_argument("--health-timeout", type=float, default=3.0, metavar="S",
                   help="once a HEALTH has arrived, seconds without one before the state "
                        "says DEGRADED (the health monitor gone; it flies on; default 3)")
    p.add_argument("--allow-vehicle-mismatch", action="store_true",
                   help="fly a policy trained for another vehicle (a warning, not a refusal)")
    p.add_argument("--unproven", choices=["refuse", "allow"], default="refuse",
                   help="on dead reckoning, a policy whose robustness card is missing, "
                        "below 99 %% settled in a case group or short of its objective's "
                        "targets against the PID: refuse it (exit 2, default) or fly it with "
                        "a warning (controller_node/card.py)")
    p.add_argument("--allow-unproven", dest="unproven", action="store_const", const="allow",
                   help="the same as --unproven allow")
    p.add_argument("--compensate-delay", default=AUTO, metavar="SECONDS",
                   help="the sensors-to-thrusters latency, at most 0.05: the controller acts "
                        "on the state predicted this far ahead; 0: off; auto (default): the "
                        "delay a policy records it flies with (tqc-ea-front: 0.035), else 0")
    add_auth_argument(p)
    return p


def build_controller(args, vehicle):
    """The controller the arguments name, wrapped in delay compensation where a delay
    applies; returns (controller, the policy flying or None, the delay compensated, s,
    whether the delay is the policy's own)."""
    from controller_node.controllers import load_controller, recorded_delay

    requested = requested_delay(args.compensate_delay)
    controller = load_controller(args.controller, vehicle, args.allow_vehicle_mismatch,
                                 args.allocation)
    policy = getattr(controller, "policy", None)  # which file flies, for a policy
    delay = recorded_delay(policy) if requested is None else requested
    if delay > 0:  # the model (numba) loads only when it is needed
        from controller_node.delay_compensation import DelayCompensated

        controller = DelayCompensated(controller, vehicle, delay)
    return controller, policy, delay, requested is None


def check_proven(policy, args, vehicle) -> None:
    """Dead reckoning is a vehicle's navigation (the hardware and in-the-loop launches'):
    there the model never equals the YAML, so a policy flies only if its robustness card
    proves it (controller_node.card); ``--unproven allow`` flies it with a warning."""
    from controller_node.card import unproven_reason

    reason = unproven_reason(policy, vehicle)
    if reason is None:
        return
    text = f"{args.controller} ({Path(policy.source).parent.name}) on {vehicle.name}: {reason}"
    if args.unproven != "allow":
        raise ConfigError(f"refusing {text}; fly pid, a policy whose card passes, or "
                          f"--allow-unproven")
    sys.stderr.write(f"warning: flying {text} (--allow-unproven)\n")


def start_line(args, vehicle, policy, delay: float, delay_is_the_policys: bool) -> str:
    """The one line the node says when it starts: what flies, how, on which bus."""
    source = f" ({Path(policy.source).parent.name})" if policy is not None else ""
    compensation = f", compensating {1e3 * delay:g} ms of delay" if delay else ""
    if delay and delay_is_the_policys:
        compensation += " (the policy's own)"
    if args.allocation != "least-squares":
        compensation += f", {args.allocation} allocation"
    return (f"{PROG}: {args.controller}{source} on {vehicle.name}, clock {args.clock}, "
            f"nav {args.nav}{compensation}, prefix {args.prefix}")


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)

    def body():
        from auvstack import auth, lcmio
        from auvstack.vehicle import load_vehicle
        from auvstack.workspace import Workspace
        from controller_node.node import ControllerNode

        if args.stale_timeout <= 0:
            raise ConfigError("--stale-timeout must be > 0")
        if not args.health_timeout > 0:
            raise ConfigError(f"--health-timeout {args.health_timeout}: must be > 0 s")
        try:
            workspace = Workspace(args.workspace_radius, args.max_depth)
        except ValueError as err:
            raise ConfigError(str(err)) from None
        fix = parse_numbers(args.initial_fix, 3, "--initial-fix", "x,y,z")
        vehicle = load_vehicle(args.vehicle)
        controller, policy, delay, own_delay = build_controller(args, vehicle)
        if policy is not None and args.nav == "dead-reckoning":
            check_proven(policy, args, vehicle)
        key = auth.key_from_args(args.auth_key)
        lc = lcmio.open_lcm(args.lcm_url, PROG)
        node = ControllerNode(controller, vehicle, lc, args.prefix, args.clock, args.nav,
                              args.stale_timeout, fix, args.controller, workspace, key,
                              health_timeout_s=args.health_timeout)

        def stop(signum, frame):
            node.running = False

        signal.signal(signal.SIGTERM, stop)
        signal.signal(signal.SIGINT, stop)
        sys.stderr.write(start_line(args, vehicle, policy, delay, own_delay) + "\n")
        node.run()
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
