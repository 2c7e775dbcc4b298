"""Faults over real LCM processes (``make faults``): each test prints its figure."""

from __future__ import annotations

import os
import random
import signal
import time

import auvlcm
import lcm
import numpy as np
from compas_lcmtypes import navlcm, senlcm
from conftest import (
    Bus,
    fresh_lcm_url,
    run_lockstep_episode,
    sim_reset_msg,
    start_lockstep_stack,
)

from auvstack import messages
from auvstack.recorder import priority_of, stop_recorder
from auvstack.vehicle import load_vehicle
from controller_node.controllers import PIDController
from evaluation.rollout import FIG3_START, rollout


def decodable(bus, channel, lcm_type):
    out = []
    for d in bus.received.get(channel, []):
        try:
            out.append(lcm_type.decode(d))
        except ValueError:
            pass  # garbage the test itself published
    return out


def applied(bus):
    return [(t, auvlcm.thruster_pwm_t.decode(d)) for t, d in bus.timed.get(
        "MOLA.THRUSTER_APPLIED", [])]


class TimedBus(Bus):
    """Bus that also keeps the arrival time of every message."""

    def __init__(self, url):
        super().__init__(url)
        self.timed: dict[str, list] = {}

    def _on(self, channel, data):
        super()._on(channel, data)
        self.timed.setdefault(channel, []).append((time.monotonic(), data))


def test_controller_killed_sim_stops_thrusters_within_watchdog(procs, lcm_url):
    procs.python("-m", "sim_node", "--noise", "off", "--lcm-url", lcm_url)
    ctrl = procs.python("-m", "controller_node", "--lcm-url", lcm_url)
    bus = TimedBus(lcm_url)
    bus.wait_for(lambda: bus.received.get("MOLA.THRUSTER_PWM"), 30, "controller up")
    bus.publish("MOLA.SIM_RESET", sim_reset_msg(FIG3_START))
    # a loaded machine is slow, not wrong: wait for the thrusters to drive, however long
    bus.wait_for(lambda: any(any(v != 1500 for v in m.pwm_us) for _, m in applied(bus)[-10:]),
                 30, "the controller driving the thrusters")
    t_kill = time.monotonic()
    os.killpg(ctrl.pid, signal.SIGKILL)
    bus.spin(1.5)
    stopped = [t for t, m in applied(bus) if t > t_kill and all(v == 1500 for v in m.pwm_us)]
    assert stopped, "thrusters never stopped"
    delay = stopped[0] - t_kill
    print(f"\nwatchdog: controller SIGKILL -> all thrusters 1500 µs after {delay:.3f} s "
          f"(watchdog 0.5 s + one 50 ms step = 0.55 s)")
    assert delay <= 0.6


def test_sensors_lost_controller_stops_then_resumes(procs, lcm_url):
    sim = procs.python("-m", "sim_node", "--noise", "off", "--lcm-url", lcm_url)
    procs.python("-m", "controller_node", "--lcm-url", lcm_url, "--nav", "dead-reckoning")
    bus = TimedBus(lcm_url)

    def status():
        s = bus.decoded("MOLA.CONTROLLER_STATUS", auvlcm.controller_status_t)
        return s[-1].state if s else None

    bus.wait_for(lambda: status() == "OK", 30, "controller OK")
    bus.publish("MOLA.SIM_RESET", sim_reset_msg((-2.0, 1.0, 5.0, 0.0, 0.0, 0.5)))
    bus.spin(1.0)
    t_kill = time.monotonic()
    os.killpg(sim.pid, signal.SIGKILL)
    bus.spin(1.5)
    stops = [t for t, d in bus.timed["MOLA.THRUSTER_PWM"] if t > t_kill and all(
        v == 1500 for v in auvlcm.thruster_pwm_t.decode(d).pwm_us)]
    assert stops and status() != "OK"
    print(f"\nstale sensors: sim killed -> controller at 1500 µs after {stops[0] - t_kill:.3f} s, "
          f"state '{status()}'")
    assert stops[0] - t_kill <= 0.5 * 2.5 + 0.1  # the IMU timeout, DVL/depth are longer
    procs.python("-m", "sim_node", "--noise", "off", "--lcm-url", lcm_url)
    bus.wait_for(lambda: status() == "OK", 30, "controller resumes by itself")


