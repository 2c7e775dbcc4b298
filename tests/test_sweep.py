"""Sweeps on Ray: the smoke sweep end to end, bad files, and resuming a killed sweep."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest
from conftest import PYTHON, ROOT, run_cli

from learning.sweep import aggregate, bootstrap_interval, load_sweep


def write(tmp_path, text):
    p = tmp_path / "sweep.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,needle", [
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1]\ncolour: red\n", "colour"),
    ("base: learning/recipes/nope.yaml\nseeds: [1]\n", "base"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: []\n", "seeds"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1, 1]\n", "seeds"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1]\ngrid: {env.reward: [tqc-hpp]}\n",
     "env.reward"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1]\ngrid: {learning_rat: [0.1]}\n",
     "learning_rat"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1]\nprotocols: [maze]\n", "protocols"),
    ("base: learning/recipes/tqc_hp.yaml\nseeds: [1]\ncpus_per_trial: 0\n", "cpus_per_trial"),
    ("base: []\nseeds: [1]\n", "base"),
    ("base: [learning/recipes/tqc_hp.yaml, learning/recipes/nope.yaml]\nseeds: [1]\n",
     "base[1]"),
    ("base: [learning/recipes/tqc_hp.yaml, learning/recipes/tqc_hp.yaml]\n"
     "seeds: [1]\n", "base"),
])
def test_a_bad_sweep_file_exits_2_with_one_line(tmp_path, capsys, text, needle):
    """learning.sweep's own main, in-process: a bad file fails before Ray starts."""
    from learning import sweep

    path = write(tmp_path, text)
    assert sweep.main([str(path), "--out", str(tmp_path / "out")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert needle in lines[0] and str(path) in lines[0]


def test_a_grid_makes_one_group_per_combination_and_seed(tmp_path):
    sweep = load_sweep(write(tmp_path, """
base: learning/recipes/tqc_hp.yaml
seeds: [1, 2, 3]
grid: {env.domain_randomization: [false, true], gamma: [0.99, 0.995]}
"""))
    assert len(sweep.trials) == 12 and len({t.group for t in sweep.trials}) == 4
    assert len({t.name for t in sweep.trials}) == 12


def test_several_bases_make_one_group_each_and_trials_start_seed_by_seed(tmp_path):
    sweep = load_sweep(write(tmp_path, """
base: [learning/recipes/tqc_hp.yaml, learning/recipes/tqc_ea.yaml]
seeds: [1, 2]
grid: {gamma: [0.98, 0.99]}
"""))
    assert [(t.base.name, t.seed) for t in sweep.trials] == [
        ("tqc_hp.yaml", 1), ("tqc_hp.yaml", 1), ("tqc_ea.yaml", 1),
        ("tqc_ea.yaml", 1), ("tqc_hp.yaml", 2), ("tqc_hp.yaml", 2),
        ("tqc_ea.yaml", 2), ("tqc_ea.yaml", 2)]
    assert sweep.trials[0].group == "tqc_hp,gamma=0.98"
    assert sweep.trials[0].name == "tqc_hp_gamma_0.98-seed1"
    assert len({t.name for t in sweep.trials}) == 8


def test_the_table_gives_mean_std_and_a_bootstrap_interval_over_seeds(tmp_path):
    sweep = load_sweep(write(tmp_path, "base: learning/recipes/tqc_hp.yaml\n"
                                       "seeds: [1, 2, 3]\n"))
    values = [0.30, 0.28, 0.35]
    results = {t.name: {"protocols": {"grid": {m: v for m in
                                               ("rmse_x", "rmse_y", "rmse_z", "rmse_theta",
                                                "settling_time_s", "mean_power_w",
                                                "settled_fraction")}}}
               for t, v in zip(sweep.trials, values, strict=True)}
    row = next(r for r in aggregate(sweep, results) if r["metric"] == "rmse_z")
    assert row["seeds"] == 3 and row["mean"] == pytest.approx(np.mean(values))
    assert row["std"] == pytest.approx(np.std(values, ddof=1))
    assert min(values) <= row["ci95_low"] < row["mean"] < row["ci95_high"] <= max(values)
    assert bootstrap_interval(np.array([0.3])) == (0.3, 0.3)


@pytest.mark.training
def test_a_killed_smoke_sweep_resumes_without_running_a_finished_trial_again(procs, tmp_path):
    """The smoke sweep end to end on a local Ray, killed after its first trial and started
    again: the finished trial is skipped, the other runs, the table has both."""
    path = write(tmp_path, (ROOT / "sweeps" / "smoke.yaml").read_text()
                 .replace("cpus_per_trial: 1", "cpus_per_trial: 2"))  # one trial at a time
    out = tmp_path / "out"
    cmd = [PYTHON, "-m", "learning.sweep", str(path), "--out", str(out)]
    first = procs.start(*cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300  # a slow machine's Ray start and first trial
    while not list(out.glob("*/*/result.json")) and time.monotonic() < deadline:
        time.sleep(0.1)
    done = list(out.glob("*/*/result.json"))
    assert done, "no trial finished"
    os.killpg(first.pid, signal.SIGKILL)
    first.wait()
    stamps = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in done}
    r = run_cli(*cmd[1:], timeout=240)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    for p, (mtime, data) in stamps.items():
        assert p.stat().st_mtime_ns == mtime and p.read_bytes() == data
        assert f"{p.parent.name}: done before, skipped" in r.stdout
    assert len(list(out.glob("*/*/result.json"))) == 2
    smoke = out / "smoke"
    for seed in (1, 2):
        result = json.loads((smoke / f"base-seed{seed}" / "result.json").read_text())
        assert result["seed"] == seed and 0 <= result["protocols"]["grid"]["settled_fraction"] <= 1
        assert (smoke / f"base-seed{seed}" / "policy.safetensors").is_file()
    table = (smoke / "table.md").read_text()
    assert "| base | 2 |" in table and "[" in table
    csv = (smoke / "table.csv").read_text().splitlines()
    assert csv[0].startswith("group,protocol,metric,seeds,mean,std,ci95_low,ci95_high")
    assert "2/2 done" in r.stdout


def test_the_robustness_protocol_reports_each_case_group_over_seeds(tmp_path):
    from learning.sweep import write_tables

    sweep = load_sweep(write(tmp_path, "base: learning/recipes/tqc_hp.yaml\n"
                                       "seeds: [1, 2]\nprotocols: [robustness]\n"))
    per_seed = [{"payload: settled": 1.0, "payload: hold m": 0.02, "payload: hold rad": 0.01,
                 "payload: t_s": 6.0, "payload: power": 140.0,
                 "current: settled": 0.9, "current: hold m": 0.10, "current: hold rad": 0.02},
                {"payload: settled": 0.8, "payload: hold m": 0.04, "payload: hold rad": 0.03,
                 "payload: t_s": 6.4, "payload: power": 160.0,
                 "current: settled": 1.0, "current: hold m": float("nan"),
                 "current: hold rad": float("nan")}]
    results = {t.name: {"protocols": {"robustness": r}}
               for t, r in zip(sweep.trials, per_seed, strict=True)}
    rows = aggregate(sweep, results)
    payload = next(r for r in rows if r["metric"] == "payload: settled")
    assert payload["seeds"] == 2 and payload["mean"] == pytest.approx(0.9)
    hold = next(r for r in rows if r["metric"] == "current: hold m")
    assert np.isnan(hold["mean"])  # a seed where nothing settled is not averaged away
    text = write_tables(sweep, rows, tmp_path).read_text()
    assert "| base | payload | 2 | 0.900 ± 0.141" in text and "| base | current | 2 |" in text
    assert "| 6.200 ± 0.283 [6.000, 6.400] | 150.000 ± 14.142" in text
    assert text.count("| base | current | 2 |") == 1 and "| – | – |" in text  # no t_s, power


def test_group_metrics_reduces_each_case_group_to_its_worst_case_and_says_each_case(
        monkeypatch):
    import evaluation.robustness as robustness
    from auvstack.vehicle import load_vehicle

    vehicle = load_vehicle("mola")
    cases = robustness.cases(vehicle)

    def fly(case, name, power, nominal):  # thruster k failed settles 729 - k episodes
        failed = case.label.startswith("thruster ")
        k = int(case.label.split()[1]) if failed else 0
        return {"settled": 729 - k, "episodes": 729, "final_m": 0.01 * k,
                "final_rad": 0.002 * k, "settling_time_s": (6.0 + k, 0.0),
                "mean_power_w": (100.0 + k, 0.0)}

    monkeypatch.setattr(robustness, "fly", fly)
    lines = []
    out = robustness.group_metrics("pid", vehicle, lines.append)
    assert len(lines) == len(cases) == 20
    assert lines[2] == "robustness 3/20: thruster 1 failed: settled 728/729"
    assert out["failed thruster: settled"] == pytest.approx(721 / 729)  # thruster 8
    assert out["failed thruster: hold m"] == pytest.approx(0.08)
    assert out["failed thruster: t_s"] == 14.0 and out["failed thruster: power"] == 108.0
    assert out["payload: settled"] == 1.0 and out["current: hold rad"] == 0.0
    groups = dict.fromkeys(c.group for c in cases)
    assert set(out) == {f"{g}: {k}" for g in groups
                        for k in ("settled", "hold m", "hold rad", "t_s", "power")}


def test_finished_only_tables_the_finished_trials_and_ship_copies_the_table(tmp_path,
                                                                          monkeypatch, capsys):
    import learning.sweep as sweep_module

    path = write(tmp_path, "name: part\nbase: learning/recipes/tqc_hp.yaml\n"
                           "seeds: [1, 2, 3]\n")
    out = tmp_path / "out"
    assert sweep_module.main([str(path), "--out", str(out), "--finished-only"]) == 2
    err = capsys.readouterr().err
    assert "no trial" in err and len(err.splitlines()) == 1
    grid = {m: 0.3 for m in sweep_module.METRICS}
    for seed in (1, 3):  # seed 2 still training: no result.json
        (out / "part" / f"base-seed{seed}").mkdir(parents=True)
        (out / "part" / f"base-seed{seed}" / "result.json").write_text(
            json.dumps({"seed": seed, "protocols": {"grid": grid}}))
    monkeypatch.setattr(sweep_module, "SHIPPED_DIR", tmp_path / "shipped")
    assert sweep_module.main([str(path), "--out", str(out), "--finished-only", "--ship"]) == 0
    shipped = (tmp_path / "shipped" / "part.md").read_text()
    assert "| base | 2 | 0.300 ± 0.000" in shipped and "2 of 3 trials finished" in shipped
    assert (tmp_path / "shipped" / "part.csv").read_text().startswith("group,protocol")


@pytest.mark.parametrize("text,spec,needle", [
    ("seeds: [2]\n", "base-seed2=tqc-hp", "seed 1, the trial's seed is 2"),
    ("seeds: [1]\nset: {gamma: 0.98}\n", "base-seed1=tqc-hp", "gamma is 0.99, the trial's 0.98"),
    ("seeds: [1]\n", "base-seed1=tqc-ea", "tqc_ea was not trained by the trial's recipe"),
    ("seeds: [1]\n", "base-seed3=tqc-hp", "no trial base-seed3"),
    ("seeds: [1]\n", "base-seed1=runs/no-such-run", "no policy.safetensors in runs/no-such-run"),
    ("seeds: [1]\n", "base-seed1", "expected TRIAL=POLICY"),
])
def test_adopt_refuses_a_run_of_another_seed_or_recipe_with_one_line(tmp_path, capsys, text,
                                                                     spec, needle):
    from learning import sweep

    path = write(tmp_path, "base: learning/recipes/tqc_hp.yaml\n" + text)
    out = tmp_path / "out"
    assert sweep.main([str(path), "--out", str(out), "--adopt", spec, "--finished-only"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert needle in lines[0] and "--adopt" in lines[0]
    assert not list(out.glob("*/*/result.json"))


def _training_run_folder(tmp_path, meta_edit=None):
    """A training run's layout, as a sweep's trial leaves it: meta.json records the config
    (no config.yaml), beside the checkpoint and the replay buffer."""
    import shutil

    run = tmp_path / "other-sweep" / "base-seed1"
    run.mkdir(parents=True)
    shipped = ROOT / "controller_node" / "models" / "tqc_hp"
    shutil.copyfile(shipped / "policy.safetensors", run / "policy.safetensors")
    meta = json.loads((shipped / "meta.json").read_text())
    (run / "meta.json").write_text(json.dumps(meta_edit(meta) if meta_edit else meta))
    for leftover in ("checkpoint.json", "replay_buffer.pkl", "result.json"):
        (run / leftover).write_text("{}")
    return run


def test_a_training_run_folder_is_adopted_from_its_meta_json_without_its_checkpoint(
        tmp_path, monkeypatch):
    import learning.sweep as sweep_module

    run = _training_run_folder(tmp_path)
    path = write(tmp_path, "name: again\nbase: learning/recipes/tqc_hp.yaml\n"
                           "seeds: [1]\nprotocols: [robustness]\n")
    flown = []
    monkeypatch.setattr(sweep_module, "evaluate_policy", lambda policy, protocol, vehicle,
                        say: flown.append((policy.parent.name, protocol, vehicle))
                        or {"nominal: settled": 1.0})
    out = tmp_path / "out"
    assert sweep_module.main([str(path), "--out", str(out), "--finished-only",
                              "--adopt", f"base-seed1={run}"]) == 0
    assert flown == [("base-seed1", "robustness", "mola")]
    folder = out / "again" / "base-seed1"
    assert sorted(p.name for p in folder.iterdir()) == ["meta.json", "policy.safetensors",
                                                        "result.json"]
    assert json.loads((folder / "result.json").read_text())["adopted"] == str(run)


def test_adopt_refuses_a_run_whose_meta_json_has_no_config_with_one_line(tmp_path, capsys):
    from learning import sweep

    run = _training_run_folder(tmp_path, lambda meta: {k: v for k, v in meta.items()
                                                       if k != "config"})
    path = write(tmp_path, "base: learning/recipes/tqc_hp.yaml\nseeds: [1]\n")
    assert sweep.main([str(path), "--out", str(tmp_path / "out"), "--adopt",
                       f"base-seed1={run}", "--finished-only"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert "meta.json has no training config" in lines[0] and "--adopt" in lines[0]


def test_an_adopted_shipped_policy_is_evaluated_as_its_trial_and_not_trained(tmp_path, capsys):
    from learning import sweep

    path = write(tmp_path, "name: adopt\nbase: learning/recipes/tqc_hp.yaml\n"
                           "seeds: [1]\nprotocols: [grid]\n")
    out = tmp_path / "out"
    assert sweep.main([str(path), "--out", str(out), "--adopt", "base-seed1=tqc-hp"]) == 0
    stdout = capsys.readouterr().out
    assert "base-seed1: adopted" in stdout and "done before, skipped" in stdout
    result = json.loads((out / "adopt" / "base-seed1" / "result.json").read_text())
    assert result["adopted"] == "controller_node/models/tqc_hp" and result["seed"] == 1
    table = (out / "adopt" / "table.md").read_text()
    assert "base-seed1 = `controller_node/models/tqc_hp`" in table
    assert not (out / "adopt" / "base-seed1" / "checkpoint.json").exists()  # nothing trained
    table_ii = json.loads((ROOT / "results" / "summary.json").read_text())["TQC-HP"]
    grid = result["protocols"]["grid"]
    for metric in ("rmse_z", "rmse_theta", "settling_time_s", "mean_power_w"):
        assert grid[metric] == pytest.approx(table_ii[metric][0], rel=1e-9)
    assert grid["settled_fraction"] == 1.0


def test_a_case_group_newer_than_a_trial_is_tabled_over_the_trials_that_have_it(tmp_path):
    sweep = load_sweep(write(tmp_path, "base: learning/recipes/tqc_hp.yaml\n"
                                       "seeds: [1, 2]\nprotocols: [robustness]\n"))
    older = {"payload: settled": 1.0}
    newer = {"payload: settled": 0.8, "latency 50 ms, compensated: settled": 1.0}
    results = {t.name: {"protocols": {"robustness": r}}
               for t, r in zip(sweep.trials, [older, newer], strict=True)}
    rows = {r["metric"]: r for r in aggregate(sweep, results)}
    assert rows["payload: settled"]["seeds"] == 2
    assert rows["latency 50 ms, compensated: settled"]["seeds"] == 1
