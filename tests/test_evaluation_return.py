"""The paper's return scored on any controller's trajectory (evaluation.rollout)."""

from __future__ import annotations

import numpy as np
import pytest

from controller_node import task
from evaluation.rollout import Trajectories, paper_return


def test_paper_return_sums_the_training_reward_by_hand():
    # One episode, two steps: errors after each step and the PWM that produced them.
    pos_err = np.array([[[1.0, 0, 0]], [[0.5, 0, 0]], [[0.0, -2.0, 0]]])  # (K+1, N, 3)
    att_err = np.array([[[0.0, 0, 0]], [[0.0, 0, 0.3]], [[0.0, 0, 0]]])
    pwm = np.array([[[1900.0] * 8], [[1700.0] * 8]])  # a = 1, then 0.5
    traj = Trajectories(position=pos_err, quaternion=np.zeros((3, 1, 4)), pos_err=pos_err,
                        att_err=att_err, pwm=pwm)
    step1 = -4 * 0.5 - 1.8 * 0.3 - 1.0 * 8 * 1.0
    step2 = -4 * 2.0 - 1.0 * 8 * 0.5
    assert paper_return(traj, task.TQC_HP, 1.0)[0] == pytest.approx(step1 + step2)
    ea = paper_return(traj, task.TQC_EA, 0.1)[0]
    assert ea == pytest.approx(0.1 * (-4 * 0.5 - 1.7 * 0.3 - 0.8 * 8 - 0.3 * 8
                                      - 4 * 2.0 - 0.8 * 4 - 0.3 * 4))
