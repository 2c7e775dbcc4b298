"""controller_node's LCM shell: sensors (or SIM_STATE) -> navigation -> controller -> PWM.

Clocks: ``wall`` runs its own 20 Hz timer and stamps epoch time; ``sim`` runs one
control step per SIM_TICK and stamps the PWM with that tick's timestamp. In ``sim``
the node answers tick k only once it holds the navigation input stamped t_k (SIM_STATE,
or the sensors due at step k); until then it waits, and sim_node re-publishes the step.
So a lost datagram delays a lockstep run but never changes it: the trajectory is the
in-process one, bit for bit. A repeated tick gets the same PWM again. An input still
missing when the tick has come ``SILENT_AFTER_TICK_COPIES`` times is a silent sensor,
not a lost datagram (a lost one comes with a re-published copy): the node answers without
it, waits for it again only once it reports, and so goes ``STALE_<INPUT>`` at its limit
as on the wall clock instead of holding the simulation at the silent step.

States (``CONTROLLER_STATUS.state``, :class:`NodeState`): ``OK``; ``NO_DATA``,
``STALE_<INPUT>`` or ``BAD_<INPUT>`` while navigation is unusable; ``CONTROLLER_NONFINITE``;
``GOAL_REFUSED`` after a GOAL outside the workspace, or not level for a policy, until
the next accepted goal (the node keeps flying to the previous goal meanwhile); ``ABORT``
while it flies an abort; ``DEGRADED`` for ``OK`` while HEALTH is silent. The state
string is the name, then ``": "`` and the reason where there is one.

Failsafe: the controller commands 1500 µs on every thruster and reports a non-OK
``state`` when its navigation data is missing, stale (older than ``stale_s`` in the
node's clock) or was rejected as non-finite / out of range; it recovers by itself at
the next good data. It never publishes a PWM outside 1100-1900 µs.

Abort (:mod:`controller_node.abort`): on an ABORT (health_monitor's; signed with a key),
whatever it was flying, it flies the vehicle's tuned PID to the surface above where it
is, level at its heading, or with navigation lost the vehicle file's ``abort`` PWM; the
state is ``ABORT: ...`` and GOALs are ignored until a HEALTH_RESET (signed with a key),
after which it holds where it is. Once a HEALTH has arrived, none for longer than
``health_timeout_s`` (the monitor gone) makes an ``OK`` state ``DEGRADED: ...``, said in
one line, and it flies on.
"""

from __future__ import annotations

import enum
import sys
import time

import auvlcm
import numpy as np
from compas_lcmtypes import navlcm, senlcm

from auvstack import CONTROL_PERIOD_S, DEFAULT_GOAL_POSITION, auth, lcmio, messages
from auvstack.errors import ConfigError
from auvstack.t200 import PWM_MAX, PWM_MIN, PWM_STOP
from auvstack.vehicle import LOST_NAVIGATION_NEUTRAL, due
from auvstack.workspace import Workspace, level_refusal
from controller_node import task
from controller_node.abort import (
    HEALTH_STATES,
    AbortOrder,
    HealthHeartbeat,
    hold_goal,
    surface_goal,
)
from controller_node.navigation import DeadReckoning

PROG = "controller_node"
#: Sim clock: how many copies of a tick (the first and sim_node's re-publications, one per
#: ``--tick-timeout``) may come without an input due at it before the input counts as
#: silent. Each copy re-sends the input too, so with a fraction f of datagrams lost a
#: present input is taken for silent with probability f**10 (1e-7 per step at f = 0.2,
#: the lossy-relay test's rate); a silence costs 10 copies (1 s at the default 0.1 s).
SILENT_AFTER_TICK_COPIES = 10


class NodeState(enum.Enum):
    """The first word of CONTROLLER_STATUS.state (module docstring)."""

    OK = "OK"
    NO_DATA = "NO_DATA"
    STALE = "STALE"
    BAD = "BAD"
    CONTROLLER_NONFINITE = "CONTROLLER_NONFINITE"
    GOAL_REFUSED = "GOAL_REFUSED"
    ABORT = "ABORT"
    DEGRADED = "DEGRADED"


