"""The vehicle's drivers in the loop: sim_node --devices with drivers.dvl_a50 and
drivers.ardusub, real processes on 127.0.0.1.

Every TCP and UDP port is one the test finds free on 127.0.0.1 and every LCM URL its own,
so that these tests run beside each other and beside the rest (pytest -n); LCM stays in the
network namespace `make test ISOLATE=1` gives them.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import socket
import time

import auvlcm
import numpy as np
import pytest
import yaml
from compas_lcmtypes import navlcm, senlcm
from conftest import ROOT, Bus, fresh_lcm_url, run_cli

from auvstack import messages
from auvstack.rotations import cross, euler_to_quat
from auvstack.vehicle import load_vehicle

HEAVY = load_vehicle("bluerov2_heavy")
SURGE_PWM = [1650, 1650, 1350, 1350, 1500, 1500, 1500, 1500]  # T1-T4 all push forward


def free_port(kind: int) -> int:
    """A port on 127.0.0.1 that no socket of ``kind`` (SOCK_STREAM, SOCK_DGRAM) holds."""
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_devices_sim(procs, url: str, *extra: str, vehicle: str = "bluerov2_heavy"):
    """sim_node --devices on free ports, noise off; (process, DVL port, MAVLink port)."""
    dvl_port, mavlink_port = free_port(socket.SOCK_STREAM), free_port(socket.SOCK_DGRAM)
    sim = procs.python("-m", "sim_node", "--vehicle", vehicle, "--devices", "--noise", "off",
                       "--dvl-port", str(dvl_port), "--mavlink-port", str(mavlink_port),
                       "--lcm-url", url, *extra)
    return sim, dvl_port, mavlink_port


def reset_msg(position, rpy, nu=(0.0,) * 6):
    m = auvlcm.sim_reset_t()
    messages.fill_pose(m.pose, position, euler_to_quat(*rpy))
    messages.fill_twist(m.twist, nu)
    m.header.timestamp = 1
    return m


def read_report(port: int, timeout: float = 30.0) -> dict:
    """The first line the DVL server writes, as JSON (the server may still be starting)."""
    end = time.monotonic() + timeout
    while True:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
                data = b""
                while b"\n" not in data:
                    chunk = s.recv(65536)
                    assert chunk, "the DVL server closed the connection"
                    data += chunk
                return json.loads(data.split(b"\n")[0])
        except (ConnectionRefusedError, TimeoutError):
            if time.monotonic() > end:
                raise
            time.sleep(0.2)


def test_the_vehicle_launch_is_the_hil_launch_without_the_simulator():
    """launch/bluerov2_heavy.yaml (never started by a test) runs the very commands of the
    HIL launch but sim_node and the Fig. 3 run, the devices' addresses its arguments."""
    from auvstack.launcher import load_launch_file, resolve_command

    hil = load_launch_file(ROOT / "launch" / "hil_bluerov2_heavy.yaml")
    boat = load_launch_file(ROOT / "launch" / "bluerov2_heavy.yaml")
    assert hil.record and boat.record
    assert [p.name for p in hil.processes] == ["sim", "dvl", "autopilot", "power", "health",
                                               "controller", "mission"]
    assert [p.name for p in boat.processes] == ["dvl", "autopilot", "power", "health",
                                                "controller"]
    assert boat.arguments["dvl_address"] == "192.168.194.95:16171"
    assert boat.arguments["mavlink"] == "udpin:0.0.0.0:14550"
    url = "udpm://239.255.1.1:7667?ttl=0"
    on_hil = hil.with_arguments(["dvl_port:=4000", "mavlink_port:=4001", "initial_fix:=1,2,3"])
    on_boat = boat.with_arguments(["dvl_address:=127.0.0.1:4000",
                                   "mavlink:=udpin:127.0.0.1:4001", "initial_fix:=1,2,3"])
    for name in ("dvl", "autopilot", "power", "health", "controller"):
        a = next(p for p in hil.processes if p.name == name)
        b = next(p for p in boat.processes if p.name == name)
        assert resolve_command(a, url, "MOLA", on_hil) == resolve_command(b, url, "MOLA",
                                                                          on_boat), name
    ctrl = resolve_command(next(p for p in boat.processes if p.name == "controller"), url,
                           "MOLA", boat.with_arguments([]))
    assert ctrl[ctrl.index("--nav") + 1] == "dead-reckoning"
    assert ctrl[ctrl.index("--clock") + 1] == "wall"
    assert ctrl[ctrl.index("--controller") + 1] == "pid"
    assert ctrl[ctrl.index("--compensate-delay") + 1] == "0.035"  # as launch/hardware.yaml


