"""The one power model: T200 PWM (µs) -> electrical power (W).

The paper infers each thruster's electrical power from its PWM with a 4th-order
polynomial fitted to the T200 datasheet. Ours is fitted to the measured table
(``auvstack/data/t200``) in two halves, each from its dead-band edge outwards::

    P(pwm) = 0                                   inside the measured dead band
    P(pwm) = Σ_{k=1..4} c_k d^k,  d = (pwm − hi)/100   forward  (pwm > hi)
    P(pwm) = Σ_{k=1..4} r_k d^k,  d = (lo − pwm)/100   reverse  (pwm < lo)

with no constant term (P = 0 at the edge: continuous) and c_k, r_k >= 0 (a
non-negative least-squares fit), so P is never negative and grows monotonically
away from 1500 µs. The evaluation, the reward/report code and the LCM node all call
:meth:`PowerModel.watts`. ``mode='table'`` is the reference: exact interpolation of
the measured table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import nnls

from auvstack.config import Checker, load_yaml
from auvstack.errors import ConfigError
from auvstack.t200 import (
    PWM_MAX,
    PWM_MIN,
    PWM_STOP,
    T200Table,
    clamp_pwm,
    load_table,
    power_from_pwm_table,
)

FITS_DIR = Path(__file__).resolve().parent / "fits"
DEGREE = 4
SCALE_US = 100.0  # d is in units of 100 µs: keeps the least-squares problem well conditioned


def fit_path(voltage: float) -> Path:
    return FITS_DIR / f"t200_{int(round(voltage))}v.yaml"


@dataclass(frozen=True)
class PowerFit:
    voltage: float
    dead_band: tuple[float, float]
    forward: np.ndarray  # c_1..c_4
    reverse: np.ndarray  # r_1..r_4

    def watts(self, pwm_us) -> np.ndarray:
        pwm = clamp_pwm(pwm_us)
        lo, hi = self.dead_band
        d_f = np.maximum(pwm - hi, 0.0) / SCALE_US
        d_r = np.maximum(lo - pwm, 0.0) / SCALE_US
        p_f = sum(c * d_f ** (k + 1) for k, c in enumerate(self.forward))
        p_r = sum(c * d_r ** (k + 1) for k, c in enumerate(self.reverse))
        return np.maximum(p_f + p_r, 0.0)


def fit(table: T200Table) -> PowerFit:
    """Non-negative least squares of each half against the measured points."""
    lo, hi = table.dead_band
    halves = []
    for mask, d in ((table.pwm_us > hi, (table.pwm_us - hi) / SCALE_US),
                    (table.pwm_us < lo, (lo - table.pwm_us) / SCALE_US)):
        A = np.column_stack([d[mask] ** (k + 1) for k in range(DEGREE)])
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
        "model": "T200 electrical power, 4th-order polynomial per half (power_monitor/model.py)",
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


def load_fit(path: str | Path) -> PowerFit:
    raw = load_yaml(path)
    c = Checker(str(path))
    c.keys(raw, "", {"model", "source", "voltage", "dead_band_us", "dead_band_treatment",
                     "scale_us", "forward_coefficients", "reverse_coefficients", "fit_report"})
    band = c.vector(raw["dead_band_us"], "dead_band_us", 2)
    if not PWM_MIN <= band[0] <= PWM_STOP <= band[1] <= PWM_MAX:
        c.fail("dead_band_us", f"must bracket {PWM_STOP} µs within {PWM_MIN}-{PWM_MAX}")
    if c.number(raw["scale_us"], "scale_us", positive=True) != SCALE_US:
        c.fail("scale_us", f"this model uses {SCALE_US}")
    fwd = c.vector(raw["forward_coefficients"], "forward_coefficients", DEGREE)
    rev = c.vector(raw["reverse_coefficients"], "reverse_coefficients", DEGREE)
    if np.any(fwd < 0) or np.any(rev < 0):
        c.fail("forward_coefficients", "coefficients must be >= 0 (monotone, non-negative)")
    return PowerFit(voltage=c.number(raw["voltage"], "voltage", positive=True),
                    dead_band=(float(band[0]), float(band[1])), forward=fwd, reverse=rev)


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
            path = Path(fit_file) if fit_file else fit_path(voltage)
            if fit_file is None and not path.exists():
                raise ConfigError(f"no shipped power fit for {voltage} V (have 12-20 V); run "
                                  f"`python -m power_monitor fit --voltage {voltage}`",
                                  source=str(path))
            self.fit = load_fit(path)
            if abs(self.fit.voltage - self.voltage) > 1e-9 and fit_file is None:
                raise ConfigError(f"fit is for {self.fit.voltage} V", source=str(path))

    def watts(self, pwm_us) -> np.ndarray:
        if self.mode == "table":
            return power_from_pwm_table(pwm_us, self.table)
        return self.fit.watts(pwm_us)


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
