"""evaluation/analysis/base_scale.py: a residual policy flown on its base at another ν_max."""

import json
from pathlib import Path

import numpy as np
import pytest
from safetensors.numpy import save_file

from auvstack.errors import ConfigError
from controller_node.policy_export import FORMAT, MLPPolicy
from evaluation.analysis import base_scale
from tests.test_learned_limit import policy_file


def test_the_copy_flies_the_same_network_on_the_base_at_the_scaled_limit(tmp_path):
    source = tmp_path / "trial" / "policy.safetensors"
    source.parent.mkdir()
    source.write_bytes(Path(policy_file(tmp_path, "twist-limit")).read_bytes())
    assert base_scale.main([str(source), "--factor", "0.6/0.75",
                            "--out", str(tmp_path / "out")]) == 0
    before, after = MLPPolicy.load(source), MLPPolicy.load(tmp_path / "out" / "trial.safetensors")
    np.testing.assert_allclose(after.residual.gains.outer.output_limit,
                               before.residual.gains.outer.output_limit * 0.8, rtol=1e-12)
    np.testing.assert_array_equal(after.residual.gains.outer.kp, before.residual.gains.outer.kp)
    np.testing.assert_array_equal(after.residual.gains.inner.output_limit,
                                  before.residual.gains.inner.output_limit)
    assert after.residual.space == before.residual.space
    assert after.residual.fade_radius == before.residual.fade_radius
    for (w0, b0), (w1, b1) in zip(before.layers, after.layers, strict=True):
        np.testing.assert_array_equal(w0, w1)
        np.testing.assert_array_equal(b0, b1)


@pytest.mark.parametrize("text", ["0", "-0.5", "0.74/0", "3.5", "nan", "fast"])
def test_a_bad_factor_is_exit_2_in_one_line(tmp_path, capsys, text):
    with pytest.raises(ConfigError, match="--factor"):
        base_scale.parse_factor(text)
    path = policy_file(tmp_path, "twist-limit")
    assert base_scale.run_main("base_scale.py", lambda: base_scale.main(
        [path, "--factor", text, "--out", str(tmp_path / "out")])) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("base_scale.py: error: --factor") and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_a_policy_without_a_base_is_refused_naming_the_file(tmp_path):
    path = tmp_path / "plain.safetensors"
    rng = np.random.default_rng(0)
    save_file({"layers.0.weight": rng.normal(size=(8, 20)), "layers.0.bias": np.zeros(8)},
              str(path), metadata={"format": FORMAT, "metadata": json.dumps({})})
    with pytest.raises(ConfigError, match="plain.safetensors: not a residual policy"):
        base_scale.rescaled(path, 0.9, tmp_path / "out")