def test_devices_with_lockstep_exit_2_with_one_line():
    r = run_cli("-m", "sim_node", "--devices", "--clock", "sim")
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "--devices" in r.stderr


def test_with_devices_the_sensors_and_thrusters_leave_lcm_for_the_devices(procs, lcm_url):
    """No DVL, IMU, DEPTH or THRUSTER_APPLIED on LCM and no THRUSTER_PWM taken from it;
    SIM_STATE and SIM_RESET stay; the devices speak their own protocols instead."""
    sim, dvl_port, mavlink_port = start_devices_sim(procs, lcm_url)
    bus = Bus(lcm_url)
    bus.wait_for(lambda: len(bus.received.get("MOLA.SIM_STATE", [])) >= 10, 30, "SIM_STATE")
    bus.publish("MOLA.SIM_RESET", reset_msg([0.0, 0.0, 4.0], [0.0, 0.0, 0.0]))
    for _ in range(20):  # 1 s of full surge, were it taken from LCM
        bus.publish("MOLA.THRUSTER_PWM", messages.pwm_msg(SURGE_PWM))
        bus.spin(0.05)
    states = bus.decoded("MOLA.SIM_STATE", navlcm.odometry_light_t)
    assert max(abs(s.twist.linear.x) for s in states[-10:]) < 1e-3  # not moved by LCM
    for channel in ("DVL", "IMU", "DEPTH", "THRUSTER_APPLIED"):
        assert f"MOLA.{channel}" not in bus.received, channel
    report = read_report(dvl_port)
    assert report["type"] == "velocity" and report["format"] == "json_v3.1"
    assert report["velocity_valid"] is True  # 16 m above the Heavy's seabed at 20 m
    # the DVL 0.15 m below the origin, the seabed at 20 m; the Heavy sinks slowly unpowered
    assert report["altitude"] == pytest.approx(20.0 - 4.0 - 0.15, abs=0.1)
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil

    gcs = mavutil.mavlink_connection(f"udpin:127.0.0.1:{mavlink_port}", source_system=255,
                                     dialect="ardupilotmega")
    # the Heavy's thrusters are all reversed against ArduSub's motors: the surge's PWM
    # mirrored about 1500 on outputs 1-8, one override, never refreshed
    channels = [3000 - pwm for pwm in SURGE_PWM]
    seen = []
    try:
        hb = gcs.recv_match(type="HEARTBEAT", blocking=True, timeout=10)
        assert hb is not None and hb.type == mavutil.mavlink.MAV_TYPE_SUBMARINE
        assert hb.autopilot == mavutil.mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA
        bus.clear()
        gcs.mav.rc_channels_override_send(1, 1, *channels, *[0] * 10)
        end = time.monotonic() + 5.0  # RC_OVERRIDE_TIME is 3 s
        while time.monotonic() < end:
            m = gcs.recv_match(type="SERVO_OUTPUT_RAW", blocking=True, timeout=1)
            if m is not None:
                seen.append([getattr(m, f"servo{n}_raw") for n in range(1, 9)])
    finally:
        gcs.close()
    assert seen.count(channels) >= 10  # applied, and reported as the outputs
    assert seen[-1] == [1500] * 8  # dropped without a refresh: trim, stopped
    bus.drain()
    states = bus.decoded("MOLA.SIM_STATE", navlcm.odometry_light_t)
    assert max(s.twist.linear.x for s in states) > 0.1  # the override surged it forward
    assert sim.poll() is None


