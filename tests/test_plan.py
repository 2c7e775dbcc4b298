"""Missions that know their energy: the plan, the energy check before a flight, and the
return home the battery calls while flying."""

from __future__ import annotations

import csv
import os
import re
import subprocess

import pytest
from conftest import PYTHON, ROOT, fresh_lcm_url, run_cli

from auvstack import VEHICLES_DIR
from auvstack.vehicle import load_vehicle
from controller_node.controllers import shipped_controllers
from evaluation.plan import build
from mission_runner.energy import ReturnModel
from mission_runner.mission_file import load_mission
from mission_runner.plan import plan_mission

DATA = ROOT / "tests" / "data"
SURVEY = ROOT / "missions" / "survey.yaml"
OUT_AND_BACK = DATA / "out_and_back.yaml"
SURVEY_SHORT = DATA / "survey_short.yaml"
#: MOLA's file with a 4 Wh battery: 3.2 Wh above its 0.8 Wh reserve, where the out-and-back
#: mission needs 4.7 Wh (its plan); the return from its far end alone needs about 3 Wh.
SMALL_CAPACITY_WH = 4.0


def small_battery_vehicle(tmp_path):
    text = (VEHICLES_DIR / "mola.yaml").read_text()
    assert "  capacity_wh: 532.8\n" in text
    path = tmp_path / "mola_small_battery.yaml"
    path.write_text(text.replace("  capacity_wh: 532.8\n",
                                 f"  capacity_wh: {SMALL_CAPACITY_WH}\n"))
    return path


def fly(tmp_path, mission, *extra, timeout=240):
    env = dict(os.environ, MOLA_RUNS_DIR=str(tmp_path / "runs"), PYTHONUNBUFFERED="1")
    r = subprocess.run([PYTHON, "-m", "mission_runner.fly", str(mission), "--lockstep",
                        "--lcm-url", fresh_lcm_url(), *extra],
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT, env=env)
    runs = list((tmp_path / "runs" / "missions").glob("*"))
    legs = list(csv.DictReader((runs[0] / "legs.csv").open())) if runs else []
    return r, legs


def plan_pid(mission, vehicle="mola", supply="nominal"):
    v = load_vehicle(vehicle)
    return plan_mission(mission, v, {"pid": build("pid", v)}, supply)[0]


# --- in-process --------------------------------------------------------------------------

def test_the_return_model_is_the_line_over_every_flown_return():
    model = ReturnModel.from_legs([0.0, 2.0, 10.0, 14.0], [0.1, 0.5, 1.6, 1.9])
    assert model.fixed_wh == pytest.approx(0.1)
    assert model.per_metre_wh == pytest.approx(0.2)  # (0.5 - 0.1) / 2, the steepest
    assert all(model.energy_wh(d) >= e - 1e-12 for d, e in [(2, 0.5), (10, 1.6), (14, 1.9)])
    assert ReturnModel.parse(model.text()) == model
    with pytest.raises(Exception, match="FIXED_WH,WH_PER_M"):
        ReturnModel.parse("1.5")


def test_the_plan_flies_the_runners_legs_and_fails_a_refused_goal_at_once(tmp_path):
    path = tmp_path / "refused.yaml"
    path.write_text("start: {position: [0, 0, 4], yaw_deg: 0}\n"
                    "defaults: {hold_s: 1, timeout_s: 30, on_timeout: continue}\n"
                    "waypoints:\n  - {position: [3, 0, 4], yaw_deg: 0}\n"
                    "  - {position: [0, 0, 150]}\n  - {position: [0, 0, 4], yaw_deg: 0}\n")
    plan = plan_pid(load_mission(path))
    outcomes = [leg.outcome for leg in plan.legs]
    assert outcomes[0] == "reached" and outcomes[2] == "reached"
    assert outcomes[1].startswith("refused") and "depth" in outcomes[1]
    assert plan.legs[1].start_s == plan.legs[1].end_s  # refused as it starts
    assert plan.energy_j == pytest.approx(sum(leg.energy_j for leg in plan.legs))
    assert 0 < plan.battery_drawn_wh and plan.state_of_charge_end < 1.0


def test_a_current_costs_energy_and_a_sagging_battery_changes_the_flight():
    mission = load_mission(OUT_AND_BACK)
    calm = plan_pid(mission)
    from dataclasses import replace

    drift = plan_pid(replace(mission, current_ne=(0.0, 0.25)))
    assert drift.energy_j > 1.1 * calm.energy_j  # holding a cross-current
    on_battery = plan_pid(mission, supply="battery")
    assert on_battery.reached == calm.reached == 4
    assert on_battery.energy_j != calm.energy_j


# --- make plan ---------------------------------------------------------------------------

