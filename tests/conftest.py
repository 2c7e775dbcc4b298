"""Shared fixtures: a private LCM URL per test and real child processes."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PYTHON = sys.executable


@pytest.fixture
def lcm_url() -> str:
    """A multicast URL of this test's own (random group and port, ttl 0)."""
    group = f"239.255.{random.randint(1, 254)}.{random.randint(1, 254)}"
    # A large receive buffer: the test process may be descheduled while a lockstep run
    # publishes thousands of messages per second.
    return f"udpm://{group}:{random.randint(20000, 60000)}?ttl=0&recv_buf_size=4194304"


class Procs:
    """Starts node processes and makes sure none outlives the test."""

    def __init__(self):
        self.procs: list[subprocess.Popen] = []

    def start(self, *args: str, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw):
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        env.update(kw.pop("env", {}))
        p = subprocess.Popen([*args], stdout=stdout, stderr=stderr, cwd=kw.pop("cwd", ROOT),
                             env=env, text=True, start_new_session=True, **kw)
        self.procs.append(p)
        return p

    def python(self, *args: str, **kw):
        return self.start(PYTHON, *args, **kw)

    def stop_all(self):
        for p in self.procs:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + 5
        for p in self.procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()


@pytest.fixture
def procs():
    p = Procs()
    yield p
    p.stop_all()


def run_cli(*args: str, timeout: float = 60, **kw) -> subprocess.CompletedProcess:
    """Run a tool to completion, capturing output."""
    return subprocess.run([PYTHON, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=kw.pop("cwd", ROOT), **kw)


class Bus:
    """The test's own LCM endpoint: publish, and collect (channel, bytes) per channel."""

    def __init__(self, url: str):
        import lcm

        self.lc = lcm.LCM(url)
        self.received: dict[str, list[bytes]] = {}
        from auvstack.lcmio import subscribe

        subscribe(self.lc, ".*", self._on)

    def _on(self, channel, data):
        self.received.setdefault(channel, []).append(data)

    def publish(self, channel: str, msg) -> None:
        self.lc.publish(channel, msg if isinstance(msg, bytes) else msg.encode())

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.lc.handle_timeout(20)

    def wait_for(self, predicate, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.lc.handle_timeout(20)
            if predicate():
                return
        raise AssertionError(f"timed out after {timeout} s waiting for {what}")

    def clear(self) -> None:
        self.received.clear()

    def decoded(self, channel: str, lcm_type) -> list:
        return [lcm_type.decode(d) for d in self.received.get(channel, [])]


def sim_reset_msg(start, seed: int = 0):
    """A SIM_RESET to start = (x, y, z, roll, pitch, yaw), at rest."""
    import auvlcm

    from auvstack import messages
    from auvstack.rotations import euler_to_quat

    m = auvlcm.sim_reset_t()
    messages.fill_pose(m.pose, start[:3], euler_to_quat(*start[3:]))
    m.seed = seed
    return m


def start_lockstep_stack(procs: Procs, url: str, controller: str = "pid", noise: str = "off",
                         extra_sim=(), extra_ctrl=(), with_power: bool = True):
    args = ("--lcm-url", url)
    sim = procs.python("-m", "sim_node", "--lockstep", "--noise", noise, *args, *extra_sim)
    ctrl = procs.python("-m", "controller_node", "--controller", controller, "--clock", "sim",
                        *args, *extra_ctrl)
    power = procs.python("-m", "power_monitor", *args) if with_power else None
    return sim, ctrl, power


def run_lockstep_episode(bus: Bus, start, steps: int, seed: int = 0, timeout: float = 60.0):
    """Reset to ``start`` once the stack answers ticks; return SIM_STATE msgs of steps 0..steps."""
    import auvlcm
    import navlcm

    bus.wait_for(lambda: bus.received.get("MOLA.THRUSTER_PWM"), 30, "a first THRUSTER_PWM")
    bus.publish("MOLA.SIM_RESET", sim_reset_msg(start, seed))
    bus.clear()
    end_us = steps * 50_000

    def done():
        ticks = bus.received.get("MOLA.SIM_TICK", [])
        return ticks and auvlcm.sim_tick_t.decode(ticks[-1]).header.timestamp >= end_us

    bus.wait_for(done, timeout, f"{steps} lockstep steps")
    states = bus.decoded("MOLA.SIM_STATE", navlcm.odometry_light_t)
    # From the reset on (the stack may have been ticking before it): step 0 .. steps.
    first = max(i for i, s in enumerate(states) if s.header.timestamp == 0)
    states = states[first:]
    by_stamp = {}
    for s in states:
        by_stamp.setdefault(s.header.timestamp, s)
    return [by_stamp[k * 50_000] for k in range(steps + 1)]
