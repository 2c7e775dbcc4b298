"""evaluation/analysis/late_settling.py: late episodes and the hold's peak errors."""


import numpy as np
import pytest

from evaluation.analysis import late_settling


def test_an_attitude_excursion_late_in_the_hold_is_found_and_timed():
    from evaluation.rollout import Trajectories

    samples, n = 801, 3  # 40 s at 50 ms
    pos_err = np.zeros((samples, n, 3))
    att_err = np.zeros((samples, n, 3))
    pos_err[:20, :, 0] = 1.0  # all three approach for 1 s
    att_err[600, 1, 2] = 0.2  # episode 1: θ leaves its band once, at 30 s
    pos_err[:, 2, 0] = 1.0  # episode 2 never arrives
    pos_err[400:, 0, 2] = -0.02  # episode 0 holds 2 cm above the goal for the last 20 s
    traj = Trajectories(position=pos_err, quaternion=np.zeros((samples, n, 4)),
                        pos_err=pos_err, att_err=att_err, pwm=np.full((samples - 1, n, 8), 1500.0))
    r = late_settling.hold_report(traj)
    assert r["t_s"][0] == pytest.approx(1.0)
    # worst first: the one that never settles (outside at 40 s), then the excursion
    np.testing.assert_array_equal(r["late"], [2, 1])
    assert r["last_out_s"][1] == pytest.approx(30.0) and r["last_out_s"][2] == pytest.approx(40.0)
    assert r["peak_theta"][1] == pytest.approx(0.2) and r["peak_theta"][0] == 0.0
    assert r["peak_e_p"][2] == pytest.approx(1.0) and r["end_theta"][1] == 0.0
    np.testing.assert_allclose(r["hold_e_z"], [-0.02, 0.0, 0.0])