def state_text(state: NodeState, detail: str = "", input_name: str = "") -> str:
    """CONTROLLER_STATUS.state: ``STALE_IMU: 0.61 s old``, ``OK``, ..."""
    name = f"{state.value}_{input_name.upper()}" if input_name else state.value
    return f"{name}: {detail}" if detail else name

# Wall clock: step this long after a navigation sample arrives (PWM still reaches the
# simulator or ESC bridge well before its next 50 ms step), locking at this rate.
WALL_PHASE_OFFSET_S = 0.010
WALL_PHASE_GAIN = 0.3


class ControllerNode:
    def __init__(self, controller, vehicle, lc, prefix: str, clock: str = "wall",
                 nav: str = "ground-truth", stale_s: float = 0.5, initial_fix=(0, 0, 0),
                 controller_name: str = "pid", workspace: Workspace | None = None,
                 auth_key: bytes | None = None, abort_controller=None,
                 health_timeout_s: float = 3.0, stream=None):
        """``abort_controller``: what flies an ABORT with navigation (default: the
        vehicle's tuned PID); ``stream``: where the one-line notices go (stderr)."""
        if vehicle.abort is None:
            raise ConfigError("no abort block (abort.lost_navigation: neutral or ascend): "
                              "controller_node flies it on an ABORT", source=vehicle.source)
        if abort_controller is None:
            from controller_node.controllers import PIDController

            abort_controller = PIDController(vehicle)
        self.controller = controller
        self.controller_name = controller_name
        self.vehicle = vehicle
        self.lc = lc
        self.ch = lcmio.Channels(prefix)
        self.clock = clock
        self.nav_mode = nav
        self.stale_us = int(stale_s * 1e6)
        self.stamper = lcmio.Stamper()
        self.rejects = lcmio.RejectLog(PROG)
        self.n = vehicle.num_thrusters
        self.goal_position = np.array(DEFAULT_GOAL_POSITION, dtype=float)
        self.goal_quaternion = task.GOAL_QUATERNION.copy()
        self.workspace = workspace or Workspace()
        self.goal_refusal: str | None = None  # why the newest GOAL was refused
        self.running = True
        self.state = state_text(NodeState.NO_DATA)
        self.latency_us = 0
        self.last_error = (float("nan"), float("nan"))
        # Navigation inputs: the newest good sample of each, with its timestamp (µs).
        self.truth = None  # (p, q, nu)
        self.stamps: dict[str, int] = {}
        self.arrived: dict[str, int] = {}  # newest stamp per input, good or rejected
        self.bad: dict[str, str] = {}
        self.pending_tick: int | None = None  # sim clock: a tick waiting for its inputs
        self.tick_copies = 0  # how many copies of the pending tick arrived
        self.silent: set[str] = set()  # sim clock: inputs not waited for until they report
        self.fixes = 0  # POSITION_FIX messages taken
        self.dr = DeadReckoning(vehicle.sensors.dvl["position"], vehicle.g,
                                np.asarray(initial_fix, dtype=float)[None])
        self.dvl_fresh = False
        self.sample_arrival: float | None = None  # monotonic time of the newest nav sample
        self.awaiting_first_tick = False
        self.last_tick_stamp: int | None = None
        self.last_pwm_msg = None  # the newest THRUSTER_PWM, for a repeated tick
        self.abort_controller = abort_controller
        self.abort: AbortOrder | None = None  # the ABORT being flown
        self.hold_pending = False  # after a HEALTH_RESET: hold where the next nav says
        self.ignored_goals = 0
        self.health = HealthHeartbeat(health_timeout_s)
        self.health_silent = False
        self.stream = stream
        # With a key: GOAL and SIM_RESET must be signed, and our PWM is (auvstack.auth).
        self.signer = auth.Signer(auth_key) if auth_key else None
        controller.reset(1)
        self._subscribe(auth.Verifier(auth_key) if auth_key else None)

    def _subscribe(self, verifier) -> None:
        """Navigation inputs by ``nav``, the (signed, with a key) commands, HEALTH, and on
        the sim clock its ticks."""
        subs = lcmio.SafeSubscriber(self.lc, self.rejects)
        if self.nav_mode == "ground-truth":
            subs.subscribe(self.ch.SIM_STATE, navlcm.odometry_light_t, self._on_truth)
        else:
            subs.subscribe(self.ch.IMU, senlcm.imu_t, self._on_imu)
            subs.subscribe(self.ch.DVL, senlcm.dvl_t, self._on_dvl)
            subs.subscribe(self.ch.DEPTH, senlcm.depth_t, self._on_depth)
        auth.subscribe_command(subs, self.ch.GOAL, auvlcm.goal_t, self._on_goal, verifier)
        auth.subscribe_command(subs, self.ch.SIM_RESET, auvlcm.sim_reset_t, self._on_reset,
                               verifier)
        auth.subscribe_command(subs, self.ch.POSITION_FIX, auvlcm.position_fix_t,
                               self._on_position_fix, verifier)
        auth.subscribe_command(subs, self.ch.ABORT, auvlcm.abort_t, self._on_abort, verifier)
        auth.subscribe_command(subs, self.ch.HEALTH_RESET, auvlcm.health_reset_t,
                               self._on_health_reset, verifier)
        subs.subscribe(self.ch.HEALTH, auvlcm.health_t, self._on_health)
        if self.clock == "sim":
            subs.subscribe(self.ch.SIM_TICK, auvlcm.sim_tick_t, self._on_tick)

    # --- handlers -----------------------------------------------------------------------
    def _receipt(self, msg) -> int:
        return msg.header.timestamp if self.clock == "sim" else lcmio.now_us()

    def _guard(self, name: str, msg, fn):
        """Take one navigation input: ``fn()`` validates and uses it. A sim-clock copy of
        an input already taken (sim_node re-publishing a step) is dropped, so that dead
        reckoning never integrates a sample twice."""
        receipt = self._receipt(msg)
        if self.clock == "sim" and self.arrived.get(name) == receipt:
            return None
        self.arrived[name] = receipt
        self.silent.discard(name)  # it reports again: wait for it at its steps
        try:
            fn()
        except messages.BadMessage as err:
            self.bad[name] = str(err)
            reason = str(err)
        else:
            self.bad.pop(name, None)
            self.stamps[name] = receipt
            reason = None
        self._answer_pending_tick()
        return reason

    def _on_truth(self, msg):
        def take():
            self.truth = messages.odometry_from_msg(msg)
            self.sample_arrival = time.monotonic()
        return self._guard("truth", msg, take)

    def _on_imu(self, msg):
        def take():
            q, w = messages.imu_from_msg(msg)
            self.dr.on_imu(q, w, np.asarray(msg.xyz_ddot, dtype=float))
            self.sample_arrival = time.monotonic()
        return self._guard("imu", msg, take)

    def _on_dvl(self, msg):
        def take():
            v, _alt = messages.dvl_from_msg(msg)
            self.dr.on_dvl(v)
            self.dvl_fresh = v is not None
        return self._guard("dvl", msg, take)

    def _on_depth(self, msg):
        def take():
            self.dr.on_depth(messages.depth_from_msg(msg))
        return self._guard("depth", msg, take)

    def _on_goal(self, msg):
        try:
            position, quaternion = messages.pose_from_msg(msg.pose, "goal")
        except messages.BadMessage as err:
            return str(err)
        if self.abort is not None:
            self.ignored_goals += 1  # flying the abort: only a HEALTH_RESET ends it
            return None
        refusal = self.workspace.refusal(position)
        if refusal is None and not self.controller.accepts_tilted_goals:
            refusal = level_refusal(quaternion)
        self.goal_refusal = refusal
        if refusal is None:
            self.goal_position, self.goal_quaternion = position, quaternion
        return None

    def _on_reset(self, msg):
        try:
            p, q, nu, _seed = messages.sim_reset_from_msg(msg)
        except messages.BadMessage as err:
            return str(err)
        self.controller.reset(1)
        self.abort_controller.reset(1)
        if self.abort is not None:
            self.abort.goal = None  # a new run: the surface above its start
        self.dr.fix(p[None], nu[None], q[None])
        self.truth = None
        self.stamps.clear()
        self.arrived.clear()
        self.pending_tick = None
        self.silent.clear()  # a new run: every sensor reports at its step 0
        # A tick of the old run may still be on its way: wait for step 0 of the new one.
        self.awaiting_first_tick = True
        self.last_tick_stamp = None
        return None

    def _on_position_fix(self, msg):
        """Dead reckoning: the estimated position jumps to the fix (ground truth ignores it)."""
        try:
            p = messages.point_from_msg(msg.position, "position_fix.position")
        except messages.BadMessage as err:
            return str(err)
        self.fixes += 1
        if self.nav_mode == "dead-reckoning":
            self.dr.fix_position(p[None])
        return None

    def _on_abort(self, msg):
        if self.abort is not None:
            self.abort.reasons |= int(msg.reasons)
            return None
        self.abort = AbortOrder(int(msg.reasons), " ".join(str(msg.text).split()))
        self.abort_controller.reset(1)
        self._say(f"ABORT: surfacing on {self.vehicle.name}'s PID (without navigation: "
                  f"abort.lost_navigation {self.vehicle.abort.lost_navigation}), GOALs "
                  f"ignored until a HEALTH_RESET ({self.abort.text})")
        return None

    def _on_health_reset(self, msg):
        who = str(msg.who).strip()
        if not who or "\n" in who:  # as health_monitor refuses it: both stay latched
            return "health_reset.who must name, on one line, who resets the abort"
        if self.abort is None:
            return None
        self.abort = None
        self.hold_pending = True
        self.controller.reset(1)
        self._say(f"abort cleared by HEALTH_RESET from '{who}': holding where it is")
        return None

    def _on_health(self, msg):
        if msg.state not in HEALTH_STATES:
            return f"health.state {msg.state} is not 0 (OK), 1 (DEGRADED) or 2 (ABORT)"
        self.health.beat(self._receipt(msg), time.monotonic())
        if self.health_silent:
            self.health_silent = False
            self._say("HEALTH back")
        return None

    def _say(self, line: str) -> None:
        stream = self.stream or sys.stderr
        stream.write(f"{PROG}: {line}\n")
        stream.flush()

    def _on_tick(self, msg):
        if self.awaiting_first_tick and msg.step != 0:
            return None
        self.awaiting_first_tick = False
        stamp = msg.header.timestamp
        if msg.step == 0 and self.last_tick_stamp:
            # Step 0 after a later step: a new run whose SIM_RESET we lost. Start it as
            # the reset would (the pose came with the reset; with ground truth it is not
            # needed, the step's SIM_STATE carries it).
            self.controller.reset(1)
            self.last_tick_stamp = None
            self.last_pwm_msg = None
            self.silent.clear()
        if stamp == self.last_tick_stamp and self.last_pwm_msg is not None:
            # sim_node re-publishes a tick when our PWM was lost: answer with the same
            # command again (signed anew: a signed copy would be refused as a replay);
            # stepping the controller twice would change its state.
            self.lc.publish(self.ch.THRUSTER_PWM, auth.encode_command(
                self.ch.THRUSTER_PWM, self.last_pwm_msg, self.signer))
            return None
        if stamp == self.pending_tick:
            self.tick_copies += 1  # sim_node re-published the step: an input is missing
        else:
            self.pending_tick, self.tick_copies = stamp, 1
        self._answer_pending_tick()
        return None

    def _missing_inputs(self, stamp_us: int) -> set[str]:
        """Sim clock: the navigation inputs due at the step at ``stamp_us`` that have not
        arrived (good or rejected: a rejected one is answered with the failsafe, not
        waited for)."""
        if self.nav_mode == "ground-truth":
            return set() if self.arrived.get("truth") == stamp_us else {"truth"}
        sensors = self.vehicle.sensors
        step = stamp_us // int(CONTROL_PERIOD_S * 1e6)
        rates = {"imu": sensors.imu["rate_hz"], "dvl": sensors.dvl["rate_hz"],
                 "depth": sensors.depth["rate_hz"]}
        return {name for name, rate in rates.items()
                if due(step, rate) and self.arrived.get(name) != stamp_us}

    def _answer_pending_tick(self) -> None:
        stamp = self.pending_tick
        if stamp is None or self.clock != "sim":
            return
        waiting = self._missing_inputs(stamp) - self.silent
        if waiting and self.tick_copies >= SILENT_AFTER_TICK_COPIES:
            self.silent |= waiting
            self._say(f"no {', '.join(sorted(waiting))} for the step at {stamp / 1e6:.2f} s "
                      f"in {self.tick_copies} copies of its tick: silent, answering without "
                      f"it until it reports again")
            waiting = set()
        if waiting:
            return
        self.pending_tick = None
        self.last_tick_stamp = stamp
        self.control_step(stamp, time.perf_counter())

    # --- the control step ---------------------------------------------------------------
    def _navigation(self, now_us: int):
        """((p, q, ν) or None when the data is unusable, state, state text)."""
        if self.bad:
            name, why = next(iter(self.bad.items()))
            return None, NodeState.BAD, state_text(NodeState.BAD, why, name)
        needed = {"ground-truth": {"truth": 1.0}, "dead-reckoning": {
            "imu": 1.0, "dvl": 2.5, "depth": 3.0}}[self.nav_mode]
        for name, factor in needed.items():
            stamp = self.stamps.get(name)
            if stamp is None:
                return None, NodeState.NO_DATA, state_text(NodeState.NO_DATA,
                                                           f"waiting for {name}")
            if now_us - stamp > self.stale_us * factor:
                return None, NodeState.STALE, state_text(
                    NodeState.STALE, f"{(now_us - stamp) / 1e6:.2f} s old", name)
        if self.goal_refusal is not None:
            ok = NodeState.GOAL_REFUSED, state_text(NodeState.GOAL_REFUSED, self.goal_refusal)
        else:
            ok = NodeState.OK, state_text(NodeState.OK)
        if self.nav_mode == "ground-truth":
            return (self.truth, *ok)
        self.dr.predict(now_us, self.dvl_fresh)
        self.dvl_fresh = False
        return (self.dr.estimate(), *ok)

    def _abort_command(self, nav, nav_text: str):
        """(PWM, state text) flying the ABORT: the tuned PID to the surface goal, or with
        navigation lost the vehicle file's ``abort`` PWM."""
        order, behaviour = self.abort, self.vehicle.abort
        if nav is not None:
            p, q, nu = nav
            if order.goal is None:
                order.goal = surface_goal(p, q, behaviour.surface_depth_m)
            pwm = self.abort_controller.act(p[None], q[None], nu[None], *order.goal)[0]
            if np.all(np.isfinite(pwm)):
                return pwm, state_text(NodeState.ABORT, f"surfacing to z "
                                       f"{behaviour.surface_depth_m:g} m on the PID; "
                                       f"{order.text}")
            nav_text = state_text(NodeState.CONTROLLER_NONFINITE)
        self.abort_controller.reset(1)
        how = ("thrusters stopped, the vehicle floats up" if behaviour.lost_navigation ==
               LOST_NAVIGATION_NEUTRAL else "the vehicle file's ascent PWM")
        return (behaviour.lost_navigation_pwm(self.n),
                state_text(NodeState.ABORT, f"navigation lost ({nav_text}): {how}; "
                                            f"{order.text}"))

    def _health_check(self, now_us: int, text: str) -> str:
        """``text``, or DEGRADED instead of OK while HEALTH is silent (a line when it
        falls silent)."""
        silence = self.health.silence_s(now_us, time.monotonic())
        if silence is None:
            return text
        if not self.health_silent:
            self.health_silent = True
            self._say(f"no HEALTH for {silence:.1f} s (health_monitor silent): DEGRADED, "
                      f"flying on; the ESC watchdog stays the last line")
        if text != state_text(NodeState.OK):
            return text
        return state_text(NodeState.DEGRADED, f"no HEALTH for {silence:.1f} s, flying on")

    def control_step(self, stamp_us: int, t_start: float) -> None:
        now_us = stamp_us
        nav, state, text = self._navigation(now_us)
        if nav is not None and self.hold_pending:
            self.goal_position, self.goal_quaternion = hold_goal(nav[0], nav[1])
            self.goal_refusal = None
            self.hold_pending = False
            if state is NodeState.GOAL_REFUSED:
                text = state_text(NodeState.OK)
        goal_position, goal_quaternion = self.goal_position, self.goal_quaternion
        if self.abort is not None:
            pwm, text = self._abort_command(nav, text)
            self.controller.reset(1)  # idle meanwhile: no integrator windup
            if nav is None and state is NodeState.NO_DATA:
                self.dr.restart_clock()
            if self.abort.goal is not None:
                goal_position, goal_quaternion = self.abort.goal
        elif nav is None:
            pwm = np.full(self.n, float(PWM_STOP))
            self.controller.reset(1)  # no integrator windup while stopped
            if state is NodeState.NO_DATA:
                self.dr.restart_clock()  # restart the integration when data arrives
        else:
            p, q, nu = nav
            pwm = self.controller.act(p[None], q[None], nu[None], self.goal_position,
                                      self.goal_quaternion)[0]
            if not np.all(np.isfinite(pwm)):
                pwm = np.full(self.n, float(PWM_STOP))
                text = state_text(NodeState.CONTROLLER_NONFINITE)
                self.controller.reset(1)
        text = self._health_check(now_us, text)
        pwm = np.clip(np.round(pwm), PWM_MIN, PWM_MAX)
        self.state = text
        self.last_pwm_msg = self._publish(self.ch.THRUSTER_PWM, messages.pwm_msg(pwm), stamp_us,
                                          signer=self.signer)
        self.latency_us = int((time.perf_counter() - t_start) * 1e6)
        # NAV and the status's errors come after the PWM: they are outputs for people and
        # loggers, so they stay off the sensors-in -> PWM-out path that the vehicle waits on.
        if nav is not None:
            p, q, nu = nav
            e_p, e_th = task.pose_error(p[None], q[None], goal_position, goal_quaternion)
            self.last_error = (float(np.linalg.norm(e_p)), float(np.linalg.norm(e_th)))
            self._publish(self.ch.NAV, messages.odometry_msg(p, q, nu), stamp_us, "ned")
        st = auvlcm.controller_status_t()
        st.controller = self.controller_name
        st.state = text
        st.loop_latency_us = self.latency_us
        st.rejected_messages = self.rejects.count
        st.position_error_m = messages.finite_or_zero(self.last_error[0])
        st.attitude_error_rad = messages.finite_or_zero(self.last_error[1])
        self._publish(self.ch.CONTROLLER_STATUS, st, stamp_us)

    def _publish(self, channel, msg, stamp_us, frame="", signer=None):
        """Stamp, encode (and sign, for a command with a signer), publish; returns msg."""
        self.stamper.stamp(msg, channel, stamp_us, frame)
        self.lc.publish(channel, auth.encode_command(channel, msg, signer))
        return msg

    def run(self) -> None:
        if self.clock == "sim":
            while self.running:
                lcmio.handle(self.lc, 100)
            return
        period = CONTROL_PERIOD_S
        next_t = time.monotonic()
        while self.running:
            now = time.monotonic()
            while now < next_t and self.running:
                lcmio.handle(self.lc, max(1, (next_t - now) * 1000))
                now = time.monotonic()
            next_t += period
            if now - next_t > 1.0:
                next_t = now + period
            self.control_step(lcmio.now_us(), time.perf_counter())
            next_t += self._phase_correction(next_t, period)

    def _phase_correction(self, next_t: float, period: float) -> float:
        """Wall clock: keep the own 20 Hz timer (INTERFACE.md) but pull its phase to
        ``WALL_PHASE_OFFSET_S`` after the navigation samples' arrival (SIM_STATE or
        IMU), so that every step reads a new sample. A free-running timer in phase
        with the sensors reads some samples twice and skips others, which made the
        tuned PID chatter (measured in-process: half the reads repeated -> hold power
        ~140 W -> ~510 W). Without samples the timer runs free (stale-data checks)."""
        if self.sample_arrival is None:
            return 0.0
        desired = self.sample_arrival + period + WALL_PHASE_OFFSET_S
        error = (desired - next_t + period / 2) % period - period / 2
        self.sample_arrival = None
        return WALL_PHASE_GAIN * error
