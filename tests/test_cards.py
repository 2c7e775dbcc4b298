"""Robustness cards: what the ship command writes into a policy file, and controller_node
refusing a policy whose card does not prove it on dead reckoning (a vehicle's navigation)."""

from __future__ import annotations

import json
import math
import os
import shutil

import pytest
from conftest import ROOT, run_cli

from auvstack.errors import ConfigError
from auvstack.vehicle import load_vehicle
from controller_node.card import (
    CARD_KEY,
    PROVEN_SETTLED,
    RobustnessCard,
    card_of,
    flight_fingerprint,
    objective_of,
    unproven_reason,
)
from controller_node.controllers import shipped_policy_path
from controller_node.policy_export import MLPPolicy, restamp
from evaluation import card as cards

MOLA = load_vehicle("mola")
BLUEROV = load_vehicle("bluerov2_heavy")


#: Table II means of a PID, and of a policy that beats it in z, θ and t_s
PID = {"rmse_x": 0.35, "rmse_y": 0.35, "rmse_z": 0.13, "rmse_theta": 0.22,
       "settling_time_s": 3.9, "mean_power_w": 85.0}
BETTER = {**PID, "rmse_z": 0.12, "rmse_theta": 0.21, "settling_time_s": 3.8}


def case(label, group, settled, final_m=0.02, final_rad=0.003, episodes=729, means=BETTER):
    return {"case": label, "group": group, "settled": settled, "episodes": episodes,
            "final_m": final_m if settled else float("nan"),
            "final_rad": final_rad if settled else float("nan"), **means}


def policy_copy(tmp_path, name="tqc-hp", vehicle=BLUEROV, card: dict | None = None):
    """A shipped policy copied into tmp_path, its card replaced by ``card`` (None: none)."""
    src = shipped_policy_path(name, vehicle.name)
    meta = {k: v for k, v in MLPPolicy.load(src).metadata.items() if k != CARD_KEY}
    if card is not None:
        meta[CARD_KEY] = card
    dest = tmp_path / "copy" / "policy.safetensors"
    restamp(src, dest, meta)
    return dest


def card_for(path, vehicle, results, pid=PID):
    policy = MLPPolicy.load(path)
    return cards.card_from_cases(results, vehicle.identity(), flight_fingerprint(policy),
                                 cards.protocol_seeds(policy), "make eval ARGS=--robustness",
                                 objective_of(policy), pid)


def test_the_card_reduces_each_group_to_its_worst_case_and_its_worst_hold(tmp_path):
    path = policy_copy(tmp_path)
    card = card_for(path, BLUEROV, [
        case("nominal", "nominal", 729, 0.01),
        case("thruster 1 failed", "failed thruster", 729, 0.03, 0.004),
        case("thruster 4 failed", "failed thruster", 432, 0.05, 0.002),
        case("0.2 m/s current from N", "current", 0)])
    by = {g.group: g for g in card.groups}
    assert by["failed thruster"].settled == pytest.approx(432 / 729)
    assert by["failed thruster"].worst_case == "thruster 4 failed"
    assert (by["failed thruster"].hold_m, by["failed thruster"].hold_rad) == (0.05, 0.004)
    assert by["current"].settled == 0.0 and math.isnan(by["current"].hold_m)
    assert card.weakest().worst_case == "0.2 m/s current from N" and not card.proven()
    assert card.seeds == {"training": 1, "randomised_model": 15, "sensor_noise": 0}
    assert RobustnessCard.from_dict(json.loads(json.dumps(card.to_dict())), "x").groups[1] \
        == card.groups[1]


def test_controller_node_proves_a_policy_only_by_a_card_for_this_vehicle_and_these_weights(
        tmp_path):
    path = policy_copy(tmp_path)
    assert "no robustness card" in unproven_reason(MLPPolicy.load(path), BLUEROV)
    good = card_for(path, BLUEROV, [case("nominal", "nominal", 729),
                                    case("thruster 2 failed", "failed thruster", 729)])
    cards.write_card(path, good)
    policy = MLPPolicy.load(path)
    assert card_of(policy) == good and unproven_reason(policy, BLUEROV) is None
    assert unproven_reason(policy, MOLA).startswith("its robustness card is for ") and \
        unproven_reason(policy, MOLA).endswith(f"not {MOLA.name}")
    short = card_for(path, BLUEROV, [case("nominal", "nominal", 729),
                                     case("thruster 2 failed", "failed thruster", 720)])
    assert 720 / 729 < PROVEN_SETTLED
    cards.write_card(path, short)
    reason = unproven_reason(MLPPolicy.load(path), BLUEROV)
    assert "98.8 % in 'thruster 2 failed' (failed thruster), below 99 %" in reason
    # the same card on other weights vouches for nothing
    other = policy_copy(tmp_path / "other", "tqc-ea", card=good.to_dict())
    assert "other weights" in unproven_reason(MLPPolicy.load(other), BLUEROV)


