"""The health monitor's pure core: decoded messages in, with their times; a verdict out.

No LCM here (the shell is :mod:`health_monitor.node`). :class:`HealthChecker` is fed
each decoded message with its time in seconds (:meth:`~HealthChecker.feed`) and asked
for the verdict at a time (:meth:`~HealthChecker.verdict`): OK, DEGRADED or ABORT, the
:class:`Reason` bits and one line of text. The same inputs at the same times give the
same verdicts, so a test drives it step by step on a simulated clock.

The triggers are those of acfr-lcm's health monitor for its AUVs (sensor freshness,
leak, depth, altitude, attitude, the operating box, battery, mission time) and of
ArduSub's failsafes (Blue Robotics' ArduSub "Safety Setup" page: a leak at once, the
battery below ``FS_BATT_VOLTAGE``, navigation variances beyond ``FS_EKF_THRESH``; its
action, SURFACE). Each is its own :class:`Reason` bit, with its own limit
(:mod:`health_monitor.limits`):

- a condition present for shorter than its limit makes the verdict DEGRADED;
- present for its limit or longer, it fires: the verdict is ABORT and stays so
  (latched) until :meth:`~HealthChecker.reset`, the HEALTH_RESET of a person or tool;
  the first firing is returned once, as the :class:`Abort` to publish;
- the warnings (:data:`WARNINGS`) never abort: the battery close to its reserve, NAV
  lost, an input not seen yet, rejected messages.

Durations are timed by the stamps of the samples that show a condition: a condition
starts at the first sample that shows it and ends at the first that does not. A sensor
is stale when its newest sample is older than its limit (DEGRADED from half of it).
Times are taken in seconds and kept in whole microseconds (the header stamps' unit), so
that "for its limit" and "older than its limit" hold exactly, not within rounding.
"""

from __future__ import annotations

import enum
import math
from collections import deque
from dataclasses import dataclass

from auvstack import messages
from auvstack.messages import BadMessage
from health_monitor.limits import Limits

#: How long a rejected message keeps the REJECTED_MESSAGES warning on (s).
REJECTED_WINDOW_S = 1.0
#: CONTROLLER_STATUS states (their first word) in which the controller flies; NO_DATA is
#: the wait for the first inputs; every other state stops the thrusters (docs/interface.md).
CONTROLLER_FLYING = ("OK", "GOAL_REFUSED", "DEGRADED", "ABORT")
CONTROLLER_WAITING = "NO_DATA"
SENSORS = ("DVL", "IMU", "DEPTH")


class HealthState(enum.IntEnum):
    """``health_t.state``."""

    OK = 0
    DEGRADED = 1
    ABORT = 2


class Reason(enum.IntFlag):
    """``health_t.reasons`` and ``abort_t.reasons``: one bit per trigger, then the
    warnings (bits 16 and up), which never abort."""

    DVL_STALE = 1 << 0
    IMU_STALE = 1 << 1
    DEPTH_STALE = 1 << 2
    DVL_NO_BOTTOM_LOCK = 1 << 3
    LEAK = 1 << 4
    TOO_DEEP = 1 << 5
    TOO_LOW_ALTITUDE = 1 << 6
    ATTITUDE = 1 << 7
    OUTSIDE_BOX = 1 << 8
    BATTERY_RESERVE = 1 << 9
    MISSION_TIME = 1 << 10
    CONTROLLER_FAULT = 1 << 11
    # warnings: DEGRADED only
    BATTERY_LOW = 1 << 16
    NAV_LOST = 1 << 17
    WAITING_FOR_DATA = 1 << 18
    REJECTED_MESSAGES = 1 << 19


#: the bits that abort, and the warnings, which make the verdict DEGRADED only
TRIGGERS = Reason(sum(r for r in Reason if r < 1 << 16))
WARNINGS = Reason(sum(r for r in Reason if r >= 1 << 16))
STALE_REASON = {"DVL": Reason.DVL_STALE, "IMU": Reason.IMU_STALE, "DEPTH": Reason.DEPTH_STALE}


