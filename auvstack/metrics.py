"""The metrics of the paper's Table II, one module for every evaluation path.

Per episode (arrays over time t_0..t_{K-1}, sampled every 50 ms):

- RMSE of e_x, e_y, e_z: sqrt(mean_t e²) (Boré et al., eq. 1 errors);
- RMSE of θ = ‖log(Rᵀ R_d)‖ (eq. 4): sqrt(mean_t θ²);
- RMSE of ‖e_p‖: sqrt(mean_t ‖e_p‖²), the position error in one number;
- settling time t_s: the first sample time after which ‖e_p‖ <= POSITION_BAND_M and
  θ <= ATTITUDE_BAND_RAD hold at every remaining sample of the episode. An episode
  whose last sample is outside either band is *unsettled*: t_s = NaN, counted and
  reported (never dropped);
- average electrical power: mean over the K commands of Σ_i P(PWM_i) (W), with P the
  power monitor's model; energy = Σ_k Σ_i P(PWM_i,k) · 50 ms (J).

Samples are the states at t_k = k · 50 ms after each control step (k = 1..K), i.e.
the trajectory the controller produced; the start pose itself (t_0) is included as
the first sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POSITION_BAND_M = 0.25
ATTITUDE_BAND_RAD = 0.15
#: Table II's columns, each a field of :class:`EpisodeMetrics`
TABLE_II_METRICS = ("rmse_x", "rmse_y", "rmse_z", "rmse_theta", "settling_time_s",
                    "mean_power_w")


@dataclass
class EpisodeMetrics:
    rmse_x: np.ndarray
    rmse_y: np.ndarray
    rmse_z: np.ndarray
    rmse_theta: np.ndarray
    settling_time_s: np.ndarray  # NaN where unsettled
    mean_power_w: np.ndarray
    energy_j: np.ndarray
    final_position_error_m: np.ndarray
    final_attitude_error_rad: np.ndarray
    rmse_position: np.ndarray

    FIELDS = (*TABLE_II_METRICS, "energy_j", "final_position_error_m", "final_attitude_error_rad",
              "rmse_position")

    @property
    def settled(self) -> np.ndarray:
        return np.isfinite(self.settling_time_s)

    def rows(self) -> list[dict]:
        return [{f: float(getattr(self, f)[i]) for f in self.FIELDS}
                for i in range(len(self.rmse_x))]

    def summary(self) -> dict:
        out = {"episodes": int(len(self.rmse_x)), "settled": int(self.settled.sum())}
        for f in self.FIELDS:
            v = getattr(self, f)
            v = v[np.isfinite(v)]
            out[f] = (float(np.mean(v)) if len(v) else float("nan"),
                      float(np.std(v)) if len(v) else float("nan"))
        return out


def outside_bands(pos_err_norm: np.ndarray, theta: np.ndarray,
                  position_band: float = POSITION_BAND_M,
                  attitude_band: float = ATTITUDE_BAND_RAD) -> np.ndarray:
    """True where a sample lies outside either settling band (‖e_p‖ > 0.25 m or
    θ > 0.15 rad), elementwise: what t_s waits out."""
    return ~((pos_err_norm <= position_band) & (theta <= attitude_band))


def last_outside_index(pos_err_norm: np.ndarray, theta: np.ndarray,
                       position_band: float = POSITION_BAND_M,
                       attitude_band: float = ATTITUDE_BAND_RAD) -> np.ndarray:
    """Per episode, the index of the last sample outside either band (-1: never outside);
    inputs (K, N)."""
    outside = outside_bands(pos_err_norm, theta, position_band, attitude_band)
    K = outside.shape[0]
    return np.where(outside.any(axis=0), K - 1 - np.argmax(outside[::-1], axis=0), -1)


def settling_time(pos_err_norm: np.ndarray, theta: np.ndarray, dt: float,
                  position_band: float = POSITION_BAND_M,
                  attitude_band: float = ATTITUDE_BAND_RAD) -> np.ndarray:
    """t_s per episode (module docstring); inputs (K, N), NaN where unsettled."""
    # settled from the sample after the last one outside the bands
    first_in_for_good = last_outside_index(pos_err_norm, theta, position_band,
                                           attitude_band) + 1
    ts = first_in_for_good * dt
    return np.where(first_in_for_good < pos_err_norm.shape[0], ts, np.nan).astype(float)


def episode_metrics(pos_err: np.ndarray, att_err: np.ndarray, power_w: np.ndarray,
                    dt: float = 0.05) -> EpisodeMetrics:
    """Metrics of N episodes. ``pos_err`` (K, N, 3) NED, ``att_err`` (K, N, 3) the
    rotation vectors e_θ, ``power_w`` (K_cmd, N) total electrical power per command."""
    theta = np.linalg.norm(att_err, axis=-1)
    pnorm = np.linalg.norm(pos_err, axis=-1)
    rmse = np.sqrt(np.mean(pos_err ** 2, axis=0))
    return EpisodeMetrics(
        rmse_x=rmse[:, 0], rmse_y=rmse[:, 1], rmse_z=rmse[:, 2],
        rmse_theta=np.sqrt(np.mean(theta ** 2, axis=0)),
        settling_time_s=settling_time(pnorm, theta, dt),
        mean_power_w=np.mean(power_w, axis=0),
        energy_j=np.sum(power_w, axis=0) * dt,
        final_position_error_m=pnorm[-1],
        final_attitude_error_rad=theta[-1],
        rmse_position=np.sqrt(np.mean(pnorm ** 2, axis=0)),
    )
