"""Cascaded 6-DOF PID (position -> velocity -> wrench), batched over N vehicles.

Outer loop, on the pose error (Boré et al., eqs. 1-3)::

    e_η = [Rᵀ (p_d − p);  e_θ = vee(log(Rᵀ R_d))]            body frame
    ν_d = sat(Kp_o e_η + Ki_o ∫e_η dt − Kd_o ν,  ν_max)

Inner loop, on the twist error::

    e_ν = ν_d − ν
    τ   = sat(Kp_i e_ν + Ki_i ∫e_ν dt − Kd_i ν̇,  τ_max)

6 DOF × (kp, ki, kd) × 2 loops = 36 gains. Derivatives act on the measurement
(−ν for the outer loop, since the goal is static so ė_η = −ν in the body frame;
−ν̇ by finite difference for the inner loop), which avoids derivative kick on a new
goal. Anti-windup: an integrator only grows while its loop's output is not
saturated in that direction (conditional integration) and is clamped to its limit.
τ goes to :class:`~controller_node.allocation.Allocator` for the PWM, by least squares
(the default) or the minimum-power allocation of the same wrench.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from auvstack import CONTROL_PERIOD_S
from auvstack.config import Checker, load_yaml
from auvstack.rotations import attitude_error, quat_to_rotmat
from auvstack.vehicle import Vehicle
from controller_node.allocation import Allocator

CONFIG_DIR = Path(__file__).resolve().parent / "config"


def tuned_gains_path(vehicle_name: str) -> Path:
    """Each vehicle's default gains: ``config/pid_<name>.yaml`` (``make tune-pid
    VEHICLE=...`` then ``make ship-gains VEHICLE=...`` writes one)."""
    return CONFIG_DIR / f"pid_{vehicle_name.lower()}.yaml"


TUNED_GAINS = tuned_gains_path("MOLA")
_LOOP_KEYS = {"kp", "ki", "kd", "integral_limit", "output_limit"}


@dataclass(frozen=True)
class LoopGains:
    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    integral_limit: np.ndarray
    output_limit: np.ndarray


@dataclass(frozen=True)
class PIDGains:
    outer: LoopGains
    inner: LoopGains

    def as_vector(self) -> np.ndarray:
        return np.concatenate([self.outer.kp, self.outer.ki, self.outer.kd,
                               self.inner.kp, self.inner.ki, self.inner.kd])

    def with_twist_limit(self, scale: float) -> PIDGains:
        """The same gains with the outer loop's output limit ν_max × ``scale``: a slower
        (and, below 1, more frugal) PID of the same family."""
        return PIDGains(replace(self.outer, output_limit=self.outer.output_limit * scale),
                        self.inner)

    def to_dict(self) -> dict:
        def loop(g: LoopGains):
            return {k: [float(v) for v in getattr(g, k)] for k in
                    ("kp", "ki", "kd", "integral_limit", "output_limit")}

        return {"outer": loop(self.outer), "inner": loop(self.inner)}


def load_gains(path: str | Path = TUNED_GAINS) -> PIDGains:
    return gains_from_dict(load_yaml(path), str(path))


def gains_from_dict(raw, source: str) -> PIDGains:
    """The gains of a mapping as :meth:`PIDGains.to_dict` writes it (a gains file, or a
    residual policy's record of its base PID), checked; a ConfigError names ``source``
    and the key."""
    c = Checker(source)
    c.keys(raw, "", {"outer", "inner"}, {"tuning"})
    loops = {}
    for name in ("outer", "inner"):
        c.keys(raw[name], name, _LOOP_KEYS)
        vals = {k: c.vector(raw[name][k], f"{name}.{k}", 6) for k in _LOOP_KEYS}
        for k, v in vals.items():
            if np.any(v < 0):
                c.fail(f"{name}.{k}", "gains and limits must be >= 0")
        if np.any(vals["output_limit"] <= 0):
            c.fail(f"{name}.output_limit", "must be > 0")
        loops[name] = LoopGains(**vals)
    return PIDGains(**loops)


def save_gains(gains: PIDGains, path: str | Path, tuning: dict | None = None) -> None:
    import yaml

    doc = gains.to_dict()
    if tuning:
        doc["tuning"] = tuning
    Path(path).write_text(yaml.safe_dump(doc, sort_keys=False))


class CascadedPID:
    """Batched controller: ``step(p, q, ν, p_d, q_d) -> PWM (N, 8)``; state in arrays."""

    name = "pid"

    def __init__(self, vehicle: Vehicle, gains: PIDGains, dt: float = CONTROL_PERIOD_S,
                 allocation: str = "least-squares"):
        self.gains = gains
        self.dt = dt
        self.allocator = Allocator(vehicle, allocation)
        self.reset(1)

    def reset(self, n: int) -> None:
        self.int_outer = np.zeros((n, 6))
        self.int_inner = np.zeros((n, 6))
        self.prev_nu: np.ndarray | None = None
        self.last_tau = np.zeros((n, 6))
        self.last_nu_d = np.zeros((n, 6))

    @staticmethod
    def pose_error_body(position, quaternion, goal_position, goal_quaternion) -> np.ndarray:
        """e_η = [Rᵀ(p_d − p); vee(log(Rᵀ R_d))] (N, 6), body frame."""
        R = quat_to_rotmat(quaternion)
        e_ned = np.asarray(goal_position, dtype=float) - np.asarray(position, dtype=float)
        e_body = np.einsum("nji,nj->ni", R, np.broadcast_to(e_ned, np.shape(position)))
        e_att = attitude_error(quaternion, np.broadcast_to(goal_quaternion, np.shape(quaternion)))
        return np.concatenate([e_body, e_att], axis=-1)

    def _loop(self, g: LoopGains, err, integ, deriv_measure, limit=None):
        u_free = g.kp * err + g.ki * integ - g.kd * deriv_measure
        limit = g.output_limit if limit is None else limit
        u = np.clip(u_free, -limit, limit)
        # Conditional integration: stop integrating into the saturated direction.
        saturated = (u != u_free) & (np.sign(err) == np.sign(u_free))
        integ = np.where(saturated, integ, integ + err * self.dt)
        integ = np.clip(integ, -g.integral_limit, g.integral_limit)
        return u, integ

    def twist_command(self, position, quaternion, nu, goal_position, goal_quaternion,
                      twist_limit=None, advance: bool = True) -> np.ndarray:
        """The outer loop alone: ν_d = sat(Kp_o e_η + Ki_o ∫e_η dt − Kd_o ν, ν_max) (N, 6)
        (Boré et al., eqs. 1-3), with ``twist_limit`` (N, 6) as each row's ν_max if
        given; advances its integrator, unless ``advance`` is False (the command this
        step would give, its integrator and last command untouched)."""
        nu = np.asarray(nu, dtype=float)
        if self.int_outer.shape[0] != nu.shape[0]:
            self.reset(nu.shape[0])
        e_eta = self.pose_error_body(position, quaternion, goal_position, goal_quaternion)
        nu_d, integral = self._loop(self.gains.outer, e_eta, self.int_outer, nu, twist_limit)
        if advance:
            self.int_outer, self.last_nu_d = integral, nu_d
        return nu_d

    def wrench_for_twist(self, nu, nu_d) -> np.ndarray:
        """The inner loop alone: τ = sat(Kp_i e_ν + Ki_i ∫e_ν dt − Kd_i ν̇, τ_max) (N, 6)
        for the commanded twist ``nu_d``; advances its integrator and ν̇'s history."""
        nu = np.asarray(nu, dtype=float)
        nu_dot = np.zeros_like(nu) if self.prev_nu is None else (nu - self.prev_nu) / self.dt
        self.prev_nu = nu.copy()
        tau, self.int_inner = self._loop(self.gains.inner, nu_d - nu, self.int_inner, nu_dot)
        self.last_tau = tau
        return tau

    def wrench(self, position, quaternion, nu, goal_position, goal_quaternion) -> np.ndarray:
        """Both loops: the body wrench τ (N, 6) for this control step."""
        nu_d = self.twist_command(position, quaternion, nu, goal_position, goal_quaternion)
        return self.wrench_for_twist(nu, nu_d)

    def step(self, position, quaternion, nu, goal_position, goal_quaternion) -> np.ndarray:
        tau = self.wrench(position, quaternion, nu, goal_position, goal_quaternion)
        return self.allocator.pwm(tau)