def test_the_a50_driver_publishes_the_body_velocity_of_a_dvl_mounted_turned(procs, lcm_url,
                                                                            tmp_path):
    """The DVL mounted with its LED to the right (yaw 90°): the reports carry the velocity
    in the DVL's frame, the driver turns it back; DVL and SIM_STATE of one step share its
    timestamp, and btv = v + ω × r_dvl, the velocity at the DVL."""
    raw = yaml.safe_load((ROOT / "auvstack" / "vehicles" / "bluerov2_heavy.yaml").read_text())
    raw["sensors"]["dvl"]["mounting_rpy_deg"] = [0.0, 0.0, 90.0]
    vehicle = tmp_path / "heavy_dvl_turned.yaml"
    vehicle.write_text(yaml.safe_dump(raw))
    sim, dvl_port, _ = start_devices_sim(procs, lcm_url, vehicle=str(vehicle))
    procs.python("-m", "drivers.dvl_a50", "--address", f"127.0.0.1:{dvl_port}", "--vehicle",
                 str(vehicle), "--lcm-url", lcm_url)
    bus = Bus(lcm_url)
    bus.wait_for(lambda: len(bus.received.get("MOLA.DVL", [])) >= 2, 30, "the driver's DVL")
    nu = (0.4, -0.2, 0.1, 0.05, -0.1, 0.3)
    bus.publish("MOLA.SIM_RESET", reset_msg([0.0, 0.0, 4.0], [0.0, 0.0, 0.0], nu))
    bus.clear()
    bus.wait_for(lambda: len(bus.received.get("MOLA.DVL", [])) >= 4, 10, "DVL after the reset")
    states = {s.header.timestamp: s for s in bus.decoded("MOLA.SIM_STATE",
                                                        navlcm.odometry_light_t)}
    r_dvl = np.asarray(HEAVY.sensors.dvl["position"])
    matched = 0
    for d in bus.decoded("MOLA.DVL", senlcm.dvl_t):
        s = states.get(d.header.timestamp)
        if s is None:
            continue
        _, _, twist = messages.odometry_from_msg(s)
        expected = twist[:3] + cross(twist[3:], r_dvl)
        assert np.allclose(d.btv[:3], expected, atol=1e-9), (d.btv, expected)
        assert d.altitude > 0 and all(r > 0 for r in d.range)
        matched += 1
    assert matched >= 3
    moving = [d for d in bus.decoded("MOLA.DVL", senlcm.dvl_t) if abs(d.btv[0]) > 0.05]
    assert moving  # the reset's surge reached the DVL (not a vehicle at rest)


def test_the_ardusub_bridge_flies_and_senses_through_the_simulated_autopilot(procs, lcm_url):
    """The bridge checks the autopilot's parameters, arms, turns THRUSTER_PWM into RC
    overrides the autopilot applies through the Heavy's reversed wiring (the vehicle
    surges forward), and reports SERVO_OUTPUT_RAW as THRUSTER_APPLIED; IMU, DEPTH and
    BATTERY come from ATTITUDE_QUATERNION, RAW_IMU, SCALED_PRESSURE2 and BATTERY_STATUS."""
    sim, _, mavlink_port = start_devices_sim(procs, lcm_url)
    bridge = procs.python("-m", "drivers.ardusub", "--mavlink",
                          f"udpin:127.0.0.1:{mavlink_port}", "--vehicle", "bluerov2_heavy",
                          "--arm", "--lcm-url", lcm_url)
    bus = Bus(lcm_url)
    bus.wait_for(lambda: len(bus.received.get("MOLA.THRUSTER_APPLIED", [])) >= 5, 40,
                 "the bridge's THRUSTER_APPLIED")
    start_rpy = (0.2, -0.1, 0.5)
    bus.publish("MOLA.SIM_RESET", reset_msg([1.0, 2.0, 6.0], start_rpy))
    bus.spin(0.3)
    bus.clear()
    for _ in range(40):  # 2 s of surge at 20 Hz
        bus.publish("MOLA.THRUSTER_PWM", messages.pwm_msg(SURGE_PWM))
        bus.spin(0.05)
    states = bus.decoded("MOLA.SIM_STATE", navlcm.odometry_light_t)
    assert states[-1].twist.linear.x > 0.1  # forward, in the body frame
    assert abs(states[-1].twist.linear.y) < 0.05
    applied = [list(m.pwm_us) for m in bus.decoded("MOLA.THRUSTER_APPLIED",
                                                   auvlcm.thruster_pwm_t)]
    assert applied.count(SURGE_PWM) >= 20  # what the autopilot outputs, mapped back
    depth = bus.decoded("MOLA.DEPTH", senlcm.depth_t)
    imu = bus.decoded("MOLA.IMU", senlcm.imu_t)
    battery = [senlcm.battery_t.decode(d) for d in bus.received["MOLA.BATTERY"]]
    assert len(depth) >= 5 and len(imu) >= 20 and battery
    z = np.array([s.pose.position.z for s in states])
    assert all(z.min() - 0.005 < d.depth < z.max() + 0.005 for d in depth)
    q_truth = np.array([[s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z,
                         s.pose.orientation.w] for s in states])
    for m in imu[5:]:  # each within a few steps' motion of some SIM_STATE
        assert np.min(np.linalg.norm(q_truth - np.asarray(m.orientation), axis=1)) < 0.01
    assert battery[-1].voltage == pytest.approx(HEAVY.supply_voltage, abs=1e-3)
    assert battery[-1].current > 1.0  # A, the thrusters' current from the power model
    bridge.send_signal(signal.SIGINT)  # neutral, release, disarm
    out, err = bridge.communicate(timeout=15)
    assert "disarming not acknowledged" not in err, err[-2000:]
    assert bridge.returncode == 0 and sim.poll() is None


