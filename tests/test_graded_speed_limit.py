"""A PID whose translational speed limit grows with the distance to the goal (a gains
file's ``graded_limit``, controller_node/pid.py), the per-row twist limit it rests on, and
evaluation/analysis/graded_speed_limit.py, which flies and writes such gains."""

from dataclasses import replace

import numpy as np
import pytest
import yaml

from auvstack.errors import ConfigError
from auvstack.vehicle import load_vehicle
from controller_node.pid import CascadedPID, GradedLimit, gains_from_dict, load_gains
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
    shaped = CascadedPID(vehicle, replace(gains, graded_limit=GradedLimit(3.0, 0.67, 2.0)))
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
    np.testing.assert_array_equal(pid.last_twist_limit, limit)


def test_graded_per_axis_with_a_floor_runs_slower_on_the_middle_metres():
    """--per-axis with FLOOR 0.5: each body axis's limit is ν_max × clip((|e_i| / D0)^k,
    0.5, cap); heave ungraded keeps ν_max, and the angular limit takes its own scale."""
    vehicle = load_vehicle("mola")
    stiff = load_gains(STIFF_GAINS)
    gains = graded.graded_gains(stiff, 0.8, d0=2.0, exponent=0.5, cap=2.0, floor=0.5,
                                per_axis=True, heave_graded=False, angular_scale=0.75)
    pid = CascadedPID(vehicle, gains)
    limit = pid.twist_limit(np.array([[-8.0, 0.25, 3.0]]), LEVEL[None], GOAL, LEVEL)
    nu_max = stiff.with_twist_limit(0.8).outer.output_limit
    np.testing.assert_allclose(limit[0, :3], nu_max[:3] * [2.0, 0.5, 1.0])
    np.testing.assert_allclose(limit[0, 3:], nu_max[3:] * 0.75)
    assert graded.parse_member("0.8:2:0.5:2:0.5") == (0.8, 2.0, 0.5, 2.0, 0.5)
    assert graded.parse_member("0.8:2:0.5:2")[-1] == 1.0


def test_a_graded_limit_travels_in_the_gains_file_and_keeps_its_twist_limit_scale(tmp_path):
    """--write writes the member's gains; loaded back (and at a ν_max scale, as the front
    and a residual's base take it) it flies the limit the script's member flies."""
    out = tmp_path / "graded.yaml"
    assert graded.main(["--gains", "learning/config/pid_demo_soft.yaml", "--per-axis",
                        "--heave-ungraded", "--angular-scale", "0.75", "--write", str(out),
                        "1:1.853:0.5:1.836:0.459"]) == 0
    written = load_gains(out)
    assert written.graded_limit == GradedLimit(1.853, 0.5, 1.836, 0.459, True,
                                               ("surge", "sway"))
    member = graded.graded_gains(load_gains("learning/config/pid_demo_soft.yaml"), 0.8,
                                 1.853, 0.5, 1.836, 0.459, True, False, 0.75)
    scaled = written.with_twist_limit(0.8)
    assert scaled.graded_limit == member.graded_limit
    np.testing.assert_allclose(scaled.outer.output_limit, member.outer.output_limit)
    assert gains_from_dict(member.to_dict(), "round trip").to_dict() == member.to_dict()
    # the shipped base of the graded residual recipes is this file
    shipped = load_gains("learning/config/pid_demo_soft_graded.yaml")
    assert shipped.to_dict() == written.to_dict()


@pytest.mark.parametrize("graded_limit, key", [
    ({"d0": 0.0, "exponent": 0.5, "cap": 2.0}, "graded_limit"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 0.5}, "graded_limit"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 2.0, "floor": 1.5}, "graded_limit"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 2.0, "dofs": ["yaw"]}, "graded_limit"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 2.0, "dofs": "surge"}, "graded_limit.dofs"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 2.0, "per_axis": "yes"}, "graded_limit.per_axis"),
    ({"d0": "far", "exponent": 0.5, "cap": 2.0}, "graded_limit.d0"),
    ({"d0": 2.0, "exponent": 0.5}, "graded_limit.cap"),
    ({"d0": 2.0, "exponent": 0.5, "cap": 2.0, "speed": 1}, "graded_limit.speed"),
])
def test_a_bad_graded_limit_names_the_file_and_its_key(tmp_path, graded_limit, key):
    doc = yaml.safe_load(open(STIFF_GAINS))
    doc["graded_limit"] = graded_limit
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as err:
        load_gains(path)
    assert str(path) in str(err.value) and key in str(err.value)


def test_a_bad_member_says_what_to_write():
    with pytest.raises(SystemExit, match=r"SCALE:D0:EXPONENT:CAP\[:FLOOR\]"):
        graded.parse_member("0.7:3")
    with pytest.raises(SystemExit, match="member '0.7:3:0.5:0.5'.*cap >= 1"):
        graded.main(["0.7:3:0.5:0.5"])
    with pytest.raises(SystemExit, match="--write takes one member"):
        graded.main(["--write", "x.yaml", "0.7:3:0.5:2", "0.8:3:0.5:2"])
