"""evaluation/analysis/graded_speed_limit.py: a PID whose translational speed limit grows
with the distance to the goal, and the PID's per-row twist limit it rests on."""

import numpy as np
import pytest

from auvstack.vehicle import load_vehicle
from controller_node.pid import CascadedPID, load_gains
from evaluation.analysis import graded_speed_limit as graded
from evaluation.front import STIFF_GAINS

GOAL = np.array([0.0, 0.0, 4.0])
LEVEL = np.array([0.0, 0.0, 0.0, 1.0])


def fly_both(start: np.ndarray, steps: int = 40):
    """The plain stiff PID at ×0.7 and the graded one (D0 3 m, exponent 0.67, cap 2) side
    by side on the same states; their commanded twists, step by step."""
    vehicle = load_vehicle("mola")
    gains = load_gains(STIFF_GAINS).with_twist_limit(0.7)
    plain = CascadedPID(vehicle, gains, allocation="min-power")
    shaped = graded.GradedLimitPID(vehicle, gains, d0=3.0, exponent=0.67, cap=2.0)
    p = np.array([start], float)
    q, nu = LEVEL[None], np.zeros((1, 6))
    out = []
    for _ in range(steps):
        a = plain.twist_command(p, q, nu, GOAL, LEVEL)
        b = shaped.twist_command(p, q, nu, GOAL, LEVEL)
        out.append((a.copy(), b.copy(), gains.outer.output_limit))
    return out


def test_within_d0_the_graded_pid_is_the_pid_and_far_off_it_may_go_faster():
    for a, b, _ in fly_both([1.0, 1.0, 3.0]):  # 1.7 m off: inside D0
        np.testing.assert_array_equal(a, b)
    far = fly_both([-6.0, 5.0, 4.0])  # 7.8 m off: the limit is 3 m × (7.8 / 3)^0.67
    a, b, limit = far[-1]
    factor = min((np.hypot(6.0, 5.0) / 3.0) ** 0.67, 2.0)
    np.testing.assert_allclose(np.abs(a[0, :2]).max(), limit[:2].max(), rtol=1e-12)
    assert np.abs(b[0, :2]).max() > 1.5 * limit[:2].max()
    assert np.all(np.abs(b[0, :3]) <= factor * limit[:3] + 1e-12)
    np.testing.assert_allclose(b[0, 3:], a[0, 3:])  # the angular limit is the family's


def test_a_per_row_twist_limit_saturates_each_row_at_its_own_limit():
    vehicle = load_vehicle("mola")
    pid = CascadedPID(vehicle, load_gains(STIFF_GAINS))
    p = np.array([[-6.0, 0.0, 4.0], [-6.0, 0.0, 4.0]])
    q, nu = np.tile(LEVEL, (2, 1)), np.zeros((2, 6))
    limit = np.array([[0.1] * 6, [0.3] * 6])
    nu_d = pid.twist_command(p, q, nu, GOAL, LEVEL, limit)
    np.testing.assert_allclose(nu_d[:, 0], [0.1, 0.3])


def test_a_bad_member_or_grading_says_what_to_write():
    with pytest.raises(SystemExit, match=r"SCALE:D0:EXPONENT:CAP\[:FLOOR\]"):
        graded.parse_member("0.7:3")
    with pytest.raises(ValueError, match="CAP >= 1"):
        graded.GradedLimitPID(load_vehicle("mola"), load_gains(STIFF_GAINS), 3.0, 0.5, 0.5)


def test_graded_per_axis_with_a_floor_runs_slower_on_the_middle_metres():
    """--per-axis with FLOOR 0.5: each body axis's limit is ν_max × clip((|e_i| / D0)^k,
    0.5, cap); heave ungraded keeps ν_max, and the angular limit takes its own scale."""
    vehicle = load_vehicle("mola")
    gains = load_gains(STIFF_GAINS).with_twist_limit(0.8)
    pid = graded.GradedLimitPID(vehicle, gains, d0=2.0, exponent=0.5, cap=2.0, floor=0.5,
                                per_axis=True, heave_graded=False, angular_scale=0.75)
    limit = pid.graded_limit(np.array([[-8.0, 0.25, 3.0]]), LEVEL[None], GOAL, LEVEL)
    nu_max = gains.outer.output_limit
    np.testing.assert_allclose(limit[0, :3], nu_max[:3] * [2.0, 0.5, 1.0])
    np.testing.assert_allclose(limit[0, 3:], nu_max[3:] * 0.75)
    assert graded.parse_member("0.8:2:0.5:2:0.5") == (0.8, 2.0, 0.5, 2.0, 0.5)
    assert graded.parse_member("0.8:2:0.5:2")[-1] == 1.0
    with pytest.raises(ValueError, match="FLOOR <= 1"):
        graded.GradedLimitPID(vehicle, gains, 2.0, 0.5, 2.0, floor=1.5)
