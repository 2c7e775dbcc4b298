"""make bench-controller: sensors-in -> PWM-out latency of controller_node, p50 / p99.

The benchmark plays sim_node in lockstep: SIM_STATE then SIM_TICK; it times until the
THRUSTER_PWM stamped with that tick comes back (LCM transport included), and reads the
node's own in-process figure (loop_latency_us in CONTROLLER_STATUS).

    python bench/bench_controller.py [CONTROLLER ...] [--compensate-delay S]
                                     [--allocation least-squares|min-power]

``--compensate-delay`` runs each controller with the node's delay compensation on (its
prediction over S seconds: two steps of the vehicle model per control step);
``--allocation min-power`` runs the PID with the min-power thrust allocation.
"""

from __future__ import annotations

import sys
import time

import auvlcm
import lcm
import numpy as np
from _util import private_url, start, stop

from auvstack import messages
from auvstack.lcmio import subscribe
from auvstack.rotations import euler_to_quat


def run(controller: str, steps: int = 2000, compensate_delay: float = 0.0,
        allocation: str = "least-squares"):
    url = private_url()
    node = start("-m", "controller_node", "--controller", controller, "--clock", "sim",
                 "--compensate-delay", str(compensate_delay), "--allocation", allocation,
                 "--lcm-url", url)
    lc = lcm.LCM(url)
    replies, inner = {}, []
    subscribe(lc, "MOLA.THRUSTER_PWM", lambda c, d: replies.setdefault(
        auvlcm.thruster_pwm_t.decode(d).header.timestamp, time.perf_counter()))
    subscribe(lc, "MOLA.CONTROLLER_STATUS", lambda c, d: inner.append(
        auvlcm.controller_status_t.decode(d).loop_latency_us))
    time.sleep(2.0)
    lat = []
    q = euler_to_quat(0.3, -0.2, 0.5)
    try:
        for k in range(steps):
            stamp = (k + 1) * 50_000
            st = messages.odometry_msg([-2.0 + 0.001 * k, 1.0, 5.0], q, [0.1, 0, 0, 0, 0, 0.05])
            st.header.timestamp = stamp
            lc.publish("MOLA.SIM_STATE", st.encode())
            tick = auvlcm.sim_tick_t()
            tick.header.timestamp = stamp
            tick.step = k
            t0 = time.perf_counter()
            lc.publish("MOLA.SIM_TICK", tick.encode())
            end = t0 + 1.0
            while stamp not in replies and time.perf_counter() < end:
                lc.handle_timeout(5)
            if stamp in replies:
                lat.append((replies[stamp] - t0) * 1e6)
    finally:
        stop(node)
    lat = np.array(lat[100:])
    inner_arr = np.array(inner[100:])
    label = controller + (f" + {1e3 * compensate_delay:g} ms compensated"
                          if compensate_delay else "")
    if allocation != "least-squares":
        label += f" ({allocation})"
    print(f"{label:7s}: tick -> PWM over LCM p50 {np.percentile(lat, 50):6.0f} µs, "
          f"p99 {np.percentile(lat, 99):6.0f} µs; in-node step p50 "
          f"{np.percentile(inner_arr, 50):5.0f} µs, p99 {np.percentile(inner_arr, 99):5.0f} µs "
          f"({len(lat)} steps)")


if __name__ == "__main__":
    args = sys.argv[1:]

    def pop_option(flag: str, default: str) -> str:
        """The value after ``flag`` (removed from args with it), or ``default``."""
        if flag not in args:
            return default
        i = args.index(flag)
        value = args[i + 1]
        del args[i:i + 2]
        return value

    delay = float(pop_option("--compensate-delay", "0"))
    allocation = pop_option("--allocation", "least-squares")
    for c in (args or ["pid"]):
        run(c, compensate_delay=delay, allocation=allocation)