@pytest.mark.parametrize("name, means, missed", [
    ("tqc-hp", BETTER, None),
    ("tqc-hp", {**BETTER, "rmse_z": 0.1326}, "precision targets against the PID: z +2.0 % "
                                               "(must be lower)"),
    ("tqc-hp", {**BETTER, "settling_time_s": 3.9, "rmse_theta": 0.23},
     "θ +4.5 % (must be lower), t_s +0.0 % (must be lower)"),
    ("tqc-ea", {**PID, "mean_power_w": 0.74 * 85.0, "rmse_x": 1.19 * 0.35}, None),
    ("tqc-ea", {**PID, "mean_power_w": 0.76 * 85.0}, "energy targets against the PID: "
                                                     "power -24.0 % (must be -25 % or lower)"),
    ("tqc-ea", {**PID, "mean_power_w": 0.7 * 85.0, "rmse_y": 1.25 * 0.35},
     "y RMSE +25.0 % (at most +20 %)"),
])
def test_a_policy_short_of_its_objectives_targets_against_the_pid_is_refused(
        tmp_path, name, means, missed):
    """Precision (a tqc-hp reward) must beat the PID in z, θ and t_s; energy (tqc-ea) must
    draw 25 % less power with each position RMSE within +20 %."""
    path = policy_copy(tmp_path, name)
    card = card_for(path, BLUEROV, [case("nominal", "nominal", 729, means=means)])
    assert card.performance.objective == {"tqc-hp": "precision", "tqc-ea": "energy"}[name]
    cards.write_card(path, card)
    reason = unproven_reason(MLPPolicy.load(path), BLUEROV)
    if missed is None:
        assert reason is None and card.proven()
    else:
        assert reason.startswith("its robustness card misses its ") and missed in reason
        assert "refused: short of its targets" == cards.verdict(card)


@pytest.mark.parametrize("field, value, needle", [
    ("groups", [], "groups: empty"),
    ("groups", [{"group": "nominal", "settled": 1.5, "worst_case": "nominal",
                 "hold_m": 0.0, "hold_rad": 0.0}], "groups[0].settled"),
    ("groups", [{"group": "nominal"}], "groups[0]: needs"),
    ("flight", 7, "flight: missing or not a str"),
    ("performance", None, "performance.objective"),
    ("performance", {"objective": "energy", "policy": BETTER, "pid": {"rmse_x": 1}},
     "performance.pid: needs"),
    ("performance", {"objective": "energy", "policy": {**BETTER, "rmse_z": float("nan")},
                     "pid": PID}, "performance.policy: every mean"),
])
def test_a_malformed_card_is_refused_naming_the_file_and_field(tmp_path, field, value, needle):
    path = policy_copy(tmp_path)
    raw = card_for(path, BLUEROV, [case("nominal", "nominal", 729)]).to_dict()
    broken = policy_copy(tmp_path / "broken", card={**raw, field: value})
    with pytest.raises(ConfigError, match="robustness_card") as err:
        card_of(MLPPolicy.load(broken))
    assert needle in str(err.value) and str(broken) in str(err.value)


def test_a_card_is_taken_from_the_robustness_output_only_for_the_policy_that_flew(
        tmp_path, monkeypatch):
    # the PID's own figures are flown by make card (test_make_card_writes_...): here given
    monkeypatch.setattr(cards, "pid_performance", lambda vehicle: dict(PID))
    path = policy_copy(tmp_path)
    flight = flight_fingerprint(MLPPolicy.load(path))
    record = {"command": "make eval VEHICLE=bluerov2_heavy ARGS=--robustness",
              "vehicle": BLUEROV.identity(),
              "controllers": {"pid": {"flight": None, "cases": [case("nominal", "nominal", 0)]},
                              "tqc-hp": {"flight": flight,
                                         "cases": [case("nominal", "nominal", 729)]}}}
    card = cards.card_for(path, BLUEROV, [("rob.json", record)])
    assert card.proven() and card.command == record["command"] and card.flight == flight
    record["controllers"]["tqc-hp"]["flight"] = "0" * 16
    with pytest.raises(ConfigError, match="no controller in rob.json flew this policy"):
        cards.card_for(path, BLUEROV, [("rob.json", record)])
    with pytest.raises(ConfigError, match="robustness output not found"):
        cards.load_records([str(tmp_path / "missing.json")])


