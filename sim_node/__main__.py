"""python -m sim_node: the 6-DOF MOLA (or BlueROV2 Heavy) simulator on LCM."""

from __future__ import annotations

import signal
import sys

from auvstack.cli import (
    OneLineArgumentParser,
    add_auth_argument,
    add_lcm_arguments,
    parse_numbers,
    run_main,
)
from auvstack.errors import ConfigError

PROG = "sim_node"


def parse_pose(text: str):
    """'x,y,z,roll,pitch,yaw' (m, rad) -> (position, quaternion)."""
    from auvstack.rotations import euler_to_quat

    vals = parse_numbers(text, 6, "--initial-pose", "x,y,z,roll,pitch,yaw")
    return vals[:3], euler_to_quat(*vals[3:])


def _say(line: str) -> None:
    sys.stderr.write(f"{PROG}: {line}\n")
    sys.stderr.flush()


def build_parser():
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    add_lcm_arguments(p)
    p.add_argument("--vehicle", default="mola", help="mola, bluerov2_heavy or PATH.yaml")
    p.add_argument("--lockstep", action="store_true", help="step on THRUSTER_PWM (sim time)")
    p.add_argument("--clock", choices=["wall", "sim"], default=None,
                   help="sim = --lockstep, wall = real time (the default); named as "
                        "controller_node's --clock, so that one launch argument sets both")
    p.add_argument("--noise", choices=["on", "off"], default="on",
                   help="sensor noise and bias from the vehicle file (default on)")
    p.add_argument("--seed", type=int, default=0,
                   help="the sensors' noise seed until a SIM_RESET brings its own (default 0)")
    p.add_argument("--watchdog", type=float, default=0.5,
                   help="wall clock: seconds without valid PWM before 1500 µs (default 0.5; "
                        "with --devices the autopilot's RC_OVERRIDE_TIME instead)")
    p.add_argument("--tick-timeout", type=float, default=0.1,
                   help="lockstep: re-publish SIM_TICK after this many seconds (default 0.1)")
    p.add_argument("--substeps", type=int, default=4, help="RK4 substeps per 50 ms step")
    p.add_argument("--current", default="0,0,0", help="constant ocean current N,E,D in m/s")
    p.add_argument("--initial-pose", default="0,0,4,0,0,0",
                   help="x,y,z,roll,pitch,yaw before the first SIM_RESET (default the goal)")
    p.add_argument("--max-steps", type=int, default=None, help="stop after this many steps")
    p.add_argument("--actuation-delay", type=float, default=0.0, metavar="S",
                   help="lockstep: each PWM reaches the thrusters S seconds into its step "
                        "(0-0.05, default 0; the wall clock has the real one)")
    p.add_argument("--actuation-jitter", type=float, default=0.0, metavar="S",
                   help="lockstep: plus a uniform 0-S seconds, seeded by --seed (default 0)")
    p.add_argument("--battery", action="store_true",
                   help="model the vehicle file's battery: the thrusters run on its terminal "
                        "voltage, which sags as it drains; BATTERY at 2 Hz")
    p.add_argument("--inject", default=None, metavar="FILE",
                   help="a YAML schedule of faults (leak, DVL without bottom lock or silent, "
                        "IMU silent, battery drain, failed thruster, current step) at sim "
                        "times since the last SIM_RESET: sim_node/faults.py")
    p.add_argument("--devices", action="store_true",
                   help="serve the vehicle's devices on 127.0.0.1 instead of DVL, IMU, DEPTH "
                        "and THRUSTER_PWM on LCM: a Water Linked A50 (TCP JSON) and an ArduSub "
                        "autopilot (MAVLink), for the vehicle's own drivers; wall clock only")
    p.add_argument("--dvl-port", type=int, default=None, metavar="PORT",
                   help="--devices: the A50's TCP port on 127.0.0.1 (default 16171)")
    p.add_argument("--mavlink-port", type=int, default=None, metavar="PORT",
                   help="--devices: the UDP port on 127.0.0.1 the autopilot sends MAVLink to, "
                        "where the bridge listens (udpin:127.0.0.1:PORT; default 14550)")
    add_auth_argument(p)
    return p


def _device_ports(args) -> tuple[int, int]:
    """(DVL port, MAVLink port) for --devices; a bad one is a one-line ConfigError."""
    from sim_node.devices import DEFAULT_DVL_PORT, DEFAULT_MAVLINK_PORT

    ports = []
    for flag, value, default in (("--dvl-port", args.dvl_port, DEFAULT_DVL_PORT),
                                 ("--mavlink-port", args.mavlink_port, DEFAULT_MAVLINK_PORT)):
        if value is not None and not args.devices:
            raise ConfigError(f"{flag} {value}: only with --devices")
        port = default if value is None else value
        if not 1 <= port <= 65535:
            raise ConfigError(f"{flag} {port}: expected a port number 1-65535")
        ports.append(port)
    return ports[0], ports[1]


