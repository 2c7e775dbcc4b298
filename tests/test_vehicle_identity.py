"""A policy records the vehicle it was trained for; controller_node refuses another one."""

from __future__ import annotations

import pytest
from conftest import run_cli

from auvstack.errors import ConfigError
from auvstack.vehicle import load_vehicle
from controller_node.controllers import SHIPPED_POLICIES, load_controller, trained_for
from controller_node.policy_export import MLPPolicy

MOLA = load_vehicle("mola")
BLUEROV = load_vehicle("bluerov2_heavy")


def test_the_shipped_policies_record_molas_identity():
    for path in SHIPPED_POLICIES.values():
        assert trained_for(MLPPolicy.load(path)) == MOLA.identity()
    assert MOLA.fingerprint() != BLUEROV.fingerprint()
    assert MOLA.with_payload(2.0, [0, 0, 0.1]).fingerprint() != MOLA.fingerprint()


@pytest.mark.parametrize("policy", ["tqc-hp", "tqc-ea"])
def test_a_policy_for_another_vehicle_is_refused_with_one_line_naming_both(policy):
    r = run_cli("-m", "controller_node", "--controller", policy, "--vehicle", "bluerov2_heavy",
                "--lcm-url", "memq://")
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert "MOLA" in lines[0] and "BLUEROV2_HEAVY" in lines[0]
    assert "--allow-vehicle-mismatch" in lines[0]


def test_allow_vehicle_mismatch_flies_it_with_a_warning(capsys):
    with pytest.raises(ConfigError, match="trained for MOLA"):
        load_controller("tqc-hp", BLUEROV)
    controller = load_controller("tqc-hp", BLUEROV, allow_vehicle_mismatch=True)
    assert "warning" in capsys.readouterr().err
    assert controller.name == "TQC-HP"
    assert load_controller("pid", BLUEROV).name == "PID"  # the PID has no such record