def roll_pitch(q) -> tuple[float, float]:
    """ZYX roll and pitch (rad) of a unit quaternion x, y, z, w, from the third row of
    R(q) (Fossen 2021, eqs. 2.64 and 2.83): roll = atan2(R32, R33), pitch = -asin(R31);
    :func:`auvstack.rotations.quat_to_euler`'s angles, in scalar arithmetic."""
    x, y, z, w = (float(v) for v in q)
    r31 = 2.0 * (x * z - w * y)
    r32 = 2.0 * (y * z + w * x)
    r33 = 1.0 - 2.0 * (x * x + y * y)
    return math.atan2(r32, r33), -math.asin(max(-1.0, min(1.0, r31)))


def reason_names(reasons: int) -> str:
    """``LEAK|TOO_DEEP`` for a bitmask; ``-`` for none."""
    names = [r.name for r in Reason if r & reasons]
    return "|".join(names) if names else "-"


def us(seconds: float) -> int:
    """Seconds as whole microseconds."""
    return int(round(seconds * 1e6))


class Persistent:
    """How long a condition has lasted, by the stamps (µs) of the samples that show it."""

    def __init__(self):
        self.since_us: int | None = None

    def update(self, stamp_us: int, present: bool) -> None:
        if not present:
            self.since_us = None
        elif self.since_us is None:
            self.since_us = stamp_us

    def elapsed_us(self, now_us: int) -> int | None:
        """Microseconds since the condition began (None while absent)."""
        return None if self.since_us is None else max(0, now_us - self.since_us)


@dataclass(frozen=True)
class Condition:
    """One trigger or warning as it stands: present (DEGRADED), ``fired`` (ABORT)."""

    reason: Reason
    fired: bool
    detail: str


@dataclass(frozen=True)
class Abort:
    """A latched abort: when (s), why (the bits that fired) and one line."""

    time_s: float
    reasons: Reason
    text: str


@dataclass(frozen=True)
class Verdict:
    time_s: float
    state: HealthState
    reasons: Reason
    text: str
    #: the abort this verdict latched (publish ABORT once), else None
    new_abort: Abort | None = None


@dataclass
class _Sample:
    stamp_us: int
    value: object


def _s(micros: int) -> str:
    return f"{micros / 1e6:.2f} s"


