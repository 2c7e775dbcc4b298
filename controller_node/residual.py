"""Residual policies: a learned correction on top of a cascaded PID.

Residual reinforcement learning (Johannink et al. 2019; Silver et al. 2018): the
vehicle flies the PID's command plus a bounded learned term, in one of two spaces.

``pwm`` (the default): the thrusters fly

    a = clip(a_PID + κ · a_π, −1, 1),    a_PID = (PWM_PID − 1500) / 400,

with κ = ``scale`` and a_π ∈ [−1, 1]⁸ the policy's output; the policy observes a_PID.

``wrench``: the correction acts on the PID's body wrench (its inner loop's τ, see
:mod:`controller_node.pid`), and the thrusters fly that wrench by the PID's own
allocation (``allocation``, :mod:`controller_node.allocation`):

    τ = clip(τ_PID + κ · a_π ⊙ τ_max, −τ_max, τ_max),    PWM = A(τ),

with a_π ∈ [−1, 1]⁶ and τ_max the inner loop's output limit; the policy observes
τ_PID / τ_max. The policy then never has to learn how 8 thrusters share 6 DOF: with
the min-power allocation the 2-D null space of T is the allocator's, not the policy's.

Either way the policy observes the task's observation
(:func:`controller_node.task.observation`) followed by its base's entries, the task's
previous action is the a that was flown, and at a_π = 0 the controller is the PID
itself, gains, integrators and anti-windup included, so learning starts from the
PID's accuracy and robustness instead of from a clone of it.

A residual policy records its base PID (the gains, ν_max scale applied), κ and, for
the wrench space, the space and allocation in its metadata
(:meth:`ResidualSpec.to_dict`), so that the vehicle runtime rebuilds the same
controller from the policy file alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvstack.config import Checker
from auvstack.errors import ConfigError
from auvstack.vehicle import Vehicle
from controller_node import task
from controller_node.allocation import ALLOCATIONS, check_allocation
from controller_node.pid import CascadedPID, PIDGains, gains_from_dict

MAX_SCALE = 2.0  # κ: beyond 2 the residual alone spans the whole command range twice
SPACES = ("pwm", "wrench")
WRENCH_DIM = 6


def policy_action_dim(space: str) -> int:
    """Entries of a residual policy's output a_π in ``space``: one per thruster (``pwm``),
    or one per DOF (``wrench``)."""
    return WRENCH_DIM if space == "wrench" else task.ACT_DIM


def check_space(space: str) -> str:
    """``space`` if it is one of :data:`SPACES`; else a ConfigError naming it."""
    if space not in SPACES:
        raise ConfigError(f"residual space '{space}': use {' or '.join(SPACES)}")
    return space


@dataclass(frozen=True)
class ResidualSpec:
    """The base PID's gains and κ of a residual policy, the space its correction acts
    in and, for the wrench space, the allocation that flies the wrench."""

    gains: PIDGains
    scale: float
    space: str = "pwm"
    allocation: str = "least-squares"

    def __post_init__(self):
        check_space(self.space)
        check_allocation(self.allocation)
        if self.space == "pwm" and self.allocation != "least-squares":
            raise ConfigError(f"residual allocation '{self.allocation}' needs space "
                              f"'wrench': a PWM residual corrects the thrusters' commands "
                              f"after the allocation")

    @property
    def action_dim(self) -> int:
        """Entries of the policy's output a_π: one per thruster, or one per DOF."""
        return policy_action_dim(self.space)

    @property
    def base_dim(self) -> int:
        """Entries the base adds to the policy's observation: a_PID, or τ_PID / τ_max."""
        return self.action_dim

    def to_dict(self) -> dict:
        out = {"gains": self.gains.to_dict(), "scale": float(self.scale)}
        if self.space != "pwm":  # a PWM residual's record stays as it always was
            out.update(space=self.space, allocation=self.allocation)
        return out

    @classmethod
    def from_dict(cls, raw, source: str) -> ResidualSpec:
        """A policy's record (``metadata['residual']``), checked: a ConfigError names
        ``source`` and the key."""
        c = Checker(source)
        c.keys(raw, "residual", {"gains", "scale"}, {"space", "allocation"})
        scale = c.number(raw["scale"], "residual.scale", positive=True)
        if scale > MAX_SCALE:
            c.fail("residual.scale", f"must be at most {MAX_SCALE}, got {scale!r}")
        space = raw.get("space", "pwm")
        if space not in SPACES:
            c.fail("residual.space", f"must be one of {list(SPACES)}, got {space!r}")
        allocation = raw.get("allocation", "least-squares")
        if allocation not in ALLOCATIONS or (space == "pwm" and allocation != "least-squares"):
            c.fail("residual.allocation", f"must be one of {list(ALLOCATIONS)} (and "
                   f"least-squares for space pwm), got {allocation!r}")
        return cls(gains_from_dict(raw["gains"], f"{source} (residual.gains)"), scale,
                   space, allocation)


