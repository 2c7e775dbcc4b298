"""The power monitor's model: T200 PWM (µs) -> electrical power (W), and energy.

:class:`PowerModel` evaluates the stack's one power model, the 4th-order fit of
:mod:`auvstack.power` (``mode='table'`` is the reference: exact interpolation of the
measured table); :func:`fit` makes that fit from the table. The evaluation, the
reward/report code and the LCM node all call :meth:`PowerModel.watts`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from auvstack.errors import ConfigError
from auvstack.power import DEGREE, SCALE_US, PowerFit, load_fit, shipped_fit
from auvstack.supply import SupplyPower
from auvstack.t200 import T200Table, load_table, power_from_pwm_table


def fit(table: T200Table) -> PowerFit:
    """Non-negative least squares of each half against the measured points."""
    lo, hi = table.dead_band
    halves = []
    for mask, d in ((table.pwm_us > hi, (table.pwm_us - hi) / SCALE_US),
                    (table.pwm_us < lo, (lo - table.pwm_us) / SCALE_US)):
        A = np.column_stack([d[mask] ** (k + 1) for k in range(DEGREE)])
        from scipy.optimize import nnls  # the fit alone needs scipy, not the live monitor

        coef, _ = nnls(A, table.power_w[mask])
        halves.append(coef)
    return PowerFit(voltage=table.voltage, dead_band=(lo, hi), forward=halves[0],
                    reverse=halves[1])


def fit_report(pf: PowerFit, table: T200Table) -> dict:
    err = pf.watts(table.pwm_us) - table.power_w
    i = int(np.argmax(np.abs(err)))
    return {"points": int(len(err)), "rmse_w": float(np.sqrt(np.mean(err ** 2))),
            "max_error_w": float(abs(err[i])), "max_error_at_pwm_us": float(table.pwm_us[i])}


def save_fit(pf: PowerFit, report: dict, path: Path) -> None:
    import yaml

    doc = {
        "model": "T200 electrical power, 4th-order polynomial per half (auvstack/power.py)",
        "source": "Blue Robotics T200 Public Performance Data, 10-20 V, September 2019",
        "voltage": float(pf.voltage),
        "dead_band_us": [float(pf.dead_band[0]), float(pf.dead_band[1])],
        "dead_band_treatment": "P = 0 W inside; each half fitted from its edge with no "
                               "constant term and non-negative coefficients",
        "scale_us": SCALE_US,
        "forward_coefficients": [float(c) for c in pf.forward],
        "reverse_coefficients": [float(c) for c in pf.reverse],
        "fit_report": report,
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(doc, sort_keys=False))


class PowerModel:
    """PWM -> watts, per thruster. ``mode``: 'polynomial' (default) or 'table'."""

    def __init__(self, voltage: float = 16.0, mode: str = "polynomial",
                 fit_file: str | Path | None = None):
        if mode not in ("polynomial", "table"):
            raise ConfigError(f"power model mode '{mode}': use polynomial or table")
        self.voltage = float(voltage)
        self.mode = mode
        self.table = load_table(voltage)
        if mode == "polynomial":
            self.fit = load_fit(fit_file) if fit_file else shipped_fit(voltage)

    def watts(self, pwm_us) -> np.ndarray:
        if self.mode == "table":
            return power_from_pwm_table(pwm_us, self.table)
        return self.fit.watts(pwm_us)

    def watts_at(self, pwm_us, supply_voltage: float) -> np.ndarray:
        """The watts at another supply voltage (a measured battery's): the same mode, linear
        in voltage between the shipped fits or measured tables (``auvstack.supply``)."""
        pwm = np.asarray(pwm_us, dtype=float)
        return SupplyPower(self.mode).watts(pwm.reshape(1, -1), supply_voltage).reshape(pwm.shape)


class EnergyIntegrator:
    """Energy from PWM messages on their own timestamps (lockstep or wall time).

    Each command's power is held until the next message (zero-order hold, as the ESC
    holds its last command). A negative or zero interval (duplicate, reordered, or a
    new lockstep episode) integrates nothing; an interval is capped at ``cap_s`` (the
    ESC watchdog: after it a real ESC stops the thrusters). A jump back by more than
    ``new_clock_s`` starts a new time base: the sim clock restarted (a lockstep reset
    whose old-run commands were still arriving), not a reordered datagram.
    """

    def __init__(self, num_thrusters: int, cap_s: float = 0.5, new_clock_s: float = 1.0):
        self.n = num_thrusters
        self.cap_s = cap_s
        self.new_clock_us = int(new_clock_s * 1e6)
        self.lifetime_energy_j = np.zeros(num_thrusters)
        self.reset()

    def reset(self) -> None:
        self.energy_j = np.zeros(self.n)  # since start or the last reset, per thruster
        self.elapsed_s = 0.0
        self.last_stamp_us: int | None = None
        self.last_watts = np.zeros(self.n)

    def update(self, stamp_us: int, watts: np.ndarray) -> None:
        if self.last_stamp_us is not None:
            dt = (stamp_us - self.last_stamp_us) * 1e-6
            if dt > 0:
                dt = min(dt, self.cap_s)
                self.energy_j += self.last_watts * dt
                self.lifetime_energy_j += self.last_watts * dt
                self.elapsed_s += dt
        if (self.last_stamp_us is None or stamp_us > self.last_stamp_us
                or stamp_us < self.last_stamp_us - self.new_clock_us):
            self.last_stamp_us = stamp_us
        self.last_watts = np.asarray(watts, dtype=float).copy()

    @property
    def mean_w(self) -> float:
        if self.elapsed_s <= 0:
            return float(np.sum(self.last_watts))
        return float(np.sum(self.energy_j) / self.elapsed_s)
