"""The soft-approach PID: the attitude-stiff gains with a softer translational outer loop
(learning/pid_demonstrator.py --outer-linear, learning/pid_outer_gain.py)."""

import numpy as np
import pytest

from controller_node.pid import load_gains
from evaluation.front import STIFF_GAINS
from learning import pid_outer_gain as outer_gain
from learning.pid_demonstrator import main as write_gains

SOFT_GAINS = "learning/config/pid_demo_soft.yaml"


def test_kp_one_is_the_stiff_pid_and_below_one_only_the_position_loop_softens():
    np.testing.assert_allclose(outer_gain.soft_gains(1.0, 1.0).as_vector(),
                               load_gains(STIFF_GAINS).as_vector(), rtol=1e-12)
    stiff, soft = load_gains(STIFF_GAINS).with_twist_limit(0.75), outer_gain.soft_gains(0.75, 0.75)
    np.testing.assert_allclose(soft.outer.kp, stiff.outer.kp * [0.75, 0.75, 0.75, 1, 1, 1],
                               rtol=1e-12)
    np.testing.assert_allclose(soft.outer.output_limit, stiff.outer.output_limit)
    np.testing.assert_allclose(soft.inner.kp, stiff.inner.kp)


def test_the_shipped_soft_gains_are_what_the_demonstrator_script_writes(tmp_path, capsys):
    out = tmp_path / "soft.yaml"
    assert write_gains(["--outer-linear", "0", "--out", str(out)]) == 2
    assert "--outer-linear must be > 0" in capsys.readouterr().err and not out.exists()
    shipped = load_gains(SOFT_GAINS)
    np.testing.assert_allclose(shipped.as_vector(), outer_gain.soft_gains(1.0, 0.75).as_vector(),
                               rtol=1e-12)


def test_a_bad_member_says_what_to_write():
    assert outer_gain.parse_member("0.75:0.75") == (0.75, 0.75)
    for bad in ("0.75", "0.75:x", "0:1", "0.7:-1"):
        with pytest.raises(SystemExit, match="SCALE"):
            outer_gain.parse_member(bad)
