"""Every config the repository ships still loads: the training recipes and ablation rows
(learning/config/, results/ablation/), the sweep files (sweeps/) and the PID gains files.
A key renamed in the code, or a file moved, fails here rather than an hour into
someone's `make sweep`."""

from pathlib import Path

import pytest

from auvstack.errors import ConfigError
from controller_node.pid import load_gains
from learning import REPO_ROOT as ROOT
from learning.sweep import load_sweep
from learning.train import load_config

GAINS_FILES = sorted(ROOT.glob("learning/config/pid_*.yaml"))
TRAINING_CONFIGS = sorted({*ROOT.glob("learning/config/*.yaml"),
                           *ROOT.glob("results/ablation/*.yaml")} - set(GAINS_FILES))
SWEEP_FILES = sorted(ROOT.glob("sweeps/*.yaml"))
# A second stage that starts from the first stage's checkpoint, which only a run makes.
NEEDS_A_RUN = {"results/ablation/cover_ea_stage2.yaml": "runs/tqc-ea-cover/final_model.zip"}


def _rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


def test_the_globs_find_the_shipped_files():
    names = {_rel(p) for p in TRAINING_CONFIGS}
    assert {"learning/config/train_tqc_hp.yaml", "learning/config/train_tqc_ea_robust.yaml",
            "results/ablation/robust_stiff_demo_ft_065_ea.yaml",
            "results/ablation/robust_tuned_demo_ea.yaml"} <= names
    assert "sweeps/robust_tqc.yaml" in {_rel(p) for p in SWEEP_FILES}
    assert "learning/config/pid_demo_hp_robust.yaml" in {_rel(p) for p in GAINS_FILES}


@pytest.mark.parametrize("path", TRAINING_CONFIGS, ids=_rel)
def test_training_config_loads(path):
    rel = _rel(path)
    if rel in NEEDS_A_RUN:
        with pytest.raises(ConfigError, match=NEEDS_A_RUN[rel]):
            load_config(rel)
        return
    cfg = load_config(rel)
    assert cfg["algo"] in ("tqc", "sac", "td3")


@pytest.mark.parametrize("path", SWEEP_FILES, ids=_rel)
def test_sweep_file_loads(path):
    sweep = load_sweep(path)
    assert sweep.trials
    assert len({t.name for t in sweep.trials}) == len(sweep.trials)


@pytest.mark.parametrize("path", GAINS_FILES, ids=_rel)
def test_gains_file_loads(path):
    load_gains(path)


# A shipped recipe that spells out the ablation row it came from, by its shipped name.
SHIPPED_ROWS = [("learning/config/train_tqc_hp.yaml", "tqc-hp",
                 "results/ablation/seeded_stiff_d24_sat_pi400_hp.yaml"),
                ("learning/config/train_tqc_hp_robust.yaml", "tqc-hp-robust",
                 "results/ablation/residual_hp.yaml"),
                ("learning/config/train_tqc_ea_robust.yaml", "tqc-ea-robust",
                 "results/ablation/residual_ea.yaml"),
                ("learning/config/train_tqc_ea_front.yaml", "tqc-ea-front",
                 "results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml")]
# What a shipped recipe adds to its row: the seed shipped, the base's scale at flight.
SHIPPED_EXTRAS = {"tqc-ea-front": {"seed": 16, "ship_base_twist_limit_scale": 0.735,
                                   "ship_compensate_delay_s": 0.035}}


@pytest.mark.parametrize(("recipe", "name", "row"), SHIPPED_ROWS, ids=lambda v: str(v))
def test_a_shipped_recipe_is_the_ablation_row_it_came_from(recipe, name, row):
    """The shipped config spells out the recipe that a chain of ablation rows ends in; the
    two must not drift apart, or the rows stop explaining the shipped policy."""
    shipped, ablation_row = load_config(recipe), load_config(row)
    assert shipped.pop("name") == name
    ablation_row.pop("name")
    extras = SHIPPED_EXTRAS.get(name, {})
    for key, value in extras.items():
        assert shipped.pop(key) == value
    if "seed" in extras:  # the seed shipped, not the row's
        shipped["seed"] = ablation_row["seed"]
    assert shipped == ablation_row