def applied_action(base_action: np.ndarray, residual: np.ndarray, scale: float) -> np.ndarray:
    """a = clip(a_PID + κ a_π, −1, 1): what the thrusters fly (module docstring)."""
    return np.clip(np.asarray(base_action) + scale * np.clip(residual, -1.0, 1.0), -1.0, 1.0)


def residual_label(action: np.ndarray, base_action: np.ndarray, scale: float) -> np.ndarray:
    """The a_π ∈ [−1, 1] that comes closest to flying ``action`` on top of ``base_action``:
    a demonstrator's command in the residual's terms."""
    return np.clip((np.asarray(action) - np.asarray(base_action)) / scale, -1.0, 1.0)


class ResidualBase:
    """The base PID of N residual controllers: what the policy observes of it each
    control step (a_PID, or τ_PID / τ_max in the wrench space), and the thrusters'
    action for a correction on top of it (:meth:`applied`), with rows that start a new
    episode reset on their own (the training environment resets finished episodes
    while the others fly on)."""

    def __init__(self, vehicle: Vehicle, spec: ResidualSpec, n: int = 1):
        self.vehicle = vehicle
        self.spec = spec
        self.pid = CascadedPID(vehicle, spec.gains, allocation=spec.allocation)
        self.pid.reset(n)
        self.wrench_limit = spec.gains.inner.output_limit  # τ_max

    def reset(self, n: int) -> None:
        self.pid.reset(n)

    def _entries(self, pid: CascadedPID, position, quaternion, nu, goal_position,
                 goal_quaternion) -> np.ndarray:
        if self.spec.space == "pwm":
            return task.pwm_to_action(pid.step(position, quaternion, nu, goal_position,
                                               goal_quaternion))
        tau = pid.wrench(position, quaternion, nu, goal_position, goal_quaternion)
        return tau / self.wrench_limit

    def action(self, position, quaternion, nu, goal_position, goal_quaternion) -> np.ndarray:
        """The base's entries (N, ``spec.base_dim``) for this step: a_PID, or
        τ_PID / τ_max; advances the PID's integrators of every row."""
        return self._entries(self.pid, position, quaternion, nu, goal_position,
                             goal_quaternion)

    def applied(self, base: np.ndarray, residual: np.ndarray) -> np.ndarray:
        """The action a (N, 8) the thrusters fly for the correction a_π ``residual`` on
        top of the base's entries ``base`` (module docstring, either space)."""
        if self.spec.space == "pwm":
            return applied_action(base, residual, self.spec.scale)
        share = np.clip(np.asarray(base) + self.spec.scale * np.clip(residual, -1.0, 1.0),
                        -1.0, 1.0)
        return task.pwm_to_action(self.pid.allocator.pwm(share * self.wrench_limit))

    def label(self, action: np.ndarray, base: np.ndarray,
              wrench: np.ndarray | None = None) -> np.ndarray:
        """A demonstrator's command as the a_π that comes closest to flying it on top of
        ``base``: from its thrusters' ``action`` (PWM space), or from the body ``wrench``
        it allocated (wrench space, which needs it)."""
        if self.spec.space == "pwm":
            return residual_label(action, base, self.spec.scale)
        if wrench is None:
            raise ValueError("a wrench residual's label needs the demonstrator's wrench")
        return residual_label(np.asarray(wrench) / self.wrench_limit, base, self.spec.scale)

    def restart_rows(self, idx: np.ndarray, position, quaternion, nu, goal_position,
                     goal_quaternion) -> np.ndarray:
        """The base's entries (k, ``spec.base_dim``) of rows ``idx`` (states given for
        those rows only) as a fresh PID's first step; the other rows' integrators stay
        as they are."""
        fresh = CascadedPID(self.vehicle, self.spec.gains)
        fresh.reset(len(idx))
        a = self._entries(fresh, position, quaternion, nu, goal_position, goal_quaternion)
        pid = self.pid
        n = pid.int_outer.shape[0]
        if pid.prev_nu is None:  # no step yet: every row's derivative starts from its ν
            pid.prev_nu = np.zeros((n, 6))
        for name in ("int_outer", "int_inner", "prev_nu", "last_tau"):
            getattr(pid, name)[idx] = getattr(fresh, name)
        return a
