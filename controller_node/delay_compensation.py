"""Actuation-delay compensation: any controller acts on the state its command will meet.

On a vehicle, the command computed from the state at t_k reaches the thrusters at
t_k + d: sensors, controller and ESC bridge each add some of the delay d (10-50 ms). A
controller tuned or trained without it reacts to a state d old, which costs settling
time and power (docs/results.md, the latency rows). A Smith predictor (O. J. M. Smith,
"Closer control of loops with dead time", Chem. Eng. Prog. 53, 1957) takes the delay
out of the loop: the controller is given the model's prediction of the state at t_k + d
instead of the measured one.

:class:`DelayCompensated` predicts it with the vehicle's Fossen model
(``auvstack.dynamics``: Fossen 2021, eqs. 10.5 and 6.2, RK4), integrated from the
navigation state over d under the command still in flight, the one sent at t_{k-1}. The
rotors' thrusts (the first-order rotor lag of the model) are not measured: they are the
model's own, propagated open loop through the commands sent. With the vehicle's exact
model and a constant delay d, the prediction equals the plant's state at t_k + d.
"""

from __future__ import annotations

import numpy as np

from auvstack import CONTROL_PERIOD_S, dynamics
from auvstack.t200 import PWM_MAX, PWM_MIN, PWM_STOP
from auvstack.vehicle import Vehicle


def check_delay(delay_s: float, source: str = "delay") -> float:
    """``delay_s`` as a float in [0, one control period]; a ValueError names ``source``."""
    delay = float(delay_s)
    if not (np.isfinite(delay) and 0.0 <= delay <= CONTROL_PERIOD_S):
        raise ValueError(f"{source} must lie in 0-{CONTROL_PERIOD_S} s (one control period), "
                         f"got {delay_s}")
    return delay


class DelayCompensated:
    """``controller`` fed the state predicted ``delay_s`` ahead (the module's docstring).

    It is a controller itself (``controller_node.controllers.Controller``), batched over
    N vehicles like the one it wraps. ``predicted`` holds the last prediction, an
    ``auvstack.dynamics.SimState``."""

    def __init__(self, controller, vehicle: Vehicle, delay_s: float):
        self.inner = controller
        self.vehicle = vehicle
        self.delay_s = check_delay(delay_s, "the compensated delay")
        self.name = controller.name
        self.accepts_tilted_goals = controller.accepts_tilted_goals
        self.policy = getattr(controller, "policy", None)  # which file flies, for a policy
        self.reset(1)

    def reset(self, n: int) -> None:
        """Forget the inner controller's state and the commands in flight: rotors at rest."""
        self.inner.reset(n)
        self.params = dynamics.make_params(self.vehicle, n)
        self.rotor_thrust = np.zeros((n, self.vehicle.num_thrusters))
        self.in_flight = np.full((n, self.vehicle.num_thrusters), float(PWM_STOP))
        self.predicted = None

    def act(self, position, quaternion, nu, goal_position, goal_quaternion) -> np.ndarray:
        n = np.shape(position)[0]
        if self.in_flight.shape[0] != n:
            self.reset(n)
        state = dynamics.initial_state(np.asarray(position, dtype=float),
                                       np.asarray(quaternion, dtype=float),
                                       np.asarray(nu, dtype=float), self.vehicle.num_thrusters)
        state.x[:, dynamics.NUM_RIGID:] = self.rotor_thrust  # the model's, not measured
        if self.delay_s > 0.0:  # the state when this step's command lands
            state = dynamics.step(state, self.in_flight, self.params, dt=self.delay_s)
        self.predicted = state
        pwm = self.inner.act(state.position, state.quaternion, state.nu, goal_position,
                             goal_quaternion)
        sent = np.clip(np.round(pwm), PWM_MIN, PWM_MAX)  # what the thrusters will get
        # the rotors at t_{k+1}: this command from t_k + d on
        rest = CONTROL_PERIOD_S - self.delay_s
        after = dynamics.step(state, sent, self.params, dt=rest) if rest > 0.0 else state
        self.rotor_thrust = after.x[:, dynamics.NUM_RIGID:].copy()
        self.in_flight = sent
        return pwm
