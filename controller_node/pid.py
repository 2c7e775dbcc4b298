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

A gains file may grade the outer loop's translational limit by the distance to go
(``graded_limit``, :class:`GradedLimit`): with drag-bound power (P ∝ v³, Fossen 2021,
eq. 6.63) and an accuracy cost ∫e² dt, the speed that minimises ∫(e² + λ P) dt on a
straight run grows with the distance (v ∝ e^(2/3)), while one ν_max cruises at the same
speed whatever the distance. Each graded DOF's limit is then

    ν_max,i × clip((d_i / D0)^k, floor, cap),

d_i the distance ‖p_d − p‖ or, ``per_axis``, that body axis's own |e_i|.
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
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")  # Fossen 2021, Table 2.1
TRANSLATIONAL_DOFS = DOF_NAMES[:3]
_GRADED_KEYS = {"d0", "exponent", "cap"}
_GRADED_OPTIONAL = {"floor", "per_axis", "dofs"}


@dataclass(frozen=True)
class LoopGains:
    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    integral_limit: np.ndarray
    output_limit: np.ndarray


@dataclass(frozen=True)
class GradedLimit:
    """The outer loop's translational limit graded by the distance to go (module
    docstring): ν_max,i × clip((d_i / ``d0``)^``exponent``, ``floor``, ``cap``) for each
    DOF of ``dofs``, d_i = ‖p_d − p‖, or |e_i| on that body axis with ``per_axis``."""

    d0: float  # m: the distance at which the factor is 1
    exponent: float
    cap: float
    floor: float = 1.0  # 1: the plain PID within d0
    per_axis: bool = False
    dofs: tuple[str, ...] = TRANSLATIONAL_DOFS

    def __post_init__(self):
        if not (self.d0 > 0 and self.exponent >= 0 and self.cap >= 1
                and 0 < self.floor <= 1):
            raise ValueError(f"graded limit needs d0 > 0, exponent >= 0, cap >= 1 and "
                             f"0 < floor <= 1, got {self.d0}, {self.exponent}, {self.cap}, "
                             f"{self.floor}")
        if not self.dofs or not set(self.dofs) <= set(TRANSLATIONAL_DOFS) \
                or len(set(self.dofs)) != len(self.dofs):
            raise ValueError(f"graded limit dofs {list(self.dofs)}: name one or more of "
                             f"{list(TRANSLATIONAL_DOFS)}, each once")
        object.__setattr__(self, "dofs", tuple(n for n in TRANSLATIONAL_DOFS if n in self.dofs))

    def factor(self, pose_error_body: np.ndarray) -> np.ndarray:
        """The limit's factor per row and DOF (N, 6) for the body-frame pose errors
        e_η (N, 6); 1 for the DOFs not graded."""
        e = np.asarray(pose_error_body, dtype=float)[:, :3]
        distance = np.abs(e) if self.per_axis else np.linalg.norm(e, axis=-1, keepdims=True)
        graded = np.clip((distance / self.d0) ** self.exponent, self.floor, self.cap)
        out = np.ones((e.shape[0], 6))
        for i, name in enumerate(TRANSLATIONAL_DOFS):
            if name in self.dofs:
                out[:, i] = graded[:, i if self.per_axis else 0]
        return out

    def to_dict(self) -> dict:
        return {"d0": float(self.d0), "exponent": float(self.exponent),
                "cap": float(self.cap), "floor": float(self.floor),
                "per_axis": bool(self.per_axis), "dofs": list(self.dofs)}


#: The largest ν_max scale (:meth:`PIDGains.with_twist_limit`) a command line takes:
#: ``GAINS.yaml:SCALE``, ``make front --scales``, ``base_scale.py --factor``.
MAX_TWIST_LIMIT_SCALE = 3.0


@dataclass(frozen=True)
class PIDGains:
    outer: LoopGains
    inner: LoopGains
    graded_limit: GradedLimit | None = None  # None: one ν_max whatever the distance

    def as_vector(self) -> np.ndarray:
        return np.concatenate([self.outer.kp, self.outer.ki, self.outer.kd,
                               self.inner.kp, self.inner.ki, self.inner.kd])

    def with_twist_limit(self, scale: float) -> PIDGains:
        """The same gains with the outer loop's output limit ν_max × ``scale``: a slower
        (and, below 1, more frugal) PID of the same family."""
        return replace(self, outer=replace(self.outer,
                                           output_limit=self.outer.output_limit * scale))

    def to_dict(self) -> dict:
        def loop(g: LoopGains):
            return {k: [float(v) for v in getattr(g, k)] for k in
                    ("kp", "ki", "kd", "integral_limit", "output_limit")}

        out = {"outer": loop(self.outer), "inner": loop(self.inner)}
        if self.graded_limit is not None:
            out["graded_limit"] = self.graded_limit.to_dict()
        return out