class HealthChecker:
    """The vehicle's health from the bus (module docstring). ``limits`` from
    :func:`health_monitor.limits.load_limits`."""

    #: the channels (names without the prefix) :meth:`feed` takes
    CHANNELS = ("DVL", "IMU", "DEPTH", "NAV", "LEAK", "BATTERY", "BATTERY_ENDURANCE", "GOAL",
                "CONTROLLER_STATUS")

    def __init__(self, limits: Limits):
        self.limits = limits
        self.latched: Abort | None = None
        self.latched_reasons = Reason(0)
        self._rejected: deque[tuple[int, str]] = deque()
        self.new_run(None)

    # --- input -------------------------------------------------------------------------
    def new_run(self, time_s: float | None) -> None:
        """Forget every sample and duration (a simulated run restarted, its clock at 0);
        a latched abort stays latched."""
        self.start_us = None if time_s is None else us(time_s)
        self.latest: dict[str, _Sample] = {}
        self.first_goal_us: int | None = None
        self.lock_lost = Persistent()
        self.too_low = Persistent()
        self.tilted = Persistent()
        self.too_deep = Persistent()
        self.outside = Persistent()
        self.battery_low = Persistent()
        self.controller_fault = Persistent()
        self.leaks: dict[str, tuple[bool, Persistent]] = {}
        self.altitude: _Sample | None = None

    def _clock(self, t: int) -> None:
        if self.start_us is None:
            self.start_us = t

    def feed(self, channel: str, time_s: float, msg) -> None:
        """Take one decoded message of ``channel`` (a name of :data:`CHANNELS`) received or
        stamped at ``time_s``; raises :class:`~auvstack.messages.BadMessage` for a message
        whose values cannot be used (the shell counts it as rejected)."""
        t = us(time_s)
        self._clock(t)
        getattr(self, f"_on_{channel.lower()}")(t, msg)

    def _on_dvl(self, t: int, msg) -> None:
        velocity, altitude = messages.dvl_from_msg(msg)
        locked = velocity is not None
        self.latest["DVL"] = _Sample(t, locked)
        self.lock_lost.update(t, not locked)
        if locked:  # without bottom lock the altitude is not a measurement (drivers: 0)
            self.altitude = _Sample(t, altitude)
            self.too_low.update(t, altitude < self.limits.min_altitude_m)

    def _on_imu(self, t: int, msg) -> None:
        q, _ = messages.imu_from_msg(msg)
        self.latest["IMU"] = _Sample(t, q)

    def _on_depth(self, t: int, msg) -> None:
        self.latest["DEPTH"] = _Sample(t, messages.depth_from_msg(msg))

    def _on_nav(self, t: int, msg) -> None:
        p, q, _ = messages.odometry_from_msg(msg)
        self.latest["NAV"] = _Sample(t, (p, q))

    def _on_leak(self, t: int, msg) -> None:
        source = str(msg.source) or "?"
        leaking = bool(msg.leak)
        held = self.leaks.get(source)
        timer = held[1] if held else Persistent()
        timer.update(t, leaking)
        self.leaks[source] = (leaking, timer)

    def _on_battery(self, t: int, msg) -> None:
        voltage = float(msg.voltage)
        if math.isnan(voltage):
            return  # the autopilot does not measure it (drivers.mavlink_codec: NaN)
        if not math.isfinite(voltage) or voltage < 0.0:
            raise BadMessage(f"battery.voltage {voltage!r} is not a voltage")
        self.latest["BATTERY"] = _Sample(t, voltage)

    def _on_battery_endurance(self, t: int, msg) -> None:
        left, reserve = float(msg.energy_left_wh), float(msg.reserve_wh)
        if not (math.isfinite(left) and math.isfinite(reserve) and reserve >= 0.0):
            raise BadMessage(f"battery_endurance energy_left_wh {left!r}, reserve_wh "
                             f"{reserve!r}: expected finite energies, the reserve >= 0")
        self.latest["BATTERY_ENDURANCE"] = _Sample(t, (left, reserve))

    def _on_goal(self, t: int, msg) -> None:
        messages.pose_from_msg(msg.pose, "goal")
        if self.first_goal_us is None:
            self.first_goal_us = t

    def _on_controller_status(self, t: int, msg) -> None:
        state = str(msg.state)
        word = state.split(":")[0]
        self.latest["CONTROLLER_STATUS"] = _Sample(t, state)
        fault = word not in CONTROLLER_FLYING and word != CONTROLLER_WAITING
        self.controller_fault.update(t, fault)

    def note_rejected(self, time_s: float, channel: str) -> None:
        """A message the shell rejected (undecodable, bad values, unauthenticated)."""
        self._rejected.append((us(time_s), channel))

    # --- the verdict -------------------------------------------------------------------
    def _fresh(self, name: str, now: int, stale_s: float) -> _Sample | None:
        s = self.latest.get(name)
        return s if s is not None and now - s.stamp_us <= us(stale_s) else None

    def _pose(self, now: int):
        """(stamp, attitude quaternion, depth, position or None): NAV while it is fresh,
        else the IMU's attitude and the depth sensor's depth (no position)."""
        nav = self._fresh("NAV", now, self.limits.stale_s["nav"])
        if nav is not None:
            p, q = nav.value
            return nav.stamp_us, q, float(p[2]), p
        imu, depth = self.latest.get("IMU"), self.latest.get("DEPTH")
        return (imu.stamp_us if imu else None, imu.value if imu else None,
                depth.value if depth else None, None)

    def conditions(self, now: int) -> list[Condition]:
        """Every trigger and warning present at ``now`` (µs)."""
        out: list[Condition] = []
        waiting: list[str] = []
        self._sensor_conditions(now, out, waiting)
        self._pose_conditions(now, out, waiting)
        out.extend(self._battery(now))
        self._mission_conditions(now, out)
        if waiting:
            out.append(Condition(Reason.WAITING_FOR_DATA, False,
                                 f"waiting for {', '.join(waiting)}"))
        while self._rejected and now - self._rejected[0][0] > us(REJECTED_WINDOW_S):
            self._rejected.popleft()
        if self._rejected:
            channels = sorted({c for _, c in self._rejected})
            out.append(Condition(Reason.REJECTED_MESSAGES, False,
                                 f"{len(self._rejected)} message(s) rejected in "
                                 f"{REJECTED_WINDOW_S:g} s on {', '.join(channels)}"))
        return out

    @staticmethod
    def _timed(out: list[Condition], now: int, reason: Reason, timer: Persistent,
               limit_s: float, what: str) -> None:
        """A condition that triggers once it has persisted ``limit_s``; a warning before."""
        elapsed = timer.elapsed_us(now)
        if elapsed is not None:
            out.append(Condition(reason, elapsed >= us(limit_s),
                                 f"{what} for {_s(elapsed)} (limit {limit_s:g} s)"))

    def _sensor_conditions(self, now: int, out: list[Condition], waiting: list[str]) -> None:
        """Silent sensors, the DVL's lost bottom lock and leaks."""
        L = self.limits
        for name in SENSORS:
            sample = self.latest.get(name)
            if sample is None:
                waiting.append(name)
                continue
            age, limit_s = max(0, now - sample.stamp_us), L.stale_s[name.lower()]
            if 2 * age > us(limit_s):
                out.append(Condition(STALE_REASON[name], age > us(limit_s),
                                     f"no {name} for {_s(age)} (limit {limit_s:g} s)"))
        self._timed(out, now, Reason.DVL_NO_BOTTOM_LOCK, self.lock_lost,
                    L.dvl_lock_lost_for_s, "DVL without bottom lock")
        for source, (leaking, timer) in sorted(self.leaks.items()):
            if leaking:
                self._timed(out, now, Reason.LEAK, timer, L.leak_for_s, f"leak ({source})")

    def _pose_conditions(self, now: int, out: list[Condition], waiting: list[str]) -> None:
        """Attitude, depth, altitude and the box, from NAV while it is fresh, else attitude
        and depth from the sensors."""
        L = self.limits
        stamp, q, depth, position = self._pose(now)
        if stamp is not None and q is not None:
            roll, pitch = roll_pitch(q)
            self.tilted.update(stamp, abs(roll) > L.max_roll_rad or abs(pitch) > L.max_pitch_rad)
            self._timed(out, now, Reason.ATTITUDE, self.tilted, L.attitude_for_s,
                        f"roll {math.degrees(roll):.0f}, pitch {math.degrees(pitch):.0f} "
                        f"degrees beyond {math.degrees(L.max_roll_rad):g}, "
                        f"{math.degrees(L.max_pitch_rad):g}")
        if depth is not None:
            depth_stamp = stamp if position is not None else self.latest["DEPTH"].stamp_us
            self.too_deep.update(depth_stamp, depth > L.max_depth_m)
            self._timed(out, now, Reason.TOO_DEEP, self.too_deep, L.depth_for_s,
                        f"depth {depth:.2f} m beyond {L.max_depth_m:g} m")
        if self.altitude is not None:
            self._timed(out, now, Reason.TOO_LOW_ALTITUDE, self.too_low, L.altitude_for_s,
                        f"altitude {self.altitude.value:.2f} m below {L.min_altitude_m:g} m")
        if position is not None:
            outside = [f"{axis} {v:.1f} m outside [{lo:g}, {hi:g}]"
                       for axis, v, (lo, hi) in zip("xyz", position, L.box, strict=True)
                       if not lo <= v <= hi]
            self.outside.update(stamp, bool(outside))
            self._timed(out, now, Reason.OUTSIDE_BOX, self.outside, L.box_for_s,
                        "; ".join(outside) or "outside the box")
        elif "NAV" in self.latest:
            out.append(Condition(Reason.NAV_LOST, False,
                                 f"NAV {_s(now - self.latest['NAV'].stamp_us)} old (limit "
                                 f"{L.stale_s['nav']:g} s): attitude and depth from the "
                                 f"sensors, box unchecked"))
        else:
            waiting.append("NAV")

    def _mission_conditions(self, now: int, out: list[Condition]) -> None:
        """The mission's time limit and the controller's own status."""
        L = self.limits
        start = self.first_goal_us if L.mission_counted_from == "first_goal" else self.start_us
        if start is not None and now - start > us(L.mission_max_s):
            since = "the first GOAL" if L.mission_counted_from == "first_goal" else "start"
            out.append(Condition(Reason.MISSION_TIME, True,
                                 f"mission {(now - start) / 1e6:.0f} s since {since} (limit "
                                 f"{L.mission_max_s:g} s)"))
        status = self.latest.get("CONTROLLER_STATUS")
        if status is not None:
            self._timed(out, now, Reason.CONTROLLER_FAULT, self.controller_fault,
                        L.controller_not_ok_for_s, f"controller '{status.value}'")

    def _battery(self, now: int) -> list[Condition]:
        """BATTERY_ENDURANCE's energy against its reserve while it is fresh, else
        BATTERY's voltage against the limits."""
        L = self.limits
        endurance = self._fresh("BATTERY_ENDURANCE", now, L.battery_stale_s)
        battery = self._fresh("BATTERY", now, L.battery_stale_s)
        if endurance is not None:
            left, reserve = endurance.value
            self.battery_low.update(endurance.stamp_us, left < reserve)
            warn = left < reserve + L.warn_margin_wh
            what = f"{left:.1f} Wh left, reserve {reserve:.1f} Wh"
        elif battery is not None:
            volts = battery.value
            self.battery_low.update(battery.stamp_us, volts < L.min_voltage_v)
            warn = volts < L.warn_voltage_v
            what = f"battery {volts:.2f} V, minimum {L.min_voltage_v:g} V"
        else:
            return []
        elapsed = self.battery_low.elapsed_us(now)
        if elapsed is not None:
            return [Condition(Reason.BATTERY_RESERVE, elapsed >= us(L.battery_for_s),
                              f"{what} for {_s(elapsed)} (limit {L.battery_for_s:g} s)")]
        return [Condition(Reason.BATTERY_LOW, False, what)] if warn else []

    def verdict(self, now_s: float) -> Verdict:
        """OK, DEGRADED or ABORT at ``now_s`` (s, the clock of :meth:`feed`'s times)."""
        now = us(now_s)
        self._clock(now)
        conditions = self.conditions(now)
        fired = [c for c in conditions if c.fired and c.reason & TRIGGERS]
        new_abort = None
        if fired:
            bits = Reason(0)
            for c in fired:
                bits |= c.reason
            if self.latched is None:
                text = "; ".join(f"{c.reason.name}: {c.detail}" for c in fired)
                self.latched = new_abort = Abort(now / 1e6, bits, text)
            self.latched_reasons |= bits
        present = Reason(0)
        for c in conditions:
            present |= c.reason
        if self.latched is not None:
            since = now / 1e6 - self.latched.time_s
            others = [f"{c.reason.name}: {c.detail}" for c in conditions
                      if not c.reason & self.latched.reasons]
            text = (f"ABORT latched {since:.1f} s ago, until a HEALTH_RESET: "
                    f"{self.latched.text}" + (f"; now also {'; '.join(others)}" if others else ""))
            return Verdict(now / 1e6, HealthState.ABORT, self.latched_reasons | present, text,
                           new_abort)
        if conditions:
            text = "DEGRADED: " + "; ".join(f"{c.reason.name}: {c.detail}" for c in conditions)
            return Verdict(now / 1e6, HealthState.DEGRADED, present, text)
        return Verdict(now / 1e6, HealthState.OK, Reason(0), "OK")

    def reset(self, now_s: float, who: str) -> str:
        """Clear a latched abort (a HEALTH_RESET from ``who``); the line to log. The mission
        clock restarts with it; a condition still present fires again at the next verdict."""
        if self.latched is None:
            return f"HEALTH_RESET from '{who}': no abort latched"
        line = (f"abort {reason_names(self.latched_reasons)} (latched "
                f"{now_s - self.latched.time_s:.1f} s ago: {self.latched.text}) reset by '{who}'")
        self.latched = None
        self.latched_reasons = Reason(0)
        if self.first_goal_us is not None:
            self.first_goal_us = us(now_s)
        self.start_us = us(now_s)
        return line
