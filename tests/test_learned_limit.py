"""evaluation/analysis/learned_limit.py: the factors a twist-limit or twist-gain policy flies."""

import json

import numpy as np
import pytest
from safetensors.numpy import save_file

from auvstack.errors import ConfigError
from controller_node import task
from controller_node.policy_export import FORMAT
from evaluation.analysis import learned_limit
from learning.env import EnvConfig
from tests.test_residual import GAINS, random_policy


def policy_file(tmp_path, space: str) -> str:
    spec = EnvConfig(observation="integral", residual={
        "gains": GAINS, "scale": 1.0, "space": space, "allocation": "min-power",
        "fade_radius": 0.25}).residual_spec()
    policy = random_policy(task.OBSERVATIONS["integral"] + spec.base_dim, spec)
    tensors = {}
    for i, (w, b) in enumerate(policy.layers):
        tensors[f"layers.{i}.weight"], tensors[f"layers.{i}.bias"] = w, b
    path = tmp_path / f"{space}.safetensors"
    save_file(tensors, str(path), metadata={"format": FORMAT,
                                            "metadata": json.dumps(policy.metadata)})
    return str(path)


@pytest.mark.parametrize("space", ["twist-limit", "twist-gain"])
def test_the_factors_are_powers_of_two_within_kappa_and_one_at_the_goal(tmp_path, space):
    starts = learned_limit.STARTS[[0, 2]]  # 5 m off; at the goal, rolled
    distance, factor = learned_limit.limit_factors(policy_file(tmp_path, space),
                                                   starts, steps=30)
    assert distance.shape == (30, 2) and factor.shape == (30, 2, 6)
    np.testing.assert_allclose(distance[0], [5.0, 0.0], atol=1e-9)
    assert np.all((factor >= 0.5) & (factor <= 2.0))
    np.testing.assert_allclose(factor[0, 1], 1.0)  # faded out at the goal
    assert np.abs(factor[:, 0] - 1.0).max() > 0.05


def test_a_policy_of_another_space_is_refused_naming_the_file(tmp_path):
    path = policy_file(tmp_path, "twist")
    with pytest.raises(ConfigError, match="twist-limit or twist-gain space"):
        learned_limit.limit_factors(path)