def load_gains(path: str | Path = TUNED_GAINS) -> PIDGains:
    return gains_from_dict(load_yaml(path), str(path))


def gains_from_dict(raw, source: str) -> PIDGains:
    """The gains of a mapping as :meth:`PIDGains.to_dict` writes it (a gains file, or a
    residual policy's record of its base PID), checked; a ConfigError names ``source``
    and the key."""
    c = Checker(source)
    c.keys(raw, "", {"outer", "inner"}, {"tuning", "graded_limit"})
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
    if "graded_limit" in raw:
        loops["graded_limit"] = _graded_from_dict(c, raw["graded_limit"])
    return PIDGains(**loops)


def _graded_from_dict(c: Checker, raw) -> GradedLimit:
    c.keys(raw, "graded_limit", _GRADED_KEYS, _GRADED_OPTIONAL)
    values = {k: c.number(raw[k], f"graded_limit.{k}") for k in
              ("d0", "exponent", "cap", "floor") if k in raw}
    if "per_axis" in raw:
        values["per_axis"] = c.boolean(raw["per_axis"], "graded_limit.per_axis")
    if "dofs" in raw:
        if not isinstance(raw["dofs"], list):
            c.fail("graded_limit.dofs", f"expected a list of {list(TRANSLATIONAL_DOFS)}, "
                                        f"got {raw['dofs']!r}")
        values["dofs"] = tuple(raw["dofs"])
    try:
        return GradedLimit(**values)
    except ValueError as err:
        c.fail("graded_limit", str(err))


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
        # read-only (N, 6) views of the limit each row last commanded at: no copy per step
        self.last_twist_limit = np.broadcast_to(self.gains.outer.output_limit, (n, 6))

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

    def twist_limit(self, position, quaternion, goal_position, goal_quaternion) -> np.ndarray:
        """Each row's ν_max (N, 6) at this pose: the outer loop's output limit, graded by
        the distance to go where the gains have a ``graded_limit`` (module docstring)."""
        return self.twist_limit_for(
            self.pose_error_body(position, quaternion, goal_position, goal_quaternion))

    def twist_limit_for(self, e_eta: np.ndarray) -> np.ndarray:
        """Each row's ν_max (N, 6) for the pose errors ``e_eta`` (N, 6) of
        :meth:`pose_error_body`."""
        return np.broadcast_to(self._limit_for(e_eta), e_eta.shape).copy()

    def _limit_for(self, e_eta: np.ndarray) -> np.ndarray:
        """ν_max for the pose errors ``e_eta``: (6,) ungraded, (N, 6) graded."""
        if self.gains.graded_limit is None:
            return self.gains.outer.output_limit
        return self.gains.outer.output_limit * self.gains.graded_limit.factor(e_eta)

    def twist_command(self, position, quaternion, nu, goal_position, goal_quaternion,
                      twist_limit=None, advance: bool = True) -> np.ndarray:
        """The outer loop alone: ν_d = sat(Kp_o e_η + Ki_o ∫e_η dt − Kd_o ν, ν_max) (N, 6)
        (Boré et al., eqs. 1-3), with ``twist_limit`` (N, 6) as each row's ν_max if
        given, else :meth:`twist_limit`; advances its integrator, unless ``advance`` is
        False (the command this step would give, its integrator and last command
        untouched)."""
        e_eta = self.pose_error_body(position, quaternion, goal_position, goal_quaternion)
        return self.outer_loop(e_eta, nu, twist_limit, advance)

    def outer_loop(self, e_eta, nu, twist_limit=None, advance: bool = True) -> np.ndarray:
        """:meth:`twist_command` for the pose errors ``e_eta`` (N, 6) of
        :meth:`pose_error_body`, worked out once by a caller that needs them again."""
        nu = np.asarray(nu, dtype=float)
        if self.int_outer.shape[0] != nu.shape[0]:
            self.reset(nu.shape[0])
        if twist_limit is None:
            twist_limit = self._limit_for(e_eta)
        nu_d, integral = self._loop(self.gains.outer, e_eta, self.int_outer, nu, twist_limit)
        if advance:
            self.int_outer, self.last_nu_d = integral, nu_d
            self.last_twist_limit = np.broadcast_to(twist_limit, nu_d.shape)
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
