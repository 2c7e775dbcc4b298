"""The T200 power fit: PWM (µs) -> electrical power (W), the stack's one power model.

The paper infers each thruster's electrical power from its PWM with a 4th-order
polynomial fitted to the T200 datasheet. Ours is fitted to the measured table
(``auvstack/data/t200``) in two halves, each from its dead-band edge outwards::

    P(pwm) = 0                                   inside the measured dead band
    P(pwm) = Σ_{k=1..4} c_k d^k,  d = (pwm − hi)/100   forward  (pwm > hi)
    P(pwm) = Σ_{k=1..4} r_k d^k,  d = (lo − pwm)/100   reverse  (pwm < lo)

with no constant term (P = 0 at the edge: continuous) and c_k, r_k >= 0 (a
non-negative least-squares fit), so P is never negative and grows monotonically
away from 1500 µs. The fits live beside the table (``auvstack/data/t200/fits``);
``python -m power_monitor fit`` writes them. The power monitor, the evaluation and the
PID's min-power allocation all read them here (:func:`load_fit`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from auvstack.config import Checker, load_yaml
from auvstack.errors import ConfigError
from auvstack.t200 import PWM_MAX, PWM_MIN, PWM_STOP, clamp_pwm

FITS_DIR = Path(__file__).resolve().parent / "data" / "t200" / "fits"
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


def shipped_fit(voltage: float) -> PowerFit:
    """The shipped fit for ``voltage`` (12-20 V); a ConfigError names the file and says
    how to make it when there is none."""
    path = fit_path(voltage)
    if not path.exists():
        raise ConfigError(f"no shipped power fit for {voltage:g} V (have 12-20 V); run "
                          f"`python -m power_monitor fit --voltage {voltage:g}`",
                          source=str(path))
    fit = load_fit(path)
    if abs(fit.voltage - float(voltage)) > 1e-9:
        raise ConfigError(f"fit is for {fit.voltage:g} V, not {voltage:g} V", source=str(path))
    return fit