def _fault_schedule(args, vehicle):
    """The ``--inject`` schedule (:mod:`sim_node.faults`; none without it); a bad file or a
    fault the other flags rule out is a one-line ConfigError."""
    from sim_node import faults

    if args.inject is None:
        return faults.EMPTY
    if args.devices:
        raise ConfigError("--inject: not with --devices (the devices' own protocols carry no "
                          "injected faults)")
    return faults.load_schedule(args.inject, vehicle, battery=args.battery)


def _check_args(args) -> None:
    """The options that contradict each other or lie out of range, each refused in one line
    before anything opens."""
    if args.watchdog <= 0 or args.tick_timeout <= 0 or args.substeps < 1:
        raise ConfigError("--watchdog and --tick-timeout must be > 0, --substeps >= 1")
    delay, jitter = args.actuation_delay, args.actuation_jitter
    if not (0 <= delay <= 0.05 and 0 <= jitter <= 0.05 and delay + jitter <= 0.05):
        raise ConfigError(f"--actuation-delay {delay} and --actuation-jitter {jitter}: "
                          f"each and their sum must lie in 0-0.05 s (one control step)")
    if (delay or jitter) and not args.lockstep:
        raise ConfigError("--actuation-delay/--actuation-jitter are for lockstep; the wall "
                          "clock applies each PWM when it arrives")
    _device_ports(args)


def _serve_devices(args, vehicle):
    """The A50 and ArduSub endpoints of ``--devices`` on 127.0.0.1, or None without it."""
    if not args.devices:
        return None
    if vehicle.autopilot is None:
        raise ConfigError("--devices: no autopilot block (autopilot.outputs, "
                          "autopilot.reversed): the simulated autopilot needs the "
                          "thrusters' wiring", source=vehicle.source)
    dvl_port, mavlink_port = _device_ports(args)
    try:
        from sim_node.devices.in_the_loop import DevicesInTheLoop
    except ImportError as err:
        raise ConfigError(f"--devices needs the vehicle extra's pymavlink "
                          f"(pip install -e '.[vehicle]'): {err}") from err
    return DevicesInTheLoop(vehicle, dvl_port, mavlink_port, args.noise == "on", _say)


def _build_node(args):
    """The simulator and its LCM shell as the options ask, and what it serves."""
    from auvstack import auth, lcmio
    from auvstack.vehicle import load_vehicle
    from sim_node.node import SimNode
    from sim_node.simulator import Simulator

    current = parse_numbers(args.current, 3, "--current", "N,E,D (m/s)")
    vehicle = load_vehicle(args.vehicle)
    schedule = _fault_schedule(args, vehicle)
    pose = parse_pose(args.initial_pose)
    key = auth.key_from_args(args.auth_key)
    lc = lcmio.open_lcm(args.lcm_url, PROG)
    sim = Simulator(vehicle, noise=args.noise == "on", seed=args.seed,
                    substeps=args.substeps, current_ned=current, battery=args.battery)
    devices = _serve_devices(args, vehicle)
    node = SimNode(sim, lc, args.prefix, args.watchdog, args.tick_timeout, pose,
                   auth.Verifier(key) if key else None, args.actuation_delay,
                   args.actuation_jitter, args.seed, devices, schedule)
    return node, vehicle, devices, schedule


def _started_line(args, vehicle, devices, schedule) -> str:
    mode = "lockstep" if args.lockstep else "wall clock"
    served = ""
    if devices is not None:
        dvl_port, mavlink_port = _device_ports(args)
        served = (f"; devices on 127.0.0.1: DVL A50 on TCP {dvl_port}, ArduSub MAVLink to "
                  f"UDP {mavlink_port}")
    if args.inject is not None:
        count = len(schedule.faults)
        served += f"; {count} fault{'' if count == 1 else 's'} from {args.inject}"
    return (f"{PROG}: {vehicle.name} ({vehicle.source}), {mode}, noise {args.noise}, seed "
            f"{args.seed}, prefix {args.prefix}{served}\n")


def _fly(node, devices, args) -> None:
    """Run until stopped or ``--max-steps``; the devices go neutral and close on the way out."""
    def stop(signum, frame):
        node.running = False

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    try:
        if args.lockstep:
            node.run_lockstep(args.max_steps)
        else:
            node.run_wall(args.max_steps)
            node.report_latency()
    finally:
        if devices is not None:
            node.release_devices()
            _say(devices.summary())
            devices.close()


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if args.clock == "wall" and args.lockstep:
        build_parser().error("--clock wall contradicts --lockstep")
    args.lockstep = args.lockstep or args.clock == "sim"
    if args.devices and args.lockstep:
        build_parser().error("--devices serves real-time protocols: wall clock only, not "
                             "--lockstep or --clock sim")

    def body():
        _check_args(args)
        node, vehicle, devices, schedule = _build_node(args)
        sys.stderr.write(_started_line(args, vehicle, devices, schedule))
        _fly(node, devices, args)
        by_channel = ", ".join(f"{c} {n}" for c, n in sorted(node.rejects.by_channel.items()))
        sys.stderr.write(f"{PROG}: stopped; {node.rejects.count} messages rejected in all"
                         f"{f' ({by_channel})' if by_channel else ''}\n")
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
