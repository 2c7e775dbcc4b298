"""evaluation/analysis/heave_start.py: the z RMSE split and the first heave command."""


import numpy as np
import pytest

from evaluation.analysis import heave_start


def test_split_by_start_depth_and_the_pids_symmetric_heave_command():
    from auvstack.vehicle import load_vehicle
    from controller_node.controllers import PIDController
    from evaluation.rollout import evaluate, rollout

    vehicle = load_vehicle("mola")
    starts = np.array([[0, 0, 4, 0, 0, 0], [5, 0, 4, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                       [0, 5, 6, 0, 0, 0]], float)
    traj = rollout(PIDController(vehicle), starts, vehicle, None, 60)
    split = heave_start.heave_split(traj, starts)
    rmse_z = evaluate(traj).rmse_z
    assert split["at_goal_depth"] == pytest.approx(rmse_z[:2].mean())
    assert split["offset_2m"] == pytest.approx(rmse_z[2:].mean())
    # Both offset starts begin 2 m off and are closing by 1 s.
    assert 1.0 < split["e_z_offset"][1] < split["e_z_offset"][0] < 2.0
    # A pure heave start: the pseudo-inverse allocation drives the thrusters in equal
    # pairs, which is what the tool's second table compares a policy against.
    pwm = np.asarray(rollout(PIDController(vehicle), heave_start.PURE_HEAVE_START, vehicle,
                             None, 2).pwm)[0, 0]
    assert len(set(np.round(pwm[[0, 1, 6, 7]], 6))) == 1
    assert len(set(np.round(pwm[2:6], 6))) == 1
    assert pwm[0] > 1500 > pwm[2]
