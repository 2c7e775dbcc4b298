"""The house: imports point one way, and the vehicle runtime needs none of the lab."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from conftest import ROOT, run_cli

LAB = ("torch", "stable_baselines3", "sb3_contrib", "gymnasium")


def test_import_contracts_hold():
    exe = Path(sys.executable).with_name("lint-imports")  # installed beside this interpreter
    r = subprocess.run([str(exe)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout[-3000:]
    assert "2 kept, 0 broken" in r.stdout


RUNTIME = f"""
import json, sys
import lcm
import numpy as np
from auvstack import messages
from auvstack.vehicle import load_vehicle
from controller_node.controllers import load_controller
from controller_node.node import ControllerNode

vehicle = load_vehicle("mola")
for name in ("pid", "tqc-hp", "tqc-ea"):
    node = ControllerNode(load_controller(name, vehicle), vehicle, lcm.LCM("memq://"), "MOLA",
                          clock="sim")
    node._on_truth(messages.odometry_msg([1.0, 2.0, 5.0], [0, 0, 0, 1.0], np.zeros(6)))
    node.control_step(0, 0.0)
    assert node.state == "OK", node.state
print(json.dumps(sorted(m for m in {LAB!r} if m in sys.modules)))
"""


def test_controller_node_flies_pid_and_policies_without_the_labs_packages():
    r = run_cli("-c", RUNTIME)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout.strip().splitlines()[-1]) == []