def garbage(rng: random.Random, valid: list[bytes]) -> bytes:
    kind = rng.randrange(5)
    if kind == 0:
        return rng.randbytes(rng.randrange(1, 300))
    if kind == 1:
        v = rng.choice(valid)
        return v[:rng.randrange(1, len(v))]
    if kind == 2:
        v = bytearray(rng.choice(valid))
        v[rng.randrange(8)] ^= 0xFF  # wrong fingerprint
        return bytes(v)
    if kind == 3:
        return rng.randbytes(60_000)
    return rng.choice(valid)  # a valid message of another type: the wrong channel


def test_garbage_on_every_channel_changes_nothing(procs, lcm_url):
    """10,000 malformed messages during a lockstep mission: all survive, the same metrics."""
    start_lockstep_stack(procs, lcm_url, "pid", noise="off")
    bus = Bus(lcm_url)
    steps = 1500
    t_clean = time.monotonic()
    clean = run_lockstep_episode(bus, FIG3_START, steps)
    clean_s = time.monotonic() - t_clean
    valid = {"imu": senlcm.imu_t().encode(), "odo": navlcm.odometry_light_t().encode(),
             "tick": auvlcm.sim_tick_t().encode(), "power": auvlcm.power_t().encode()}
    own_type = {"MOLA.IMU": "imu", "MOLA.SIM_STATE": "odo", "MOLA.SIM_TICK": "tick"}
    channels = ["MOLA.THRUSTER_PWM", "MOLA.SIM_RESET", "MOLA.SIM_STATE", "MOLA.SIM_TICK",
                "MOLA.GOAL", "MOLA.IMU", "MOLA.DVL", "MOLA.DEPTH"]
    rng = random.Random(0)
    blaster = lcm.LCM(lcm_url)
    bus.wait_for(lambda: True, 0.1, "")
    bus.publish("MOLA.SIM_RESET", sim_reset_msg(FIG3_START))
    bus.clear()
    sent = 0
    t_flood = time.monotonic()
    to_controller = 0
    controller_channels = {"MOLA.SIM_STATE", "MOLA.SIM_TICK", "MOLA.GOAL", "MOLA.SIM_RESET"}
    while sent < 10_000:
        for _ in range(50):
            ch = rng.choice(channels)
            to_controller += ch in controller_channels
            # A valid type on the wrong channel: never the channel's own type.
            data = garbage(rng, [v for k, v in valid.items() if own_type.get(ch) != k])
            blaster.publish(ch, data)
            sent += 1
        bus.spin(0.02)  # paced: UDP itself must not drop what we want counted
    rate = sent / (time.monotonic() - t_flood)
    # The flood must land during the flight, however fast this machine runs either.
    flown_during_flood = [t.header.timestamp for t in decodable(bus, "MOLA.SIM_TICK",
                                                                  auvlcm.sim_tick_t)]
    end_us = steps * 50_000
    # The clean run's own duration sets the wait: a loaded machine is slow, not wrong.
    bus.wait_for(lambda: any(t.header.timestamp >= end_us for t in decodable(
        bus, "MOLA.SIM_TICK", auvlcm.sim_tick_t)[-3:]), max(60.0, 4 * clean_s),
        "the mission to finish")
    dirty_s = time.monotonic() - t_flood
    by = {}
    for s in decodable(bus, "MOLA.SIM_STATE", navlcm.odometry_light_t):
        by.setdefault(s.header.timestamp, s)
    dirty = [by[k * 50_000] for k in range(steps + 1)]
    for a, b in zip(clean, dirty, strict=False):
        assert a.pose.encode() == b.pose.encode() and a.twist.encode() == b.twist.encode(), \
            "trajectory changed"
    status = decodable(bus, "MOLA.CONTROLLER_STATUS", auvlcm.controller_status_t)
    rejected = status[-1].rejected_messages
    print(f"\ngarbage: {sent} malformed messages ({rate:.0f}/s) on {len(channels)} channels; "
          f"controller "
          f"counted {rejected} rejected of the {to_controller} sent to its channels; "
          f"trajectory identical to the clean run ({dirty_s:.1f} s against {clean_s:.1f} s clean)")
    assert rejected >= 0.9 * to_controller
    steps_in_flood = len(set(flown_during_flood))
    assert steps_in_flood >= 100, f"only {steps_in_flood} control steps during the flood"
    for p in procs.procs:
        assert p.poll() is None, f"{p.args} died"


