"""make bench-sim: batched core throughput, one-vehicle speed, lockstep over LCM."""

from __future__ import annotations

import time

import auvlcm
import lcm
import numpy as np
from _util import private_url, start, stop

from auvstack import dynamics
from auvstack.lcmio import subscribe
from auvstack.vehicle import load_vehicle


def core_rate(n: int, seconds: float = 2.0) -> float:
    v = load_vehicle("mola")
    params = dynamics.make_params(v, n)
    s = dynamics.initial_state(np.tile([0, 0, 4.0], (n, 1)), np.tile([0, 0, 0, 1.0], (n, 1)))
    rng = np.random.default_rng(0)
    pwm = rng.uniform(1300, 1700, (n, 8))
    s = dynamics.step(s, pwm, params)  # compile / warm up
    k, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        s = dynamics.step(s, pwm, params)
        k += 1
    return k * n / (time.perf_counter() - t0)


def lockstep_rate(seconds: float = 5.0) -> float:
    """sim_node --lockstep with a trivial controller that answers every tick."""
    url = private_url()
    sim = start("-m", "sim_node", "--lockstep", "--noise", "off", "--lcm-url", url)
    lc = lcm.LCM(url)
    ticks = []

    def on_tick(chan, data):
        t = auvlcm.sim_tick_t.decode(data)
        m = auvlcm.thruster_pwm_t()
        m.header.timestamp = t.header.timestamp
        m.num_thrusters = 8
        m.pwm_us = [1550] * 8
        lc.publish("MOLA.THRUSTER_PWM", m.encode())
        ticks.append(time.perf_counter())

    subscribe(lc, "MOLA.SIM_TICK", on_tick)
    try:
        end = time.perf_counter() + 30
        while len(ticks) < 200 and time.perf_counter() < end:
            lc.handle_timeout(50)
        n0, t0 = len(ticks), time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            lc.handle_timeout(50)
        return (len(ticks) - n0) / (time.perf_counter() - t0)
    finally:
        stop(sim)


def main():
    print("batched core, MOLA, RK4 with 4 substeps per 50 ms control step:")
    for n in (1, 64, 1024, 4096):
        print(f"  N = {n:5d}: {core_rate(n):12,.0f} vehicle control steps/s")
    print(f"lockstep through LCM (sim_node + trivial controller): {lockstep_rate():,.0f} steps/s")


if __name__ == "__main__":
    main()
