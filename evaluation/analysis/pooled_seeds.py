"""One training recipe's seeds pooled over the sweeps that trained them.

    python evaluation/analysis/pooled_seeds.py TABLE.csv:GROUP [TABLE.csv:GROUP ...]
                       [--protocol grid]

Each TABLE.csv is a sweep table (``results/sweeps/NAME.csv``, ``make ship-sweep``) and
GROUP one of its trial groups; every pair names the same recipe trained on other seeds
(a replication on fresh seeds, say). Prints, per Table II metric, each table's seeds and
mean, then the pool's: its mean and sample standard deviation, exact from each table's
(seeds, mean, std), and a 95 % Student-t interval of the mean. The tables keep no
per-seed values, so their bootstrap intervals cannot be pooled; the t interval is the
one that needs only the moments.
"""

from __future__ import annotations

import csv
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from auvstack.metrics import TABLE_II_METRICS


@dataclass(frozen=True)
class Moments:
    seeds: int
    mean: float
    std: float  # sample standard deviation (ddof 1), 0 for one seed


def read_group(table: Path, group: str, protocol: str) -> dict[str, Moments]:
    """The moments of each metric of ``group`` on ``protocol`` in sweep table ``table``."""
    if not table.is_file():
        raise ConfigError(f"{table}: no such sweep table (make ship-sweep SWEEP=... writes it)")
    with table.open(newline="") as f:
        rows = [r for r in csv.DictReader(f)
                if r.get("group") == group and r.get("protocol") == protocol]
    found = {r["metric"]: Moments(int(r["seeds"]), float(r["mean"]), float(r["std"]))
             for r in rows if r["metric"] in TABLE_II_METRICS}
    missing = [m for m in TABLE_II_METRICS if m not in found]
    if missing:
        raise ConfigError(f"{table}: group {group!r} has no {protocol} row for "
                          f"{', '.join(missing)}")
    return found


def pool(parts: list[Moments]) -> Moments:
    """The moments of the union of disjoint samples from their own: N = Σ n_i,
    mean = Σ n_i m_i / N, (N - 1) s² = Σ [(n_i - 1) s_i² + n_i (m_i - mean)²]."""
    n = np.array([p.seeds for p in parts], dtype=float)
    m = np.array([p.mean for p in parts])
    s = np.array([p.std for p in parts])
    total = int(n.sum())
    mean = float((n * m).sum() / total)
    sum_squares = float(((n - 1) * s**2 + n * (m - mean) ** 2).sum())
    return Moments(total, mean, (sum_squares / (total - 1)) ** 0.5 if total > 1 else 0.0)


def t_interval(m: Moments, level: float = 0.95) -> tuple[float, float]:
    """The Student-t interval of the mean: mean ± t_{(1+level)/2, N-1} s / √N."""
    if m.seeds < 2:
        return m.mean, m.mean
    half = stats.t.ppf((1 + level) / 2, m.seeds - 1) * m.std / m.seeds**0.5
    return m.mean - half, m.mean + half


def parse_pair(text: str) -> tuple[Path, str]:
    table, sep, group = text.rpartition(":")
    if not sep or not table or not group:
        raise ConfigError(f"{text!r}: give TABLE.csv:GROUP")
    return Path(table), group


def report(pairs: list[tuple[Path, str]], protocol: str) -> list[str]:
    groups = [read_group(table, group, protocol) for table, group in pairs]
    head = [f"{table.stem}:{group}" for table, group in pairs]
    lines = [f"| metric | {' | '.join(head)} | pooled: mean ± std [95 % t interval] |",
             "|---|" + "---|" * (len(pairs) + 1)]
    for metric in TABLE_II_METRICS:
        parts = [g[metric] for g in groups]
        total = pool(parts)
        lo, hi = t_interval(total)
        cells = " | ".join(f"{p.mean:.4f} ({p.seeds})" for p in parts)
        lines.append(f"| {metric} | {cells} | {total.mean:.4f} ± {total.std:.4f} "
                     f"[{lo:.4f}, {hi:.4f}] ({total.seeds} seeds) |")
    return lines


def main(argv: list[str]) -> int:
    parser = OneLineArgumentParser(prog="pooled_seeds.py", description=__doc__.split("\n")[0])
    parser.add_argument("pairs", nargs="+", metavar="TABLE.csv:GROUP")
    parser.add_argument("--protocol", default="grid")
    args = parser.parse_args(argv)
    print("\n".join(report([parse_pair(p) for p in args.pairs], args.protocol)))
    return 0


if __name__ == "__main__":
    sys.exit(run_main("pooled_seeds.py", lambda: main(sys.argv[1:])))