def test_every_shipped_policy_carries_a_card_for_its_vehicle_and_its_weights():
    shipped = cards.shipped_policies()
    assert {v for v, _, _ in shipped} == {"mola", "bluerov2_heavy"}
    for vehicle_key, name, path in shipped:
        policy = MLPPolicy.load(path)
        card = card_of(policy)
        assert card is not None, f"{path}: no robustness card (make card POLICY={name})"
        vehicle = load_vehicle(vehicle_key)
        assert card.vehicle == vehicle.identity() and card.flight == flight_fingerprint(policy)
        assert len(card.groups) == 10 and card.seeds["training"] == policy.metadata["seed"]
        meta = json.loads((path.parent / "meta.json").read_text())
        assert meta[CARD_KEY] == card.to_dict()  # meta.json says what the file says


def test_the_docs_card_tables_are_the_cards():
    assert cards.rewrite_tables(check=True) == [], "run make cards"


def test_a_policy_without_a_passing_card_is_refused_on_the_hardware_launch_and_flies_in_the_sim(
        tmp_path, lcm_url, procs):
    unproven = policy_copy(tmp_path)  # the BlueROV2 Heavy's tqc-hp, its card removed
    env = {**os.environ, "MOLA_RUNS_DIR": str(tmp_path / "runs")}
    r = run_cli("-m", "auvstack.launcher", str(ROOT / "launch" / "hardware.yaml"),
                f"controller:={unproven}", "vehicle:=bluerov2_heavy", "--lcm-url", lcm_url,
                env=env, timeout=60)
    refusal = [line for line in r.stderr.splitlines() + r.stdout.splitlines()
               if "controller_node: error" in line]
    assert r.returncode == 2, r.stdout[-2000:] + r.stderr[-2000:]
    assert len(refusal) == 1 and "no robustness card" in refusal[0]
    assert "--allow-unproven" in refusal[0]
    assert "respawning" not in r.stdout + r.stderr  # a refusal is not a crash

    def startup(*args: str) -> str:
        """controller_node's output up to its start line (it then flies: stopped there)."""
        node = procs.python("-m", "controller_node", "--controller", str(unproven),
                            "--vehicle", "bluerov2_heavy", "--lcm-url", "memq://", *args)
        lines = []
        for line in node.stderr:  # up to the node's start line, or its exit
            lines.append(line)
            if line.startswith("controller_node: "):
                break
        node.kill()
        assert lines and "(copy) on BLUEROV2_HEAVY" in lines[-1], "".join(lines)
        return "".join(lines)

    assert "warning" not in startup("--nav", "ground-truth")  # the simulator flies anything
    allowed = startup("--nav", "dead-reckoning", "--allow-unproven")
    assert "warning: flying" in allowed and "no robustness card" in allowed


def test_make_card_writes_the_card_into_the_file_and_meta_json(tmp_path):
    path = policy_copy(tmp_path)
    shutil.copy2(shipped_policy_path("tqc-hp", BLUEROV.name).parent / "meta.json",
                 path.parent / "meta.json")
    record = {"command": "make eval VEHICLE=bluerov2_heavy ARGS=--robustness",
              "vehicle": BLUEROV.identity(),
              "controllers": {"tqc-hp": {"flight": flight_fingerprint(MLPPolicy.load(path)),
                                         "cases": [case("nominal", "nominal", 700)]}}}
    (tmp_path / "rob.json").write_text(json.dumps(record))
    r = run_cli("-m", "evaluation.card", str(path), "--vehicle", "bluerov2_heavy",
                "--robustness", str(tmp_path / "rob.json"))
    assert r.returncode == 0, r.stderr
    assert "unproven: settles 96.0 % in 'nominal' (nominal), below 99 %" in r.stdout
    assert "weakest nominal 96.0 % (nominal); precision: z " in r.stdout
    assert json.loads((path.parent / "meta.json").read_text())[CARD_KEY] == \
        card_of(MLPPolicy.load(path)).to_dict()
