"""POSITION_FIX: a fix for dead reckoning on its own channel, apart from SIM_RESET."""

from __future__ import annotations

import auvlcm
import lcm
import numpy as np
from conftest import Bus

from auvstack import auth, messages
from auvstack.vehicle import load_vehicle
from controller_node.controllers import load_controller
from controller_node.node import ControllerNode

MOLA = load_vehicle("mola")


def fix_msg(position):
    m = auvlcm.position_fix_t()
    m.position.x, m.position.y, m.position.z = (float(v) for v in position)
    return m


def test_a_fix_moves_the_dead_reckoning_estimate_and_nothing_else():
    lc = lcm.LCM("memq://")
    node = ControllerNode(load_controller("pid", MOLA), MOLA, lc, "MOLA", clock="sim",
                          nav="dead-reckoning")
    q, nu = node.dr.quaternion.copy(), node.dr.nu.copy()
    lc.publish("MOLA.POSITION_FIX", fix_msg([3.0, -2.0, 6.5]).encode())
    lc.handle_timeout(100)
    p, q2, nu2 = node.dr.estimate()
    np.testing.assert_array_equal(p, [3.0, -2.0, 6.5])
    np.testing.assert_array_equal(q2, q[0])
    np.testing.assert_array_equal(nu2, nu[0])
    lc.publish("MOLA.POSITION_FIX", fix_msg([float("nan"), 0.0, 1.0]).encode())
    lc.handle_timeout(100)
    assert node.rejects.count == 1 and node.fixes == 1
    np.testing.assert_array_equal(node.dr.estimate()[0], [3.0, -2.0, 6.5])


def test_with_a_key_only_a_signed_fix_is_taken(tmp_path):
    key = b"0123456789abcdef0123456789abcdef"
    lc = lcm.LCM("memq://")
    node = ControllerNode(load_controller("pid", MOLA), MOLA, lc, "MOLA", clock="sim",
                          nav="dead-reckoning", auth_key=key)
    lc.publish("MOLA.POSITION_FIX", fix_msg([9.0, 9.0, 9.0]).encode())  # unsigned
    lc.handle_timeout(100)
    assert node.fixes == 0 and node.rejects.count == 1
    lc.publish("MOLA.POSITION_FIX", auth.Signer(key).sign("MOLA.POSITION_FIX",
                                                          fix_msg([1.0, 2.0, 3.0])))
    lc.handle_timeout(100)
    assert node.fixes == 1
    np.testing.assert_array_equal(node.dr.estimate()[0], [1.0, 2.0, 3.0])


def test_a_fix_leaves_the_power_monitors_energy_alone(procs, lcm_url):
    procs.python("-m", "power_monitor", "--lcm-url", lcm_url)
    bus = Bus(lcm_url)

    def answering():  # a probe at t = 0 starts the monitor's clock and adds no energy
        probe = messages.pwm_msg(np.full(8, 1700.0))
        probe.header.timestamp = 0
        bus.publish("MOLA.THRUSTER_PWM", probe)
        bus.spin(0.05)
        return bool(bus.received.get("MOLA.POWER"))

    bus.wait_for(answering, 30.0, "the power monitor's first POWER")

    def energy_after(n, start_us):
        for k in range(n):
            m = messages.pwm_msg(np.full(8, 1700.0))
            m.header.timestamp = start_us + k * 50_000
            bus.publish("MOLA.THRUSTER_PWM", m)
            bus.spin(0.01)
        bus.spin(0.3)
        return bus.decoded("MOLA.POWER", auvlcm.power_t)[-1].energy_j

    before = energy_after(20, 0)
    bus.publish("MOLA.POSITION_FIX", fix_msg([1.0, 1.0, 1.0]))
    after = energy_after(20, 20 * 50_000)
    assert before > 0 and after > 1.9 * before  # kept counting; a SIM_RESET would zero it