def test_bad_values_are_rejected_and_nothing_non_finite_is_published(procs, lcm_url):
    start_lockstep_stack(procs, lcm_url, "pid", noise="off")
    bus = Bus(lcm_url)
    run_lockstep_episode(bus, (1.0, 1.0, 5.0, 0.1, 0.0, 0.2), 40)
    imu = senlcm.imu_t()
    imu.orientation = [0.0, 0.0, 0.0, float("nan")]
    goal = auvlcm.goal_t()
    messages.fill_pose(goal.pose, [float("nan"), 0, 4], [0, 0, 0, 1])
    state = messages.odometry_msg([0, 0, 4], [0, 0, 0, 2.0], [0] * 6)  # non-unit quaternion
    state.header.timestamp = 10**12
    pwm = auvlcm.thruster_pwm_t()
    pwm.num_thrusters, pwm.pwm_us = 6, [1600] * 6
    for msg, ch in [(imu, "MOLA.IMU"), (goal, "MOLA.GOAL"), (state, "MOLA.SIM_STATE"),
                    (pwm, "MOLA.THRUSTER_PWM")]:
        bus.publish(ch, msg)
    bus.spin(1.0)
    for ch, t in [("MOLA.THRUSTER_PWM", auvlcm.thruster_pwm_t),
                  ("MOLA.THRUSTER_APPLIED", auvlcm.thruster_pwm_t)]:
        for m in bus.decoded(ch, t):
            assert all(1100 <= v <= 1900 for v in m.pwm_us)
    for m in bus.decoded("MOLA.POWER", auvlcm.power_t):
        assert np.all(np.isfinite(m.thruster_w)) and np.isfinite(m.energy_j)
    st = bus.decoded("MOLA.CONTROLLER_STATUS", auvlcm.controller_status_t)
    assert st[-1].rejected_messages >= 2 and np.isfinite(st[-1].position_error_m)


def test_lossy_relay_changes_nothing_and_never_deadlocks(procs, lcm_url):
    """20 % of the datagrams on every channel dropped between sim and controller: the
    lockstep run is the in-process run, bit for bit."""
    url_b = lcm_url.replace("239.255.", "239.254.")
    procs.python("-m", "sim_node", "--lockstep", "--noise", "off", "--lcm-url", lcm_url,
                 "--tick-timeout", "0.02")
    procs.python("-m", "controller_node", "--controller", "pid", "--clock", "sim",
                 "--lcm-url", url_b)
    procs.python("-c", RELAY, lcm_url, url_b)
    bus = Bus(lcm_url)
    bus.wait_for(lambda: bus.received.get("MOLA.THRUSTER_PWM"), 30, "relayed PWM")
    t0 = time.monotonic()
    states = run_lockstep_episode(bus, FIG3_START, 800, timeout=240)
    wall = time.monotonic() - t0
    lossy = np.array([[s.pose.position.x, s.pose.position.y, s.pose.position.z,
                       s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z,
                       s.pose.orientation.w] for s in states])
    v = load_vehicle("mola")
    traj = rollout(PIDController(v), np.array([FIG3_START]), v, steps=800)
    in_process = np.concatenate([traj.position[:, 0], traj.quaternion[:, 0]], axis=1)
    print(f"\nlossy relay (20 % dropped on every channel, each way): 800 steps in {wall:.1f} s;"
          f" max |LCM - in-process| = {np.abs(lossy - in_process).max():.2g}")
    np.testing.assert_array_equal(lossy, in_process)


