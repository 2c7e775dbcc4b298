"""evaluation/analysis/pooled_seeds.py: one recipe's seeds pooled from the moments of the
sweep tables that trained them."""

import csv

import numpy as np
import pytest
from scipy import stats

from auvstack.errors import ConfigError
from auvstack.metrics import TABLE_II_METRICS
from evaluation.analysis import pooled_seeds
from learning.sweep import METRICS


def write_table(path, group, samples):
    """A sweep table (learning.sweep's columns) with ``group``'s moments of ``samples``."""
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["group", "protocol", "metric", "seeds", "mean",
                                          "std", "ci95_low", "ci95_high"])
        w.writeheader()
        for metric in METRICS:
            w.writerow({"group": group, "protocol": "grid", "metric": metric,
                        "seeds": len(samples), "mean": samples.mean(),
                        "std": samples.std(ddof=1), "ci95_low": 0, "ci95_high": 0})


def test_the_pool_has_the_moments_and_t_interval_of_all_seeds_together(tmp_path):
    rng = np.random.default_rng(3)
    first, second = rng.normal(104.0, 2.0, 9), rng.normal(103.0, 2.5, 12)
    write_table(tmp_path / "a.csv", "recipe", first)
    write_table(tmp_path / "b.csv", "base", second)
    groups = [pooled_seeds.read_group(tmp_path / "a.csv", "recipe", "grid"),
              pooled_seeds.read_group(tmp_path / "b.csv", "base", "grid")]
    together = np.concatenate([first, second])
    pooled = pooled_seeds.pool([g["mean_power_w"] for g in groups])
    assert pooled.seeds == 21
    assert pooled.mean == pytest.approx(together.mean(), rel=1e-12)
    assert pooled.std == pytest.approx(together.std(ddof=1), rel=1e-12)
    lo, hi = pooled_seeds.t_interval(pooled)
    expected = stats.t.interval(0.95, 20, loc=together.mean(), scale=stats.sem(together))
    assert (lo, hi) == pytest.approx(expected, rel=1e-12)
    lines = pooled_seeds.report([(tmp_path / "a.csv", "recipe"), (tmp_path / "b.csv", "base")],
                                "grid")
    assert len(lines) == 2 + len(TABLE_II_METRICS) and "(21 seeds)" in lines[-1]


def test_a_missing_table_group_or_pair_is_named(tmp_path):
    write_table(tmp_path / "a.csv", "recipe", np.arange(3.0))
    with pytest.raises(ConfigError, match="no such sweep table"):
        pooled_seeds.read_group(tmp_path / "none.csv", "recipe", "grid")
    with pytest.raises(ConfigError, match="group 'other' has no grid row"):
        pooled_seeds.read_group(tmp_path / "a.csv", "other", "grid")
    with pytest.raises(ConfigError, match="give TABLE.csv:GROUP"):
        pooled_seeds.parse_pair("a.csv")
    assert pooled_seeds.main([f"{tmp_path / 'a.csv'}:recipe"]) == 0
