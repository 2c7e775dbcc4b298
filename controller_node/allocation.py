"""Thrust allocation: body wrench τ -> 8 thruster forces -> T200 PWM.

Unconstrained: f = T⁺ τ, the minimum-norm solution of T f = τ (Fossen 2021,
sec. 11.2, unconstrained least-squares allocation), with T the 6 × 8
configuration matrix from the vehicle file.

Saturation: each thruster can give between its reverse and forward bollard limits
(asymmetric for the T200). When f exceeds them, f is scaled by the largest
s ∈ (0, 1] that brings every thruster inside its limits, so τ_out = s·τ keeps the
commanded wrench's direction (our choice over cola2's attitude-first priority: the
MOLA layout couples every thruster to every DOF, so a priority split saves little).

Forces -> PWM by inverting the measured T200 thrust curve from the dead-band edges
(:class:`auvstack.t200.ThrustInverse`): a small non-zero force jumps the dead band.
"""

from __future__ import annotations

import numpy as np

from auvstack.t200 import ThrustInverse
from auvstack.vehicle import Vehicle


class Allocator:
    def __init__(self, vehicle: Vehicle):
        self.T = vehicle.T
        self.T_pinv = np.linalg.pinv(self.T)
        self.inverse = ThrustInverse.at_supply(vehicle.supply_voltage)
        self.f_max = self.inverse.max_forward_n
        self.f_min = self.inverse.max_reverse_n  # negative

    def forces(self, tau: np.ndarray) -> np.ndarray:
        """(N, 6) wrench -> (N, 8) forces, scaled to the thruster limits (direction kept)."""
        f = np.asarray(tau, dtype=float) @ self.T_pinv.T
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(f > self.f_max, self.f_max / f,
                             np.where(f < self.f_min, self.f_min / f, 1.0))
        s = np.min(ratio, axis=-1, keepdims=True)
        return f * s

    def pwm(self, tau: np.ndarray) -> np.ndarray:
        return self.inverse.pwm(self.forces(tau))
