"""Real processes over UDP multicast (run inside a network namespace: make test ISOLATE=1)."""

from __future__ import annotations

import auvlcm
import numpy as np
import pytest
from compas_lcmtypes import navlcm, senlcm
from conftest import Bus, run_lockstep_episode, sim_reset_msg, start_lockstep_stack

from auvstack.rotations import attitude_error
from auvstack.vehicle import load_vehicle
from controller_node.controllers import PIDController
from evaluation.rollout import FIG3_START, rollout

GOAL = np.array([0.0, 0.0, 4.0])


def positions(states):
    p = np.array([[s.pose.position.x, s.pose.position.y, s.pose.position.z] for s in states])
    q = np.array([[s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z,
                   s.pose.orientation.w] for s in states])
    return p, q


def test_pid_settles_from_fig3_start_over_lcm_and_equals_in_process(procs, lcm_url):
    start_lockstep_stack(procs, lcm_url, "pid", noise="off")
    bus = Bus(lcm_url)
    states = run_lockstep_episode(bus, FIG3_START, 800)
    p, q = positions(states)
    e_final = np.linalg.norm(p[-1] - GOAL)
    th_final = np.linalg.norm(attitude_error(q[-1:], np.array([[0, 0, 0, 1.0]]))[0])
    assert e_final < 0.3 and th_final < 0.2
    # The middleware path and the in-process path are the same system.
    v = load_vehicle("mola")
    traj = rollout(PIDController(v), np.array([FIG3_START]), v, steps=800)
    np.testing.assert_allclose(p, traj.position[:, 0], rtol=0, atol=1e-9)
    power = bus.decoded("MOLA.POWER", auvlcm.power_t)
    assert power and power[-1].energy_j > 0


def test_same_seed_gives_a_bitwise_identical_state_stream(procs, lcm_url):
    """Noise on, seed fixed, the same PWM sequence: SIM_STATE and sensors repeat exactly."""
    streams = []
    for run in range(2):
        port = lcm_url.split(":")[-1].split("?")[0]
        url = lcm_url.replace(f":{port}?", f":{41000 + run}?")
        sim = procs.python("-m", "sim_node", "--lockstep", "--noise", "on", "--seed", "7",
                           "--lcm-url", url)
        bus = Bus(url)
        def on_tick(chan, data, bus=bus):
            t = auvlcm.sim_tick_t.decode(data)
            m = auvlcm.thruster_pwm_t()
            m.header.timestamp = t.header.timestamp
            m.num_thrusters = 8
            k = int(t.step)
            m.pwm_us = [int(1500 + 300 * np.sin(0.05 * k + j)) for j in range(8)]
            bus.lc.publish("MOLA.THRUSTER_PWM", m.encode())

        from auvstack.lcmio import subscribe

        subscribe(bus.lc, "MOLA.SIM_TICK", on_tick)
        def past_step_1(b=bus):
            ticks = b.received.get("MOLA.SIM_TICK", [])
            return bool(ticks) and auvlcm.sim_tick_t.decode(ticks[-1]).step >= 2

        bus.wait_for(past_step_1, 30, "sim_node ticking")  # up (numba cache may be cold)
        bus.publish("MOLA.SIM_RESET", sim_reset_msg(FIG3_START, seed=3))
        bus.clear()
        bus.wait_for(lambda b=bus: len(b.received.get("MOLA.SIM_STATE", [])) > 200, 30,
                     "200 steps")
        stream = {}
        for ch, lcm_type in (("MOLA.SIM_STATE", navlcm.odometry_light_t),
                             ("MOLA.IMU", senlcm.imu_t), ("MOLA.DVL", senlcm.dvl_t),
                             ("MOLA.DEPTH", senlcm.depth_t)):
            data = bus.received[ch]
            stamps = [lcm_type.decode(d).header.timestamp for d in data]
            first = max(i for i, t in enumerate(stamps) if t == 0)  # the reset's step 0
            # sequence numbers differ between runs only if a run published more before
            # the reset: compare everything after the header's sequence field.
            stream[ch] = [d[8 + 4:] for d in data[first:first + 8]]
        streams.append(stream)
        sim.terminate()
        sim.wait(5)
    for ch in streams[0]:
        assert streams[0][ch] == streams[1][ch], ch


def test_eval_lcm_equals_in_process_on_a_small_subset(tmp_path):
    """The evaluation protocol through sim_node, controller_node, power_monitor, lcm-logger."""
    from evaluation import lcm_eval

    rc = lcm_eval.main(["--controllers", "pid", "--episodes", "1", "--out", str(tmp_path)])
    assert rc == 0
    import json

    rep = json.loads((tmp_path / "eval_lcm.json").read_text())
    assert rep["pid"]["max_abs_difference"] <= 1e-9


BURN = "while True: pass"


def test_eval_lcm_stays_exact_while_other_work_keeps_both_cores_busy(procs, tmp_path):
    """Descheduled processes drop datagrams (full receive buffers): lockstep waits, and
    the run stays the in-process one."""
    import json
    import os

    from evaluation import lcm_eval

    # the stack itself keeps one core busy in lockstep: the burners take the others
    for _ in range(max(1, (os.cpu_count() or 2) - 1)):
        procs.python("-c", BURN)
    # one policy episode: the drops come from the busy cores, not from what flies
    rc = lcm_eval.main(["--controllers", "tqc-hp", "--episodes", "1", "--out", str(tmp_path)])
    rep = json.loads((tmp_path / "eval_lcm.json").read_text())
    print(f"\nbusy cores: max |LCM - in-process| tqc-hp "
          f"{rep['tqc-hp']['max_abs_difference']:.2g}; "
          f"{rep['tqc-hp']['steps_per_second']:.0f} lockstep steps/s")
    assert rc == 0
    assert max(r["max_abs_difference"] for r in rep.values()) <= 1e-9


