"""The controllers controller_node can run, behind one batched interface (:class:`Controller`).

The node runs N = 1; the evaluation runs all 729 at once.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

import numpy as np

from auvstack.errors import ConfigError
from auvstack.vehicle import Vehicle
from controller_node import task
from controller_node.pid import TUNED_GAINS, CascadedPID, load_gains
from controller_node.policy_export import MLPPolicy

MODELS_DIR = Path(__file__).resolve().parent / "models"  # package data: in every install
SHIPPED_POLICIES = {"tqc-hp": MODELS_DIR / "tqc_hp" / "policy.safetensors",
                    "tqc-ea": MODELS_DIR / "tqc_ea" / "policy.safetensors"}


class Controller(Protocol):
    """What controller_node and the evaluation drive."""

    name: str
    #: False for a controller that only knows level goals (the node refuses the others).
    accepts_tilted_goals: bool

    def reset(self, n: int) -> None:
        """Forget all state (integrators, previous action) and size it for N vehicles."""

    def act(self, position: np.ndarray, quaternion: np.ndarray, nu: np.ndarray,
            goal_position: np.ndarray, goal_quaternion: np.ndarray) -> np.ndarray:
        """PWM (N, thrusters) in µs for poses (N, 3) and (N, 4) NED, twists (N, 6) body."""


class PIDController:
    name = "PID"
    accepts_tilted_goals = True  # the cascade's errors are in the body frame at any goal

    def __init__(self, vehicle: Vehicle, gains_path=TUNED_GAINS):
        self.pid = CascadedPID(vehicle, load_gains(gains_path))

    def reset(self, n: int) -> None:
        self.pid.reset(n)

    def act(self, p, q, nu, goal_p, goal_q) -> np.ndarray:
        return self.pid.step(p, q, nu, goal_p, goal_q)


class PolicyController:
    """A TQC (or SAC/TD3) actor on the paper's observation (controller_node.task)."""

    accepts_tilted_goals = False  # trained for level goals only

    def __init__(self, policy: MLPPolicy, name: str = "TQC"):
        self.policy = policy
        self.name = name
        self.reset(1)

    def reset(self, n: int) -> None:
        self.prev_action = np.zeros((n, task.ACT_DIM))

    def act(self, p, q, nu, goal_p, goal_q) -> np.ndarray:
        if self.prev_action.shape[0] != np.shape(p)[0]:
            self.reset(np.shape(p)[0])
        obs = task.observation(p, q, nu, self.prev_action, goal_p, goal_q)
        a = self.policy(obs)
        self.prev_action = a
        return task.action_to_pwm(a)


def load_controller(spec: str, vehicle: Vehicle) -> Controller:
    """``pid``, ``tqc-hp``, ``tqc-ea``, a policy ``PATH.safetensors`` or a gains ``PATH.yaml``."""
    if spec == "pid":
        return PIDController(vehicle)
    if spec in SHIPPED_POLICIES:
        path = SHIPPED_POLICIES[spec]
        if not path.exists():
            raise ConfigError(f"controller '{spec}': shipped policy missing (train it with "
                              f"`make train-{spec.split('-')[1]}`)", source=str(path))
        return PolicyController(MLPPolicy.load(path), spec.upper())
    p = Path(spec)
    if p.suffix == ".safetensors":
        return PolicyController(MLPPolicy.load(p), p.stem)
    if p.suffix in (".yaml", ".yml"):
        return PIDController(vehicle, p)
    if p.suffix == ".zip":
        raise ConfigError("SB3 .zip models unpickle code; export a weights-only "
                          ".safetensors policy (controller_node.policy_export)", source=spec)
    raise ConfigError(f"unknown controller '{spec}': use pid, tqc-hp, tqc-ea or a "
                      ".safetensors / .yaml path")
