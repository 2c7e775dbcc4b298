"""Eq. 5's terms (controller_node.task.reward_terms) and the metric-form calibration over a
residual recipe's base PID (learning.reward_calibration)."""

import numpy as np
import pytest

from controller_node import task
from learning import reward_calibration as calibration
from learning.env import AUVBatch, EnvConfig
from learning.train import load_config

METRIC_RECIPE = "results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml"


def test_metric_terms_by_hand():
    e_p = np.array([[1.0, -2.0, 0.5]])
    e_th = np.array([[0.3, 0.0, -0.4]])
    a, a_prev = np.full((1, 8), 0.5), np.full((1, 8), 0.25)
    terms = task.reward_terms("metric", e_p, e_th, a, a_prev, np.array([0.7]))
    np.testing.assert_allclose(terms, [[1.0, 4.0, 0.25, 0.25, 2.0, 0.7]])
    weights = task.RewardWeights((-1.0, -2.0, -3.0, -4.0, -0.5, -2.0))
    r = task.reward_metric(e_p, e_th, a, a_prev, weights, np.array([0.7]), scale=0.1)
    assert r[0] == pytest.approx(0.1 * (-1 - 8 - 0.75 - 1 - 1 - 1.4))
    with pytest.raises(ValueError, match="power_fraction"):
        task.reward_terms("metric", e_p, e_th, a, a_prev)
    with pytest.raises(ValueError, match="reward form 'watts' unknown"):
        task.reward_terms("watts", e_p, e_th, a, a_prev)


@pytest.mark.parametrize("form", task.REWARD_FORMS)
def test_the_env_reward_is_its_terms_weighted(form):
    env = dict(load_config(METRIC_RECIPE)["env"], reward_form=form, reward_scale=0.1)
    config = EnvConfig(**env)
    batch = AUVBatch(3, config, seed=1)
    batch.reset_indices(np.arange(3))
    rng = np.random.default_rng(0)
    for _ in range(5):
        r, _ = batch.step(rng.uniform(-1, 1, (3, config.action_dim)))
        np.testing.assert_allclose(r, 0.1 * batch.reward_terms @ np.array(config.weights.alpha),
                                   rtol=1e-5)
    assert np.all(batch.reward_terms >= 0)


def test_matching_alpha_makes_each_metric_term_add_up_to_the_paper_terms_total():
    alpha = (-4.0, -4.0, -3.0, -1.7, -0.8, -0.3)
    paper, metric = np.array([132, 170, 50, 18, 35, 800.0]), np.array([301, 381, 41, 18, 35, 0.0])
    matched = calibration.matching_metric_alpha(alpha, paper, metric)
    np.testing.assert_allclose((matched * metric)[:5], (np.array(alpha) * paper)[:5])
    assert matched[4] == pytest.approx(-0.8) and matched[5] == 0.0  # the same Σ|Δa|; no sum


def test_the_cli_prints_each_term_and_the_weights_to_paste(capsys):
    argv = [METRIC_RECIPE, "--episodes", "2", "--paper-alpha=-4,-4,-3,-1.7,-0.8,-0.3"]
    assert calibration.main(argv) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| ") and "---" not in line]
    assert len(rows) == 1 + len(task.REWARD_TERM_NAMES)
    for row in rows[1:]:
        s_paper, s_metric, alpha, total, matched = (float(c) for c in
                                                    row.rstrip(" |").split(" | ")[-5:])
        assert s_paper > 0 and s_metric > 0
        assert alpha * s_paper == pytest.approx(total, rel=1e-3)
        assert matched * s_metric == pytest.approx(total, rel=2e-2)  # printed to 3 digits
    assert "env.reward_form: metric with env.reward_weights: [" in out


@pytest.mark.parametrize("argv, message", [
    (["learning/config/train_tqc_ea.yaml"], "env.residual missing"),
    ([METRIC_RECIPE, "--paper-alpha=1,2"], "--paper-alpha '1,2': give six numbers <= 0"),
    ([METRIC_RECIPE, "--episodes", "0"], "--episodes 0: must be at least 1"),
    (["missing.yaml"], "missing.yaml"),
])
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys):
    assert calibration.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
