"""Training options for robust policies: actuation delay and the vehicle, checked at load."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_cli

from controller_node import task
from learning.env import AUVBatch, EnvConfig
from sim_node import core


@pytest.mark.parametrize("override,needle", [
    ("env.actuation_delay_s=[0.03, 0.02]", "env.actuation_delay_s"),
    ("env.actuation_delay_s=[0.0, 0.2]", "env.actuation_delay_s"),
    ("env.actuation_delay_s=0.02", "env.actuation_delay_s"),
    ("env.vehicle=submarine", "env.vehicle"),
    ("env.reward=tqc-hpp", "env.reward"),
    ("env.domain_randomization=maybe", "env.domain_randomization"),
])
def test_a_bad_training_option_exits_2_with_one_line(override, needle):
    r = run_cli("-m", "learning.train", "--config", "learning/config/train_tqc_hp.yaml",
                "--set", override)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert needle in lines[0]


def test_the_env_applies_each_action_late_by_its_delay():
    """A delayed env step is core.step with the previous command held for the delay."""
    delayed = AUVBatch(4, EnvConfig(actuation_delay_s=(0.02, 0.03)), seed=1)
    plain = AUVBatch(4, EnvConfig(), seed=1)
    for b in (delayed, plain):
        b.reset_indices(np.arange(4))
    np.testing.assert_array_equal(delayed.state.x, plain.state.x)
    start = delayed.state
    action = np.full((4, task.ACT_DIM), 0.5)
    delayed.step(action)
    plain.step(action)
    assert np.abs(delayed.state.x - plain.state.x).max() > 1e-6
    # with the same draws, the env's step is the core's delayed step
    again = AUVBatch(4, EnvConfig(actuation_delay_s=(0.02, 0.03)), seed=1)
    again.reset_indices(np.arange(4))
    draws = again.rng.bit_generator.state
    d = again.rng.uniform(0.02, 0.03, 4)  # the draws the step will make
    again.rng.bit_generator.state = draws
    again.step(action)
    ref = core.step(start, task.action_to_pwm(action), again.params,
                    pwm_before=task.action_to_pwm(np.zeros_like(action)), delay_s=d)
    np.testing.assert_array_equal(again.state.x, ref.x)
    assert np.all((d >= 0.02) & (d <= 0.03))