RELAY = """
import random, sys, lcm
a, b = lcm.LCM(sys.argv[1]), lcm.LCM(sys.argv[2])
rng = random.Random(1)
def fwd(dst):
    def on(ch, data):
        if rng.random() < 0.2:
            return
        dst.publish(ch, data)
    return on
for ch in ("MOLA.SIM_TICK", "MOLA.SIM_STATE", "MOLA.IMU", "MOLA.DVL", "MOLA.DEPTH",
           "MOLA.SIM_RESET"):
    a.subscribe(ch, fwd(b)).set_queue_capacity(100000)
b.subscribe("MOLA.THRUSTER_PWM", fwd(a)).set_queue_capacity(100000)
import select
while True:
    r, _, _ = select.select([a.fileno(), b.fileno()], [], [], 0.5)
    for fd in r:
        (a if fd == a.fileno() else b).handle()
"""


#: A lockstep mission's steps for the logging test: 150 s of sim time at full lockstep
#: speed, long enough for every channel's rate and for the recorder to be descheduled.
LOGGED_MISSION_STEPS = 3_000


def _record_mission(procs, lcm_url, log):
    """One LOGGED_MISSION_STEPS lockstep mission recorded by the product's recorder; returns
    (recorder priority, wall seconds, messages logged, missing sequence numbers per
    channel)."""
    logger = procs.record(lcm_url, log)
    priority = priority_of(logger.pid)
    start_lockstep_stack(procs, lcm_url, "pid", noise="on")
    bus = Bus(lcm_url)
    t0 = time.monotonic()
    run_lockstep_episode(bus, FIG3_START, LOGGED_MISSION_STEPS, timeout=600)
    wall = time.monotonic() - t0
    time.sleep(1.0)  # more than the logger's 100 ms flush interval
    stop_recorder(logger)
    procs.stop_all()
    types = {t._get_packed_fingerprint(): t for t in (
        navlcm.odometry_light_t, auvlcm.sim_tick_t, auvlcm.thruster_pwm_t, auvlcm.power_t,
        auvlcm.controller_status_t, senlcm.imu_t, senlcm.dvl_t, senlcm.depth_t,
        auvlcm.sim_reset_t)}
    seqs: dict[str, list[int]] = {}
    total = 0
    for ev in lcm.EventLog(str(log), "r"):
        total += 1
        t = types.get(ev.data[:8])  # an LCM message starts with its type's fingerprint
        if t is not None:
            seqs.setdefault(ev.channel, []).append(t.decode(ev.data).header.sequence)
    # Missing sequence numbers per channel. A repeat is not a loss: the controller
    # re-sends its identical answer (same sequence) when lockstep re-publishes a tick.
    gaps = {ch: int(max(s) - min(s) + 1 - len(set(s))) for ch, s in seqs.items() if s}
    print(f"\nlogging: {LOGGED_MISSION_STEPS} lockstep steps in {wall:.1f} s, {total} messages "
          f"logged ({total / wall:.0f} msg/s) by lcm-logger at {priority} priority; "
          f"missing sequence numbers per channel: {gaps}")
    return priority, wall, total, gaps


def test_logger_keeps_every_message_of_a_lockstep_mission(procs, tmp_path):
    # lcm-logger's one subscription has LCM's 30-message queue: at this rate it drops
    # messages whenever it is descheduled for ~7 ms, which the recorder prevents by
    # running it at real-time priority (auvstack.recorder; CI runs as root). On a 2-core VM
    # a real-time thread is still stalled for 5-9 ms a few times a minute while other
    # work keeps both cores busy (auvstack.recorder's docstring): one rerun is allowed
    # for that, and both results are printed; a systematic loss fails both.
    for attempt in (1, 2):
        url = fresh_lcm_url()
        priority, wall, total, gaps = _record_mission(
            procs, url, tmp_path / f"mission_{attempt}.lcmlog")
        assert priority.startswith("SCHED_FIFO"), f"recorder ran at {priority} priority"
        assert total > 8 * LOGGED_MISSION_STEPS  # every channel, each at its rate
        if sum(gaps.values()) == 0:
            break
    assert sum(gaps.values()) == 0, gaps