@pytest.mark.realtime
def test_wall_clock_controller_locks_its_timer_to_the_samples(procs, lcm_url):
    """--clock wall: the own 20 Hz timer pulls its phase to 10 ms after SIM_STATE
    arrives, so every control step reads a new sample (controller_node.node)."""
    import time

    from auvstack import messages

    procs.python("-m", "controller_node", "--controller", "pid", "--clock", "wall",
                 "--lcm-url", lcm_url)
    bus = Bus(lcm_url)
    pwm_times: list[float] = []
    bus.lc.subscribe("MOLA.THRUSTER_PWM", lambda ch, data: pwm_times.append(time.monotonic()))
    state_times: list[float] = []
    seq = 0
    next_t = time.monotonic() + 0.013  # an arbitrary phase against the controller's timer
    end = next_t + 6.0
    while time.monotonic() < end:
        while (left := next_t - time.monotonic()) > 0:
            bus.lc.handle_timeout(max(1, int(left * 1000)))
        m = messages.odometry_msg(np.array([1.0, 0, 4]), np.array([0, 0, 0, 1.0]), np.zeros(6))
        m.header.sequence, m.header.timestamp = seq, int(time.time() * 1e6)
        seq += 1
        bus.publish("MOLA.SIM_STATE", m)
        state_times.append(time.monotonic())
        next_t += 0.05
    lags = []
    for t in pwm_times:
        if t > state_times[-1] - 2.0 and t <= state_times[-1]:  # the last 2 s: locked
            lags.append(t - max(s for s in state_times if s <= t))
    p90 = float(np.percentile(lags, 90))
    print(f"\nwall clock: PWM {1e3 * np.median(lags):.1f} ms after SIM_STATE (median, "
          f"{len(lags)} steps), 90th percentile {1e3 * p90:.1f} ms, max {1e3 * max(lags):.1f} ms")
    assert len(lags) >= 35
    assert 0.004 < np.median(lags) < 0.02 and p90 < 0.025


def test_lockstep_with_an_actuation_delay_equals_the_in_process_protocol(procs, lcm_url):
    """--actuation-delay and jitter: the delayed run, over LCM and in-process, bit for bit."""
    from evaluation.rollout import Latency

    start_lockstep_stack(procs, lcm_url, "tqc-hp", noise="off",
                         extra_sim=("--actuation-delay", "0.025", "--actuation-jitter", "0.01"))
    bus = Bus(lcm_url)
    p, _ = positions(run_lockstep_episode(bus, FIG3_START, 400, seed=3))
    v = load_vehicle("mola")
    from controller_node.controllers import load_controller

    delayed = rollout(load_controller("tqc-hp", v), np.array([FIG3_START]), v, steps=400,
                      latency=Latency(0.025, 0.01, seed=3))
    np.testing.assert_array_equal(p, delayed.position[:, 0])
    plain = rollout(load_controller("tqc-hp", v), np.array([FIG3_START]), v, steps=400)
    assert np.abs(plain.position[:, 0] - p).max() > 1e-3  # the delay changed the flight


def test_a_compensating_controller_over_lcm_flies_the_in_process_compensated_run(procs,
                                                                               lcm_url):
    """controller_node --compensate-delay under sim_node's --actuation-delay: bit for bit
    the in-process rollout of the same DelayCompensated controller."""
    from controller_node.controllers import load_controller
    from controller_node.delay_compensation import DelayCompensated
    from evaluation.rollout import Latency

    start_lockstep_stack(procs, lcm_url, "tqc-hp-robust", noise="off",
                         extra_sim=("--actuation-delay", "0.04", "--actuation-jitter", "0.01"),
                         extra_ctrl=("--compensate-delay", "0.045"))
    bus = Bus(lcm_url)
    p, _ = positions(run_lockstep_episode(bus, FIG3_START, 300, seed=5))
    v = load_vehicle("mola")
    compensated = DelayCompensated(load_controller("tqc-hp-robust", v), v, 0.045)
    expected = rollout(compensated, np.array([FIG3_START]), v, steps=300,
                       latency=Latency(0.04, 0.01, seed=5))
    np.testing.assert_array_equal(p, expected.position[:, 0])


def test_the_min_power_pid_over_lcm_flies_the_in_process_run_on_fewer_watts(procs, lcm_url):
    """controller_node --allocation min-power in lockstep: bit for bit the in-process
    rollout of the same controller, and on fewer watts than least squares."""
    from controller_node.controllers import load_controller
    from power_monitor.model import PowerModel

    start_lockstep_stack(procs, lcm_url, "pid", noise="off",
                         extra_ctrl=("--allocation", "min-power"))
    bus = Bus(lcm_url)
    p, _ = positions(run_lockstep_episode(bus, FIG3_START, 200, seed=2))
    v = load_vehicle("mola")
    runs = {a: rollout(load_controller("pid", v, allocation=a), np.array([FIG3_START]), v,
                       steps=200) for a in ("min-power", "least-squares")}
    np.testing.assert_array_equal(p, runs["min-power"].position[:, 0])
    watts = {a: PowerModel(v.supply_voltage).watts(r.pwm).sum() for a, r in runs.items()}
    assert watts["min-power"] < 0.98 * watts["least-squares"]
