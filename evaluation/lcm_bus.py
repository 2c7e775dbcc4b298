"""A client's view of the bus: publish, collect, and fly lockstep episodes over LCM.

Used by ``make eval-lcm``, the benchmarks and the integration tests.
"""

from __future__ import annotations

import time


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
        """Handle what arrives for ``seconds``, and not a wait longer (spin(0.002) lasts
        2 ms, not one 20 ms wait)."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            self.lc.handle_timeout(max(1, min(20, int(left * 1000))))

    def drain(self, wait_ms: int = 20, most: int = 10_000) -> None:
        """Handle everything already queued (after waiting up to ``wait_ms`` for the first)."""
        if self.lc.handle_timeout(wait_ms) <= 0:
            return
        for _ in range(most):
            if self.lc.handle_timeout(0) <= 0:
                return

    def wait_for(self, predicate, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            # The predicate runs once per backlog, not once per message: a predicate that
            # decodes what arrived would otherwise fall behind a busy bus.
            self.drain()
            if predicate():
                return
        raise AssertionError(f"timed out after {timeout} s waiting for {what}")

    def clear(self) -> None:
        self.received.clear()

    def decoded(self, channel: str, lcm_type) -> list:
        return [lcm_type.decode(d) for d in self.received.get(channel, [])]


def sim_reset_msg(start, seed: int = 0):
    """A SIM_RESET to start = (x, y, z, roll, pitch, yaw), at rest."""
    from auvstack.rotations import euler_to_quat

    return sim_reset_pose_msg(start[:3], euler_to_quat(*start[3:]), seed)


def sim_reset_pose_msg(position, quaternion, seed: int = 0):
    """A SIM_RESET to ``position`` (NED) and ``quaternion`` (x, y, z, w), at rest."""
    import auvlcm

    from auvstack import messages

    m = auvlcm.sim_reset_t()
    messages.fill_pose(m.pose, position, quaternion)
    m.seed = seed
    return m


def goal_msg(position, quaternion):
    """A GOAL at ``position`` (NED) with attitude ``quaternion`` (x, y, z, w)."""
    import auvlcm

    from auvstack import messages

    m = auvlcm.goal_t()
    messages.fill_pose(m.pose, position, quaternion)
    return m


def run_lockstep_episode(bus: Bus, start, steps: int, seed: int = 0, timeout: float = 60.0,
                         goal=None):
    """Reset to ``start`` once the stack answers ticks; return SIM_STATE msgs of steps 0..steps.

    ``start`` is (x, y, z, roll, pitch, yaw) or a SIM_RESET message; ``goal``, when given,
    is a GOAL message published just before the reset (the controller takes it first).

    The simulator keeps stepping after an episode, so messages of the previous run are
    still arriving after the reset: the new run begins at the last tick of step 0.
    """
    import auvlcm
    from compas_lcmtypes import navlcm

    def past_step_0():
        # A reset that reaches sim_node while it waits at step 0 could meet the old run's
        # PWM stamped 0 still in flight (same stamp as the new step 0): reset later.
        for d in reversed(bus.received.get("MOLA.SIM_TICK", [])[-5:]):
            try:
                return auvlcm.sim_tick_t.decode(d).step >= 2
            except ValueError:
                continue
        return False

    bus.wait_for(past_step_0, 30, "the lockstep stack to run (a tick past step 1)")
    if goal is not None:
        bus.publish("MOLA.GOAL", goal)
    reset = start if hasattr(start, "pose") else sim_reset_msg(start, seed)
    bus.publish("MOLA.SIM_RESET", reset)
    bus.clear()
    end_us = steps * 50_000

    progress = {"seen": 0, "started": False, "done": False}

    def done():
        # Incremental: decode only the ticks that arrived since the last call.
        received = bus.received.get("MOLA.SIM_TICK", [])
        for d in received[progress["seen"]:]:
            try:
                m = auvlcm.sim_tick_t.decode(d)
            except ValueError:
                continue  # a test may publish garbage on this channel
            if m.step == 0:
                progress["started"], progress["done"] = True, False
            elif progress["started"] and m.header.timestamp >= end_us:
                progress["done"] = True
        progress["seen"] = len(received)
        return progress["done"]

    bus.wait_for(done, timeout, f"{steps} lockstep steps")
    states = []
    for d in bus.received.get("MOLA.SIM_STATE", []):
        try:
            states.append(navlcm.odometry_light_t.decode(d))
        except ValueError:
            pass
    first = max(i for i, s in enumerate(states) if s.header.timestamp == 0)
    by_stamp = {}
    for s in states[first:]:
        by_stamp.setdefault(s.header.timestamp, s)
    return [by_stamp[k * 50_000] for k in range(steps + 1)]
