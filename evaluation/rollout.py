"""Batched in-process rollouts on the simulator core (the same dynamics as sim_node).

A controller is anything with ``reset(n)`` and
``act(position, quaternion, nu, goal_position, goal_quaternion) -> PWM (N, 8)``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from auvstack import (
    CONTROL_PERIOD_S,
    DEFAULT_GOAL_POSITION,
    EPISODE_STEPS,
    FIG3_START,
    dynamics,
    metrics,
)
from auvstack.rotations import euler_to_quat
from auvstack.t200 import PWM_MAX, PWM_MIN, PWM_STOP
from auvstack.vehicle import Vehicle, load_vehicle
from controller_node import task
from power_monitor.model import PowerModel


def paper_grid() -> np.ndarray:
    """The 3⁶ = 729 starts (x, y, z, roll, pitch, yaw): x, y ∈ {-5, 0, 5} m,
    z ∈ {2, 4, 6} m, roll, pitch, yaw ∈ {0, π/2, -π/2}; x varies slowest."""
    xs, zs, angles = (-5.0, 0.0, 5.0), (2.0, 4.0, 6.0), (0.0, np.pi / 2, -np.pi / 2)
    return np.array(list(itertools.product(xs, xs, zs, angles, angles, angles)))


# The grid's position offsets from the goal × this, per vehicle: the BlueROV2 Heavy's
# thrust is about half MOLA's (docs/vehicle.md), so its grid spans half the distances
# (x, y ∈ {-2.5, 0, 2.5} m, z ∈ {3, 4, 5} m) and the same attitudes.
GRID_SCALE = {"mola": 1.0, "bluerov2_heavy": 0.5}


def grid_scale(vehicle: Vehicle | None) -> float:
    """The vehicle's ``GRID_SCALE`` (1 for MOLA, for None and for a vehicle not listed)."""
    return GRID_SCALE.get(vehicle.name.lower(), 1.0) if vehicle is not None else 1.0


def vehicle_subdir(vehicle: Vehicle) -> str:
    """Where a vehicle's evaluation lives below ``runs/eval/`` and ``results/``: there
    itself for MOLA, the paper's vehicle; in a folder of its name for any other."""
    return "" if vehicle.name.lower() == "mola" else vehicle.name.lower()


def scaled_to(vehicle: Vehicle | None, starts: np.ndarray) -> np.ndarray:
    """Starts (rows x, y, z, roll, pitch, yaw) scaled to the vehicle (:func:`grid_scale`):
    positions goal + scale × (start − goal), attitudes kept."""
    scale = grid_scale(vehicle)
    if scale == 1.0:
        return starts
    goal = np.asarray(DEFAULT_GOAL_POSITION)
    out = np.array(starts, dtype=float)
    out[:, :3] = goal + scale * (out[:, :3] - goal)
    return out


def vehicle_grid(vehicle: Vehicle | None = None) -> np.ndarray:
    """The 729 grid scaled to the vehicle (:func:`scaled_to`)."""
    return scaled_to(vehicle, paper_grid())


VALIDATION_SEED = 2026  # its own generator: no training run draws from it


def validation_grid(seed: int = VALIDATION_SEED) -> np.ndarray:
    """The 729 grid's starts, each moved by a uniform offset: ±1 m in x and y, ±0.5 m in
    z (then clipped to the grid's 2-6 m) and ±0.2 rad in roll, pitch and yaw. Starts like
    the grid's but not its own, to choose among a run's snapshots without choosing on
    the grid that reports them."""
    rng = np.random.default_rng(seed)
    half_width = np.array([1.0, 1.0, 0.5, 0.2, 0.2, 0.2])
    starts = paper_grid() + rng.uniform(-1.0, 1.0, (729, 6)) * half_width
    starts[:, 2] = np.clip(starts[:, 2], 2.0, 6.0)
    return starts


def fig3_index() -> int:
    grid = paper_grid()
    return int(np.flatnonzero(np.all(np.isclose(grid, FIG3_START), axis=1))[0])


@dataclass
class Trajectories:
    position: np.ndarray  # (K+1, N, 3)
    quaternion: np.ndarray  # (K+1, N, 4)
    pos_err: np.ndarray  # (K+1, N, 3) NED, p - p_d
    att_err: np.ndarray  # (K+1, N, 3)
    pwm: np.ndarray  # (K, N, 8)
    nav_position: np.ndarray | None = None  # (K, N, 3) the navigation estimate used at t_k


def rollout(controller, starts: np.ndarray, vehicle: Vehicle | None = None,
            params: dynamics.Params | None = None, steps: int = EPISODE_STEPS,
            goal=DEFAULT_GOAL_POSITION, goal_quaternion=task.GOAL_QUATERNION,
            latency: Latency | None = None) -> Trajectories:
    """Fly every start (rows x, y, z, roll, pitch, yaw) for ``steps`` control steps."""
    q0 = euler_to_quat(starts[:, 3], starts[:, 4], starts[:, 5])
    return rollout_poses(controller, starts[:, :3], q0, vehicle, params, steps, goal,
                         goal_quaternion, latency)


