"""Residual policies: a learned correction on top of a cascaded PID.

Residual reinforcement learning (Johannink et al. 2019; Silver et al. 2018): the
thrusters fly the PID's command plus a bounded learned term,

    a = clip(a_PID + κ · a_π, −1, 1),    a_PID = (PWM_PID − 1500) / 400,

with κ = ``scale`` and a_π ∈ [−1, 1]⁸ the policy's output. The policy observes the
task's observation (:func:`controller_node.task.observation`) followed by a_PID, and
the task's previous action is the a that was flown. At a_π = 0 the controller is the
PID itself, gains, integrators and anti-windup included, so learning starts from the
PID's accuracy and robustness instead of from a clone of it.

A residual policy records its base PID (the gains, ν_max scale applied) and κ in its
metadata (:meth:`ResidualSpec.to_dict`), so that the vehicle runtime rebuilds the same
controller from the policy file alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvstack.config import Checker
from auvstack.vehicle import Vehicle
from controller_node import task
from controller_node.pid import CascadedPID, PIDGains, gains_from_dict

MAX_SCALE = 2.0  # κ: beyond 2 the residual alone spans the whole command range twice


@dataclass(frozen=True)
class ResidualSpec:
    """The base PID's gains and κ of a residual policy."""

    gains: PIDGains
    scale: float

    def to_dict(self) -> dict:
        return {"gains": self.gains.to_dict(), "scale": float(self.scale)}

    @classmethod
    def from_dict(cls, raw, source: str) -> ResidualSpec:
        """A policy's record (``metadata['residual']``), checked: a ConfigError names
        ``source`` and the key."""
        c = Checker(source)
        c.keys(raw, "residual", {"gains", "scale"})
        scale = c.number(raw["scale"], "residual.scale", positive=True)
        if scale > MAX_SCALE:
            c.fail("residual.scale", f"must be at most {MAX_SCALE}, got {scale!r}")
        return cls(gains_from_dict(raw["gains"], f"{source} (residual.gains)"), scale)


def applied_action(base_action: np.ndarray, residual: np.ndarray, scale: float) -> np.ndarray:
    """a = clip(a_PID + κ a_π, −1, 1): what the thrusters fly (module docstring)."""
    return np.clip(np.asarray(base_action) + scale * np.clip(residual, -1.0, 1.0), -1.0, 1.0)


def residual_label(action: np.ndarray, base_action: np.ndarray, scale: float) -> np.ndarray:
    """The a_π ∈ [−1, 1] that comes closest to flying ``action`` on top of ``base_action``:
    a demonstrator's command in the residual's terms."""
    return np.clip((np.asarray(action) - np.asarray(base_action)) / scale, -1.0, 1.0)


class ResidualBase:
    """The base PID of N residual controllers: its action a_PID each control step, with
    rows that start a new episode reset on their own (the training environment resets
    finished episodes while the others fly on)."""

    def __init__(self, vehicle: Vehicle, spec: ResidualSpec, n: int = 1):
        self.vehicle = vehicle
        self.spec = spec
        self.pid = CascadedPID(vehicle, spec.gains)
        self.pid.reset(n)

    def reset(self, n: int) -> None:
        self.pid.reset(n)

    def action(self, position, quaternion, nu, goal_position, goal_quaternion) -> np.ndarray:
        """a_PID (N, 8) for this step; advances the PID's integrators of every row."""
        return task.pwm_to_action(self.pid.step(position, quaternion, nu, goal_position,
                                                goal_quaternion))

    def restart_rows(self, idx: np.ndarray, position, quaternion, nu, goal_position,
                     goal_quaternion) -> np.ndarray:
        """a_PID (k, 8) of rows ``idx`` (states given for those rows only) as a fresh
        PID's first step; the other rows' integrators stay as they are."""
        fresh = CascadedPID(self.vehicle, self.spec.gains)
        fresh.reset(len(idx))
        a = task.pwm_to_action(fresh.step(position, quaternion, nu, goal_position,
                                          goal_quaternion))
        pid = self.pid
        n = pid.int_outer.shape[0]
        if pid.prev_nu is None:  # no step yet: every row's derivative starts from its ν
            pid.prev_nu = np.zeros((n, 6))
        for name in ("int_outer", "int_inner", "prev_nu", "last_tau"):
            getattr(pid, name)[idx] = getattr(fresh, name)
        return a