# --- end to end ---------------------------------------------------------------------------

NEAR_START = "-3,2,5.5,0.3,-0.3,1.2"
FLIGHT_S = 10
SUMMARY = re.compile(r"settling time ([0-9.]+) s; energy (\d+) J; final error ([0-9.]+) m")


def process(launch: dict, name: str) -> dict:
    return next(p for p in launch["processes"] if p["name"] == name)


def sim_launch_flying_from(tmp_path) -> str:
    """launch/sim.yaml, its mission flying from ``start:=`` for ``duration:=`` (the run-sim
    launch declares neither argument: this copy adds them) and starting once the
    controller has flown for the HIL launch's start delay (its first steps load the model
    it compensates with; a run started during them starts late by a varying amount)."""
    raw = yaml.safe_load((ROOT / "launch" / "sim.yaml").read_text())
    hil = yaml.safe_load((ROOT / "launch" / "hil_bluerov2_heavy.yaml").read_text())
    raw["arguments"].update(start=NEAR_START, duration=FLIGHT_S)
    process(raw, "mission")["command"] += ["--start={start}", "--duration", "{duration}"]
    process(raw, "controller")["start_delay"] = process(hil, "controller")["start_delay"]
    path = tmp_path / "sim_from_start.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return str(path)


@pytest.mark.realtime
def test_the_drivers_in_the_loop_fly_as_run_sim_does(procs, tmp_path):
    """``make run-hil``'s command (the HIL launch: sim_node --devices, the A50 driver, the
    ArduSub bridge, the controller on dead reckoning) against ``make run-sim``'s (the
    controller on ground truth over LCM), the BlueROV2 Heavy's PID from the same start with
    the same 35 ms compensation, on the wall clock one after the other: settling time and energy
    within 10 %, final position errors within 0.1 m of each other.

    Short on purpose (the suite has 5 minutes on 2 cores): a start 3.6 m from the goal,
    tilted 0.3 rad and turned 1.2 rad, settles in about 5 s, so a 10 s flight holds the
    transient that makes up the energy and 5 s of hold to measure the final error after;
    about 20 s per stack."""
    env = {**os.environ, "MOLA_RUNS_DIR": str(tmp_path)}
    common = ("--controller", "pid", "--vehicle", "bluerov2_heavy", "--compensate-delay",
              "0.035", f"start:={NEAR_START}", f"duration:={FLIGHT_S}")
    launches = {
        "hil": ("--launch", "hil_bluerov2_heavy.yaml", *common,
                f"dvl_port:={free_port(socket.SOCK_STREAM)}",
                f"mavlink_port:={free_port(socket.SOCK_DGRAM)}"),
        "sim": ("--launch", sim_launch_flying_from(tmp_path), *common)}
    results = {}
    for name, args in launches.items():  # one after the other: each stack has the cores
        proc = procs.python("-m", "auvstack.run_sim", *args, "--lcm-url", fresh_lcm_url(),
                            env=env)
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, f"{name}: {out[-3000:]}{err[-2000:]}"
        found = SUMMARY.search(out)
        assert found, f"{name}: {out[-3000:]}"
        results[name] = tuple(float(v) for v in found.groups())
        results[name + " output"] = out
    (ts_hil, energy_hil, final_hil), (ts_sim, energy_sim, final_sim) = results["hil"], \
        results["sim"]
    shown = f"HIL t_s {ts_hil} s, {energy_hil} J, {final_hil} m; run-sim t_s {ts_sim} s, " \
            f"{energy_sim} J, {final_sim} m"
    print(shown)
    assert math.isfinite(ts_hil) and abs(ts_hil - ts_sim) <= 0.10 * ts_sim, shown
    assert abs(energy_hil - energy_sim) <= 0.10 * energy_sim, shown
    assert abs(final_hil - final_sim) <= 0.1 and final_hil < 0.25, shown
    hil_out = results["hil output"]
    assert "nav dead-reckoning" in hil_out
    assert "devices on 127.0.0.1" in hil_out  # the simulator served the devices
    assert "[autopilot] ardusub:" in hil_out and "armed;" in hil_out
    assert "[dvl] dvl_a50: connected to the DVL at 127.0.0.1" in hil_out
    assert list(tmp_path.glob("logs/hil_bluerov2_heavy-*.lcmlog"))  # recorded
