"""Dead reckoning from DVL + IMU + depth against the simulator's ground truth."""

from __future__ import annotations

import numpy as np

from auvstack.vehicle import load_vehicle
from controller_node.controllers import PIDController
from evaluation.dead_reckoning import rollout_dead_reckoning

STARTS = np.array([[-5.0, -5.0, 6.0, 0.0, 0.0, 0.0], [3.0, 2.0, 5.0, 0.3, 0.2, 1.0],
                   [0.0, 4.0, 2.0, -0.5, 0.4, -1.2]])


def drift(noise: bool) -> np.ndarray:
    v = load_vehicle("mola")
    traj = rollout_dead_reckoning(PIDController(v), STARTS, v, steps=800, seed=0, noise=noise)
    err = np.linalg.norm(traj.nav_position - traj.position[:-1], axis=-1)
    return err.max(axis=0)


def test_noise_off_drift_over_40_s_is_below_1_cm():
    assert np.all(drift(noise=False) < 0.01)


def test_default_noise_drift_is_reported_and_bounded():
    d = drift(noise=True)
    print(f"dead-reckoning max drift over 40 s with the default noise: {np.round(d, 3)} m")
    assert np.all(d < 1.0)