def test_make_plan_prints_every_shipped_controllers_time_energy_charge_and_reserve():
    r = run_cli("-m", "evaluation.plan", str(SURVEY), timeout=300)
    assert r.returncode == 0, r.stderr
    names = shipped_controllers(load_vehicle("mola").name)
    assert len(names) == 5
    pattern = re.compile(r"^  (\S+): 9/9 waypoints in ([\d.]+) s, ([\d.]+) kJ \(([\d.]+) Wh "
                         r"from the battery\), charge 100\.0 % -> ([\d.]+) %, ([\d.]+) Wh left, "
                         r"reserve ([\d.]+) Wh holds")
    rows = {m.group(1): m for m in map(pattern.match, r.stdout.splitlines()) if m}
    assert sorted(rows) == sorted(names), r.stdout
    for m in rows.values():
        time_s, kj, wh, charge = (float(m.group(i)) for i in (2, 3, 4, 5))
        assert 60 < time_s < 150 and 15 < kj < 60 and 90 < charge < 100
        # the battery gives the thrusters' energy and its R_0's heat: on the survey's mean
        # 480 W, with peaks over 2 kW (140 A), about 6 % more
        assert kj / 3.6 < wh < 1.1 * kj / 3.6
    # the paper's energy-aware policy spends less than the PID on the survey too
    assert float(rows["tqc-ea"].group(3)) < 0.8 * float(rows["pid"].group(3))
    print(r.stdout)


# --- the plan against the lockstep run, the energy check, the return home ---------------

def test_the_plan_agrees_with_the_lockstep_run_within_3_percent_current_and_all(tmp_path):
    """A survey (tests/data/survey_short.yaml: the shipped survey's pattern at 30 s of sim time
    instead of 83 s, in a cross-current), flown over LCM in lockstep (``make run-mission
    ARGS=--lockstep``) by the PID, against its plan. The file's current reaches both: the
    lockstep run lies closer to the plan in the current than to the plan without it."""
    r, legs = fly(tmp_path, SURVEY_SHORT, "--controller", "pid")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "energy check: pid: 5/5 waypoints" in r.stdout
    lockstep_j = sum(float(leg["energy_j"]) for leg in legs)
    lockstep_s = float(legs[-1]["end_s"])
    mission = load_mission(SURVEY_SHORT)
    assert mission.current_ne == (0.1, 0.05)
    planned = plan_pid(mission)
    from dataclasses import replace

    calm = plan_pid(replace(mission, current_ne=(0.0, 0.0)))
    energy_gap = abs(lockstep_j - planned.energy_j) / planned.energy_j
    time_gap = abs(lockstep_s - planned.end_s) / planned.end_s
    print(f"{mission.name} in 0.1 N 0.05 E m/s, PID: plan {planned.end_s:.2f} s "
          f"{planned.energy_j:.0f} J, lockstep {lockstep_s:.2f} s {lockstep_j:.0f} J: energy "
          f"{100 * energy_gap:.2f} %, time {100 * time_gap:.2f} %; the plan without the "
          f"current {calm.energy_j:.0f} J")
    assert energy_gap < 0.03 and time_gap < 0.03
    assert abs(lockstep_j - planned.energy_j) < 0.5 * abs(lockstep_j - calm.energy_j)


def test_the_energy_check_refuses_a_mission_that_would_eat_into_the_reserve(tmp_path):
    vehicle = small_battery_vehicle(tmp_path)
    r, _ = fly(tmp_path, OUT_AND_BACK, "--vehicle", str(vehicle))
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert str(OUT_AND_BACK) in lines[0] and "reserve" in lines[0]
    assert "--no-energy-check" in lines[0]
    assert not (tmp_path / "runs").exists()  # nothing was launched


def test_forced_the_runner_turns_home_in_time_and_arrives_with_the_reserve_intact(tmp_path):
    vehicle = small_battery_vehicle(tmp_path)
    r, legs = fly(tmp_path, OUT_AND_BACK, "--vehicle", str(vehicle), "--no-energy-check")
    out = r.stdout
    warnings = [line for line in r.stderr.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "--no-energy-check" in warnings[0], r.stderr
    assert r.returncode == 1, out[-3000:]
    turned = [line for line in out.splitlines() if "] battery: " in line]
    assert len(turned) == 1 and "flying home" in turned[0], out[-3000:]
    outcomes = [(leg["leg"], leg["outcome"]) for leg in legs]
    assert outcomes[-1] == ("home", "reached")
    assert ("3", "reached") not in outcomes  # the far end (18 m) was never flown to
    left, reserve = map(float, re.search(r"battery ([\d.]+) Wh left \(reserve ([\d.]+) Wh\)",
                                         out).groups())
    print(turned[0].split("] ", 1)[1])
    print(f"arrived home with {left:.2f} Wh, reserve {reserve:.2f} Wh")
    assert left > reserve
