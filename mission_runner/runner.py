"""Fly a mission over LCM: one GOAL per leg, progress from NAV, energy from POWER.

The runner's clock is the header timestamp of ``NAV`` (controller_node's navigation
estimate, published every control step): sim time in lockstep, epoch time otherwise,
so the same mission runs in real time or faster than real time and its timeouts hold
in either. GOAL is re-published once a second (of that clock) so that a lost datagram
costs a second, not the leg. A leg also ends when the controller refuses its goal
(``GOAL_REFUSED``), and the whole mission ends when no NAV arrives for
``nav_timeout_s`` of wall time: the run never hangs.
"""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass, field
from pathlib import Path

import auvlcm
import navlcm
import numpy as np

from auvstack import auth, lcmio, messages
from auvstack.rotations import attitude_error
from mission_runner.mission_file import Mission, Waypoint

GOAL_REPEAT_S = 1.0
WALL_RESET_SETTLE_S = 0.2  # wall clock: NAV this soon after SIM_RESET may predate it
REFUSAL_SETTLE_S = 1.0
POWER_LEAD_S = 0.5  # POWER stamped further ahead of NAV than this belongs to an older run


@dataclass
class LegResult:
    index: int
    waypoint: Waypoint
    reached: bool
    why: str  # "reached", "timeout", "refused: ..."
    start_s: float
    end_s: float
    energy_j: float
    hold_max_position_m: float  # the largest errors while holding (NaN when never inside)
    hold_max_attitude_rad: float

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    def line(self, total: int) -> str:
        hold = (f"hold max {self.hold_max_position_m:.3f} m / {self.hold_max_attitude_rad:.3f} rad"
                if np.isfinite(self.hold_max_position_m) else "never within tolerance")
        return (f"leg {self.index + 1}/{total} to {self.waypoint.describe()}: {self.why} at "
                f"t={self.end_s:.1f} s after {self.duration_s:.1f} s, "
                f"{self.energy_j / 1000:.2f} kJ, {hold}")


class LegTracker:
    """Whether one waypoint is reached, from a stream of (t, position, quaternion).

    Reached: ‖e_p‖ ≤ tolerance_m and θ ≤ tolerance_rad at every sample for hold_s
    (the mission file's definition); failed: not reached by start + timeout_s."""

    def __init__(self, waypoint: Waypoint, start_s: float):
        self.waypoint = waypoint
        self.start_s = start_s
        self.inside_since: float | None = None
        self.hold_max = (0.0, 0.0)
        self.outcome: str | None = None

    def update(self, t: float, position: np.ndarray, quaternion: np.ndarray) -> str | None:
        wp = self.waypoint
        e_p = float(np.linalg.norm(position - wp.position))
        theta = float(np.linalg.norm(attitude_error(quaternion[None], wp.quaternion[None])[0]))
        if e_p <= wp.tolerance_m and theta <= wp.tolerance_rad:
            if self.inside_since is None:
                self.inside_since, self.hold_max = t, (e_p, theta)
            self.hold_max = (max(self.hold_max[0], e_p), max(self.hold_max[1], theta))
            if t - self.inside_since >= wp.hold_s - 1e-9:
                self.outcome = "reached"
        else:
            self.inside_since = None
        if self.outcome is None and t - self.start_s >= wp.timeout_s:
            self.outcome = "timeout"
        return self.outcome


@dataclass
class PathSample:
    t: float
    leg: int
    position: np.ndarray
    quaternion: np.ndarray


@dataclass
class MissionResult:
    mission: Mission
    legs: list[LegResult] = field(default_factory=list)
    path: list[PathSample] = field(default_factory=list)
    aborted: str | None = None  # why the mission ended early, if it did

    @property
    def reached(self) -> int:
        return sum(leg.reached for leg in self.legs)

    @property
    def ok(self) -> bool:
        return self.aborted is None and self.reached == len(self.mission.waypoints)

    def summary(self) -> str:
        n = len(self.mission.waypoints)
        t = self.legs[-1].end_s if self.legs else 0.0
        energy = sum(leg.energy_j for leg in self.legs)
        end = f"; ended early: {self.aborted}" if self.aborted else ""
        return (f"mission {self.mission.name}: {self.reached}/{n} waypoints reached in "
                f"{t:.1f} s, {energy / 1000:.2f} kJ{end}")


