"""The metrics module against hand-computed series."""

from __future__ import annotations

import numpy as np
import pytest

from auvstack import metrics
from power_monitor.model import PowerModel


def test_rmse_theta_and_settling_by_hand():
    K = 5
    pos = np.zeros((K, 1, 3))
    pos[:, 0, 0] = [3.0, 2.0, 0.2, 0.1, 0.0]
    pos[:, 0, 2] = [4.0, 0.0, 0.0, 0.0, 0.0]
    att = np.zeros((K, 1, 3))
    att[:, 0, 1] = [0.5, 0.3, 0.1, 0.05, 0.0]
    m = metrics.episode_metrics(pos, att, np.full((K - 1, 1), 10.0), dt=0.05)
    assert m.rmse_x[0] == pytest.approx(np.sqrt((9 + 4 + 0.04 + 0.01) / 5))
    assert m.rmse_z[0] == pytest.approx(np.sqrt(16 / 5))
    assert m.rmse_y[0] == 0.0
    assert m.rmse_theta[0] == pytest.approx(np.sqrt((0.25 + 0.09 + 0.01 + 0.0025) / 5))
    assert m.settling_time_s[0] == pytest.approx(2 * 0.05)  # inside both bands from sample 2
    assert m.mean_power_w[0] == 10.0 and m.energy_j[0] == pytest.approx(10.0 * 4 * 0.05)


def test_unsettled_episode_is_nan_and_counted():
    pos = np.zeros((4, 2, 3))
    pos[-1, 1, 0] = 1.0  # second episode leaves the band at the last sample
    m = metrics.episode_metrics(pos, np.zeros((4, 2, 3)), np.zeros((3, 2)))
    assert m.settling_time_s[0] == 0.0
    assert np.isnan(m.settling_time_s[1])
    assert m.summary()["settled"] == 1


def test_power_of_a_known_pwm_trace():
    model = PowerModel(16, mode="table")
    trace = np.array([[1500] * 8, [1900] * 8])
    watts = model.watts(trace).sum(axis=1)
    assert watts[0] == 0.0
    assert watts[1] == pytest.approx(8 * 381.28, rel=1e-9)  # 16 V table row 1900 µs: 381.28 W
