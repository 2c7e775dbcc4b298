"""sim_node's LCM shell: decode -> validate -> Simulator -> encode (INTERFACE.md).

Wall clock: integrates in real time at 20 Hz with the newest valid PWM; the watchdog
drops every thruster to 1500 µs when no valid PWM arrived for ``--watchdog`` seconds.
Lockstep: for step k publishes the sensors due at t_k, SIM_STATE, SIM_TICK; waits for
the THRUSTER_PWM stamped t_k; applies it; integrates to t_k + 50 ms. A lost message
cannot deadlock the loop, nor change the run: every ``--tick-timeout`` seconds without
the PWM, sim_node re-publishes everything of step k (the same bytes: sensors, SIM_STATE,
SIM_TICK), and controller_node answers tick k only with the inputs stamped t_k.
"""

from __future__ import annotations

import time

import auvlcm
import numpy as np

from auvstack import CONTROL_PERIOD_S, auth, lcmio, messages
from auvstack.t200 import PWM_STOP
from sim_node.simulator import Simulator

PROG = "sim_node"
# Lockstep: how long to poll for the PWM before blocking (lcmio.handle_soon).
LOCKSTEP_SPIN_S = 0.002


class SimNode:
    def __init__(self, sim: Simulator, lc, prefix: str, watchdog_s: float = 0.5,
                 tick_timeout_s: float = 0.1, initial_pose=None,
                 verifier: auth.Verifier | None = None):
        self.sim = sim
        self.lc = lc
        self.ch = lcmio.Channels(prefix)
        self.stamper = lcmio.Stamper()
        self.rejects = lcmio.RejectLog(PROG)
        self.watchdog_s = watchdog_s
        self.tick_timeout_s = tick_timeout_s
        self.n = sim.vehicle.num_thrusters
        self.clamped = 0
        self.latest_pwm: np.ndarray | None = None
        self.latest_pwm_stamp: int | None = None
        self.latest_pwm_wall = -np.inf
        self.pending_reset = None
        self.step_messages: list[tuple[str, bytes]] = []  # lockstep: what step k published
        self.recording_step = False
        self.republished_steps = 0
        self.running = True
        subs = lcmio.SafeSubscriber(lc, self.rejects)
        auth.subscribe_command(subs, self.ch.THRUSTER_PWM, auvlcm.thruster_pwm_t, self._on_pwm,
                               verifier)
        auth.subscribe_command(subs, self.ch.SIM_RESET, auvlcm.sim_reset_t, self._on_reset,
                               verifier)
        if initial_pose is not None:
            sim.reset(*initial_pose)

    # --- handlers: validate, store; no physics here ------------------------------------
    def _on_pwm(self, msg):
        try:
            pwm, out_of_range = messages.pwm_from_msg(msg, self.n)
        except messages.BadMessage as err:
            return str(err)
        self.clamped += out_of_range
        self.latest_pwm = pwm
        self.latest_pwm_stamp = msg.header.timestamp
        self.latest_pwm_wall = time.monotonic()
        return None

    def _on_reset(self, msg):
        try:
            self.pending_reset = messages.sim_reset_from_msg(msg)
        except messages.BadMessage as err:
            return str(err)
        return None

    # --- publishing ----------------------------------------------------------------------
    def _publish(self, channel: str, msg, stamp_us: int, frame: str = "") -> None:
        self.stamper.stamp(msg, channel, stamp_us, frame)
        data = msg.encode()
        self.lc.publish(channel, data)
        if self.recording_step:
            self.step_messages.append((channel, data))

    def republish_step(self) -> None:
        """Lockstep: publish step k's messages again, byte for byte (a lost one must
        neither deadlock the loop nor make the controller answer from older data)."""
        for channel, data in self.step_messages:
            self.lc.publish(channel, data)
        self.republished_steps += 1

    def publish_observations(self, stamp_us: int) -> None:
        """Sensors due at this step, then the ground truth SIM_STATE."""
        r = self.sim.read_sensors()
        if r.dvl is not None:
            self._publish(self.ch.DVL, messages.dvl_msg(r.dvl.btv[0], r.dvl.range[0],
                                                        r.dvl.altitude[0], stamp_us),
                          stamp_us, "dvl")
        if r.imu is not None:
            self._publish(self.ch.IMU, messages.imu_msg(r.imu.orientation[0], r.imu.ang_rate[0],
                                                        r.imu.specific_force[0]), stamp_us, "imu")
        if r.depth is not None:
            self._publish(self.ch.DEPTH, messages.depth_msg(r.depth.depth[0],
                                                            r.depth.pressure_mbar[0]),
                          stamp_us, "depth")
        s = self.sim.state
        self._publish(self.ch.SIM_STATE, messages.odometry_msg(s.position[0], s.quaternion[0],
                                                               s.nu[0]), stamp_us, "ned")

    def publish_tick(self, stamp_us: int) -> None:
        tick = auvlcm.sim_tick_t()
        tick.step = self.sim.step_index
        self._publish(self.ch.SIM_TICK, tick, stamp_us)

    def apply(self, pwm: np.ndarray, stamp_us: int) -> None:
        self._publish(self.ch.THRUSTER_APPLIED, messages.pwm_msg(pwm), stamp_us)
        self.sim.advance(pwm)

    def _take_reset(self) -> bool:
        if self.pending_reset is None:
            return False
        p, q, nu, seed = self.pending_reset
        self.pending_reset = None
        self.sim.reset(p, q, nu, seed)
        self.latest_pwm = None
        self.latest_pwm_stamp = None
        return True

    # --- loops -------------------------------------------------------------------------
    def run_lockstep(self, max_steps: int | None = None) -> None:
        # Idle at step 0 until the first SIM_RESET or for 1 s (INTERFACE.md).
        deadline = time.monotonic() + 1.0
        while self.running and self.pending_reset is None and time.monotonic() < deadline:
            lcmio.handle(self.lc, max(1, (deadline - time.monotonic()) * 1000))
        steps = 0
        while self.running and (max_steps is None or steps < max_steps):
            self._take_reset()
            t_k = self.sim.time_us
            self.step_messages, self.recording_step = [], True
            self.publish_observations(t_k)
            self.publish_tick(t_k)
            self.recording_step = False
            last_tick = time.monotonic()
            reset = False
            while self.running:
                if self.pending_reset is not None:
                    reset = True
                    break
                if self.latest_pwm is not None and self.latest_pwm_stamp == t_k:
                    break
                remaining = self.tick_timeout_s - (time.monotonic() - last_tick)
                if remaining <= 0:
                    self.republish_step()  # a lost message must not deadlock the loop
                    last_tick = time.monotonic()
                    continue
                lcmio.handle_soon(self.lc, LOCKSTEP_SPIN_S, max(1, remaining * 1000))
            if reset or not self.running:
                continue
            self.apply(self.latest_pwm, t_k)
            steps += 1

    def run_wall(self, max_steps: int | None = None) -> None:
        period = CONTROL_PERIOD_S
        next_t = time.monotonic()
        steps = 0
        while self.running and (max_steps is None or steps < max_steps):
            now = time.monotonic()
            while now < next_t:
                lcmio.handle(self.lc, max(1, (next_t - now) * 1000))
                now = time.monotonic()
            next_t += period
            if now - next_t > 1.0:  # fell far behind (suspended): do not catch up in a burst
                next_t = now + period
            self._take_reset()
            stamp = lcmio.now_us()
            self.publish_observations(stamp)
            fresh = self.latest_pwm is not None and now - self.latest_pwm_wall <= self.watchdog_s
            pwm = self.latest_pwm if fresh else np.full(self.n, float(PWM_STOP))
            self.apply(pwm, stamp)
            steps += 1