class MissionRunner:
    """The LCM shell around :class:`LegTracker`: GOAL out; NAV, POWER, status in."""

    def __init__(self, lc, prefix: str, mission: Mission, clock: str = "wall",
                 nav_timeout_s: float = 5.0, say=print, signer: auth.Signer | None = None):
        self.lc = lc
        self.ch = lcmio.Channels(prefix)
        self.mission = mission
        self.clock = clock
        self.nav_timeout_s = nav_timeout_s
        self.say = say
        self.signer = signer
        self.nav: tuple[float, np.ndarray, np.ndarray] | None = None
        self.energy_j = 0.0
        self.state = ""
        self.state_t = -np.inf
        self.accept_nav_after_wall = 0.0
        self.awaiting_step_0 = False
        self.rejects = lcmio.RejectLog("mission_runner")
        subs = lcmio.SafeSubscriber(lc, self.rejects)
        subs.subscribe(self.ch.NAV, navlcm.odometry_light_t, self._on_nav)
        subs.subscribe(self.ch.POWER, auvlcm.power_t, self._on_power)
        subs.subscribe(self.ch.CONTROLLER_STATUS, auvlcm.controller_status_t, self._on_status)
        self.new_nav = False

    # --- handlers ---------------------------------------------------------------------
    def _on_nav(self, msg):
        try:
            p, q, _ = messages.odometry_from_msg(msg)
        except messages.BadMessage as err:
            return str(err)
        if self.awaiting_step_0:
            if msg.header.timestamp != 0:
                return None  # the run before the reset
            self.awaiting_step_0 = False
        if time.monotonic() < self.accept_nav_after_wall:
            return None
        self.nav = (msg.header.timestamp / 1e6, p, q)
        self.new_nav = True
        return None

    def _on_power(self, msg):
        if not np.isfinite(msg.energy_j):
            return "non-finite energy"
        # After a lockstep reset the old run's POWER may still arrive: it is stamped
        # ahead of the new run's clock.
        if self.nav is None or msg.header.timestamp / 1e6 <= self.nav[0] + POWER_LEAD_S:
            self.energy_j = float(msg.energy_j)
        return None

    def _on_status(self, msg):
        self.state = msg.state
        self.state_t = msg.header.timestamp / 1e6
        return None

    # --- the mission ------------------------------------------------------------------
    def _publish_goal(self, wp: Waypoint, t: float) -> None:
        goal = auvlcm.goal_t()
        messages.fill_pose(goal.pose, wp.position, wp.quaternion)
        goal.header.timestamp = int(t * 1e6)
        self.lc.publish(self.ch.GOAL, auth.encode_command(self.ch.GOAL, goal, self.signer))

    def _reset(self) -> None:
        m = self.mission
        reset = auvlcm.sim_reset_t()
        messages.fill_pose(reset.pose, m.start_position, m.start_quaternion)
        self.nav = None
        self.new_nav = False
        if self.clock == "sim":
            self.awaiting_step_0 = True
        else:
            self.accept_nav_after_wall = time.monotonic() + WALL_RESET_SETTLE_S
        self.lc.publish(self.ch.SIM_RESET,
                        auth.encode_command(self.ch.SIM_RESET, reset, self.signer))

    def _next_nav(self) -> bool:
        """Wait for the next NAV sample; False when none came within nav_timeout_s."""
        deadline = time.monotonic() + self.nav_timeout_s
        while not self.new_nav:
            if time.monotonic() > deadline:
                return False
            lcmio.handle(self.lc, 50)
        self.new_nav = False
        return True

    def run(self) -> MissionResult:
        result = MissionResult(self.mission)
        if self.mission.start_position is not None:
            self._reset()
        if not self._next_nav():
            result.aborted = (f"no NAV on {self.ch.NAV} for {self.nav_timeout_s:g} s: is "
                              f"controller_node running on this URL?")
            return result
        if self.mission.start_position is not None:
            self.energy_j = 0.0  # power_monitor zeroes its energy on SIM_RESET too
        n = len(self.mission.waypoints)
        for i, wp in enumerate(self.mission.waypoints):
            leg = self._fly_leg(i, wp, result)
            if leg is None:
                return result
            result.legs.append(leg)
            self.say(leg.line(n))
            if not leg.reached and wp.on_timeout == "abort":
                result.aborted = f"leg {i + 1} {leg.why} (on_timeout: abort)"
                return result
        return result

    def _fly_leg(self, i: int, wp: Waypoint, result: MissionResult) -> LegResult | None:
        t0 = self.nav[0]
        e0 = self.energy_j
        tracker = LegTracker(wp, t0)
        self._publish_goal(wp, t0)
        last_goal = t0
        while True:
            t, p, q = self.nav
            result.path.append(PathSample(t, i, p, q))
            outcome = tracker.update(t, p, q)
            # A refusal counts once the controller has had time to take this leg's GOAL
            # (its state still names the previous refusal for a step or two).
            if (outcome is None and self.state.startswith("GOAL_REFUSED")
                    and self.state_t > t0 + REFUSAL_SETTLE_S):
                outcome = "refused: " + self.state.partition(": ")[2]
            if outcome is not None:
                hold = tracker.hold_max if tracker.inside_since is not None else (np.nan, np.nan)
                return LegResult(i, wp, outcome == "reached", outcome, t0, t,
                                 self.energy_j - e0, *hold)
            if t - last_goal >= GOAL_REPEAT_S:
                self._publish_goal(wp, t)
                last_goal = t
            if not self._next_nav():
                result.aborted = (f"no NAV on {self.ch.NAV} for {self.nav_timeout_s:g} s "
                                  f"during leg {i + 1}")
                return None


def write_logs(result: MissionResult, out_dir: Path) -> None:
    """``legs.csv`` (one row per leg) and ``path.csv`` (every NAV sample) in ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    with (out_dir / "legs.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["leg", "x", "y", "z", "yaw_deg", "outcome", "start_s", "end_s", "energy_j",
                    "hold_max_position_m", "hold_max_attitude_rad"])
        for leg in result.legs:
            w.writerow([leg.index + 1, *(f"{v:g}" for v in leg.waypoint.position),
                        f"{leg.waypoint.yaw_deg:g}", leg.why, f"{leg.start_s:.3f}",
                        f"{leg.end_s:.3f}", f"{leg.energy_j:.1f}",
                        f"{leg.hold_max_position_m:.4f}", f"{leg.hold_max_attitude_rad:.4f}"])
    with (out_dir / "path.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "leg", "x", "y", "z", "qx", "qy", "qz", "qw"])
        for s in result.path:
            w.writerow([f"{s.t:.3f}", s.leg + 1, *(f"{v:.4f}" for v in s.position),
                        *(f"{v:.6f}" for v in s.quaternion)])