@dataclass(frozen=True)
class Latency:
    """Actuation delay: each command reaches the thrusters ``delay_s`` + U(0, ``jitter_s``)
    into its step, the same draw for every vehicle of the batch, from the generator that
    sim_node's ``--actuation-delay/--actuation-jitter`` use for a run of ``seed``."""

    delay_s: float = 0.0
    jitter_s: float = 0.0
    seed: int = 0

    def __post_init__(self):
        if not (0 <= self.delay_s and 0 <= self.jitter_s
                and self.delay_s + self.jitter_s <= CONTROL_PERIOD_S):
            raise ValueError(f"latency {self.delay_s} + U(0, {self.jitter_s}) s must lie in "
                             f"0-{CONTROL_PERIOD_S} s")

    def generator(self):
        rng = dynamics.delay_generator(self.seed)
        while True:
            jitter = rng.uniform(0.0, self.jitter_s) if self.jitter_s else 0.0
            yield min(CONTROL_PERIOD_S, self.delay_s + jitter)


def rollout_poses(controller, position: np.ndarray, quaternion: np.ndarray,
                  vehicle: Vehicle | None = None, params: dynamics.Params | None = None,
                  steps: int = EPISODE_STEPS, goal=DEFAULT_GOAL_POSITION,
                  goal_quaternion=task.GOAL_QUATERNION,
                  latency: Latency | None = None, navigation=None) -> Trajectories:
    """Fly N vehicles from rest at ``position`` (N, 3), ``quaternion`` (N, 4) to ``goal``
    (3,) or (N, 3) with ``goal_quaternion`` (4,) or (N, 4), for ``steps`` control steps;
    with ``latency``, each command reaches the thrusters late (``dynamics.step``).

    The controller sees the true state, or with ``navigation`` its estimate:
    ``navigation(k, state, applied_pwm, params) -> (position, quaternion, nu)`` is called
    at each t_k before the control step (``evaluation.dead_reckoning``), and the
    estimated positions are kept in ``Trajectories.nav_position``."""
    vehicle = vehicle or load_vehicle("mola")
    n = len(position)
    params = params or dynamics.make_params(vehicle, n)
    state = dynamics.initial_state(position, quaternion, num_thrusters=vehicle.num_thrusters)
    controller.reset(n)
    goal = np.asarray(goal, dtype=float)
    pos = np.empty((steps + 1, n, 3))
    quat = np.empty((steps + 1, n, 4))
    pwm_log = np.empty((steps, n, vehicle.num_thrusters))
    nav_log = np.empty((steps, n, 3)) if navigation is not None else None
    pos[0], quat[0] = state.position, state.quaternion
    delays = latency.generator() if latency is not None else None
    applied = np.full((n, vehicle.num_thrusters), float(PWM_STOP))
    for k in range(steps):
        if navigation is None:
            seen = (state.position, state.quaternion, state.nu)
        else:
            seen = navigation(k, state, applied, params)
            nav_log[k] = seen[0]
        pwm = controller.act(*seen, goal, goal_quaternion)
        pwm = np.clip(np.round(pwm), PWM_MIN, PWM_MAX)  # integer µs, as on the wire
        pwm_log[k] = pwm
        if delays is None:
            state = dynamics.step(state, pwm, params)
        else:
            state = dynamics.step(state, pwm, params, pwm_before=applied, delay_s=next(delays))
        applied = pwm
        pos[k + 1], quat[k + 1] = state.position, state.quaternion
    e_p, e_th = task.pose_error(pos, quat, goal, goal_quaternion)
    return Trajectories(position=pos, quaternion=quat, pos_err=e_p, att_err=e_th, pwm=pwm_log,
                        nav_position=nav_log)


def evaluate(traj: Trajectories, power: PowerModel | None = None) -> metrics.EpisodeMetrics:
    power = power or PowerModel(16.0)
    watts = power.watts(traj.pwm).sum(axis=-1)
    return metrics.episode_metrics(traj.pos_err, traj.att_err, watts)


def paper_return(traj: Trajectories, weights: task.RewardWeights, scale: float = 0.1) -> np.ndarray:
    """Per-episode return of the paper's reward (eqs. 5a-5e, ``task.reward``) for any
    controller's trajectory: the objective TQC maximises, so a baseline can be scored on
    it too. The action is the PWM command mapped back to [-1, 1]; a(t−1) = 0 at the start,
    as in the training environment."""
    return step_rewards(traj, weights, scale).sum(axis=0)


def step_rewards(traj: Trajectories, weights: task.RewardWeights,
                 scale: float = 0.1) -> np.ndarray:
    """(K, N) reward of every step of ``traj`` (``paper_return`` sums them)."""
    return scale * (step_reward_terms(traj) @ np.asarray(weights.alpha))


def step_reward_terms(traj: Trajectories) -> np.ndarray:
    """(K, N, 6) the paper-form terms of eq. 5 (``task.reward_terms``, before α) of every
    step of ``traj``; a(t−1) = 0 at the start."""
    action = task.pwm_to_action(traj.pwm)
    prev = np.concatenate([np.zeros_like(action[:1]), action[:-1]])
    return task.reward_terms("paper", traj.pos_err[1:], traj.att_err[1:], action, prev)
