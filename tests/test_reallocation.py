"""evaluation/analysis/reallocation.py: what a controller's allocation costs in watts."""

import numpy as np
import pytest

from evaluation.analysis import reallocation


def test_the_pids_least_squares_wrenches_reallocate_to_fewer_watts_and_min_power_to_none():
    from auvstack.vehicle import load_vehicle
    from controller_node.allocation import Allocator
    from controller_node.controllers import PIDController
    from evaluation.rollout import rollout
    from power_monitor.model import PowerModel

    vehicle = load_vehicle("mola")
    power = PowerModel(vehicle.supply_voltage)
    allocator = Allocator(vehicle, "min-power")
    starts = np.array([[5, -5, 2, 0, 0, 0], [-5, 0, 6, 0, np.pi / 2, 0]], float)
    pwm = rollout(PIDController(vehicle), starts, vehicle, None, 40).pwm
    own, best = reallocation.reallocated_watts(pwm, vehicle, power, allocator)
    assert own == pytest.approx(power.watts(np.asarray(pwm)).sum(-1).mean())
    assert 0.9 * own < best < 0.99 * own
    # A flight already min-power allocated has (almost) nothing left to give: the thrust
    # curve's round trip moves each force by at most a few hundredths of a newton.
    pwm_mp = rollout(PIDController(vehicle, allocation="min-power"), starts, vehicle, None,
                     40).pwm
    own_mp, best_mp = reallocation.reallocated_watts(pwm_mp, vehicle, power, allocator)
    assert best_mp == pytest.approx(own_mp, rel=0.005)
    assert own_mp < own
