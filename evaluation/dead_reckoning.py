"""Batched rollout with sensor noise and dead-reckoning navigation (robustness case d).

The simulator's sensor models (sim_node.sensors) feed the controller's own
dead-reckoning filter (controller_node.navigation), all 729 episodes at once, in the
order sim_node and controller_node use over LCM: sensors due at t_k, then the
control step at t_k. The loop is ``evaluation.rollout.rollout_poses``'s; this module is
its ``navigation``.
"""

from __future__ import annotations

import numpy as np

from auvstack import CONTROL_PERIOD_S, EPISODE_STEPS, dynamics
from auvstack.rotations import euler_to_quat
from auvstack.vehicle import Vehicle, due
from controller_node.navigation import DeadReckoning
from evaluation.rollout import Trajectories, rollout_poses
from sim_node import sensors


class SensorNavigation:
    """``rollout_poses``'s ``navigation``: the sensors due at t_k (noisy with ``noise``,
    from ``seed``) into a DeadReckoning filter fixed at the starts, as on the vehicle."""

    def __init__(self, vehicle: Vehicle, start_position: np.ndarray,
                 start_quaternion: np.ndarray, seed: int = 0, noise: bool = True):
        n = len(start_position)
        self.vehicle = vehicle
        self.rng = np.random.default_rng(seed)
        self.noise = noise
        self.filter = DeadReckoning(vehicle.sensors.dvl["position"], vehicle.g, start_position)
        self.filter.fix(start_position, np.zeros((n, 6)), start_quaternion)  # SIM_RESET's fix

    def __call__(self, k: int, state: dynamics.SimState, applied_pwm: np.ndarray,
                 params: dynamics.Params):
        v, nav, rng, cfg = self.vehicle, self.filter, self.rng, self.vehicle.sensors
        fresh = np.zeros(len(applied_pwm), dtype=bool)
        if due(k, cfg.imu["rate_hz"]):
            nu_dot = dynamics.derivative(state, applied_pwm, params)[:, 7:13]
            imu = sensors.imu(state.quaternion, state.nu, nu_dot, v, rng, self.noise)
            nav.on_imu(imu.orientation, imu.ang_rate, imu.specific_force)
        if due(k, cfg.dvl["rate_hz"]):
            d = sensors.dvl(state.position, state.quaternion, state.nu, v, rng, self.noise)
            nav.on_dvl(d.btv[:, :3], d.lock)
            fresh = d.lock
        if due(k, cfg.depth["rate_hz"]):
            nav.on_depth(sensors.depth(state.position, v, rng, self.noise).depth)
        nav.predict(int(round(k * CONTROL_PERIOD_S * 1e6)), fresh)
        return nav.position, nav.quaternion, nav.nu


def rollout_dead_reckoning(controller, starts, vehicle: Vehicle, steps: int = EPISODE_STEPS,
                           seed: int = 0, noise: bool = True,
                           goal=(0.0, 0.0, 4.0)) -> Trajectories:
    """Fly every start (rows x, y, z, roll, pitch, yaw) on dead reckoning."""
    q0 = euler_to_quat(starts[:, 3], starts[:, 4], starts[:, 5])
    return rollout_poses(controller, starts[:, :3], q0, vehicle, steps=steps, goal=goal,
                         navigation=SensorNavigation(vehicle, starts[:, :3], q0, seed, noise))
