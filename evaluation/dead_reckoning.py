"""Batched rollout with sensor noise and dead-reckoning navigation (robustness case d).

The simulator's sensor models (sim_node.sensors) feed the controller's own
dead-reckoning filter (controller_node.navigation), all 729 episodes at once, in the
order sim_node and controller_node use over LCM: sensors due at t_k, then the
control step at t_k.
"""

from __future__ import annotations

import numpy as np

from auvstack import CONTROL_PERIOD_S, EPISODE_STEPS
from auvstack.rotations import euler_to_quat
from auvstack.t200 import PWM_MAX, PWM_MIN
from auvstack.vehicle import Vehicle, due
from controller_node import task
from controller_node.navigation import DeadReckoning
from evaluation.rollout import Trajectories
from sim_node import core, sensors


def rollout_dead_reckoning(controller, starts, vehicle: Vehicle, steps: int = EPISODE_STEPS,
                           seed: int = 0, noise: bool = True,
                           goal=(0.0, 0.0, 4.0)) -> Trajectories:
    n = len(starts)
    rng = np.random.default_rng(seed)
    params = core.make_params(vehicle, n)
    q0 = euler_to_quat(starts[:, 3], starts[:, 4], starts[:, 5])
    state = core.initial_state(starts[:, :3], q0, num_thrusters=vehicle.num_thrusters)
    nav = DeadReckoning(vehicle.sensors.dvl["position"], vehicle.g, starts[:, :3])
    nav.fix(starts[:, :3], np.zeros((n, 6)), q0)  # the SIM_RESET fix
    controller.reset(n)
    goal = np.asarray(goal, dtype=float)
    cfg = vehicle.sensors
    pwm = np.full((n, vehicle.num_thrusters), 1500.0)
    pos = np.empty((steps + 1, n, 3))
    quat = np.empty((steps + 1, n, 4))
    pwm_log = np.empty((steps, n, vehicle.num_thrusters))
    nav_log = np.empty((steps, n, 3))
    pos[0], quat[0] = state.position, state.quaternion
    for k in range(steps):
        fresh = np.zeros(n, dtype=bool)
        if due(k, cfg.imu["rate_hz"]):
            nu_dot = core.derivative(state, pwm, params)[:, 7:13]
            imu = sensors.imu(state.quaternion, state.nu, nu_dot, vehicle, rng, noise)
            nav.on_imu(imu.orientation, imu.ang_rate, imu.specific_force)
        if due(k, cfg.dvl["rate_hz"]):
            d = sensors.dvl(state.position, state.quaternion, state.nu, vehicle, rng, noise)
            nav.on_dvl(d.btv[:, :3], d.lock)
            fresh = d.lock
        if due(k, cfg.depth["rate_hz"]):
            nav.on_depth(sensors.depth(state.position, vehicle, rng, noise).depth)
        nav.predict(int(round(k * CONTROL_PERIOD_S * 1e6)), fresh)
        nav_log[k] = nav.position
        pwm = controller.act(nav.position, nav.quaternion, nav.nu, goal, task.GOAL_QUATERNION)
        pwm = np.clip(np.round(pwm), PWM_MIN, PWM_MAX)
        pwm_log[k] = pwm
        state = core.step(state, pwm, params)
        pos[k + 1], quat[k + 1] = state.position, state.quaternion
    e_p, e_th = task.pose_error(pos, quat, goal, task.GOAL_QUATERNION)
    return Trajectories(position=pos, quaternion=quat, pos_err=e_p, att_err=e_th, pwm=pwm_log,
                        nav_position=nav_log)
