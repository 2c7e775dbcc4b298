"""The ArduSub bridge: its pure MAVLink codec, then the shell against a fake ArduSub on
127.0.0.1 (tests/fakes/autopilot.py), with LCM in-process (memq://)."""

from __future__ import annotations

import io
import math
import signal
import subprocess
import time

import auvlcm
import lcm
import numpy as np
import pytest
import yaml
from compas_lcmtypes import senlcm
from conftest import PYTHON, ROOT, run_cli
from fakes.autopilot import FakeAutopilot, ardusub_parameters, free_udp_port

from auvstack import messages
from auvstack.errors import ConfigError
from auvstack.vehicle import AutopilotOutputs, load_vehicle
from drivers import mavlink_codec as codec
from drivers.ardusub import ArduSubBridge, open_mavlink
from drivers.i2c import DeviceError
from drivers.mavlink_codec import BadMessage, Target, mavlink

HEAVY = load_vehicle("bluerov2_heavy")
TARGET = Target(1, 1)
NEUTRAL_8 = (1500,) * 8 + (0,) * 10
RELEASE = (0,) * 8 + (65534,) * 10


# --- the codec: thrusters -----------------------------------------------------------------

def test_an_override_puts_each_pwm_on_its_channel_mirrored_where_reversed():
    tmap = codec.ThrusterMap(outputs=(3, 5, 10), signs=(1, -1, -1))
    channels = codec.override_channels([1600, 1700, 1250], tmap)
    assert len(channels) == 18
    assert channels[2] == 1600 and channels[4] == 3000 - 1700 and channels[9] == 3000 - 1250
    unused_low = [c for i, c in enumerate(channels[:8]) if i not in (2, 4)]
    unused_high = [c for i, c in enumerate(channels[8:], start=8) if i != 9]
    assert unused_low == [65535] * 6  # UINT16_MAX: leave as is
    assert unused_high == [0] * 9  # 0 on 9-18: ignore
    assert codec.neutral_channels(tmap) == (65535, 65535, 1500, 65535, 1500, 65535, 65535,
                                            65535, 0, 1500) + (0,) * 8
    assert codec.release_channels() == RELEASE
    with pytest.raises(ValueError, match="2 PWM values for 3 thrusters"):
        codec.override_channels([1500, 1500], tmap)


def test_the_mirror_is_the_files_reversal_times_the_autopilots_motor_direction():
    wiring = AutopilotOutputs(outputs=(1, 2, 3, 4), reversed=(False, True, False, True))
    tmap = codec.ThrusterMap.from_vehicle(wiring, {1: 1, 2: 1, 3: -1, 4: -1})
    assert tmap.signs == (1, -1, -1, 1)
    heavy = codec.ThrusterMap.from_vehicle(HEAVY.autopilot, dict.fromkeys(range(1, 9), 1))
    pwm = [1100, 1200, 1300, 1400, 1600, 1700, 1800, 1900]
    assert codec.override_channels(pwm, heavy)[:8] == tuple(3000 - p for p in pwm)


def servo_output(values_by_output: dict[int, int], port: int = 0):
    raw = [values_by_output.get(n, 0) for n in range(1, 17)]
    return mavlink.MAVLink_servo_output_raw_message(0, port, *raw)


def test_the_applied_pwm_is_the_servo_output_mapped_back_and_clamped():
    tmap = codec.ThrusterMap(outputs=(2, 9, 4), signs=(1, -1, 1))
    pwm, clamped = codec.applied_pwm(servo_output({2: 1620, 9: 3000 - 1450, 4: 1500}), tmap)
    np.testing.assert_array_equal(pwm, [1620, 1450, 1500])
    assert clamped == 0
    pwm, clamped = codec.applied_pwm(servo_output({2: 0, 9: 1000, 4: 2000}), tmap)
    np.testing.assert_array_equal(pwm, [1500, 1900, 1900])  # no pulses: stopped
    assert clamped == 2
    with pytest.raises(BadMessage, match="port 1"):
        codec.applied_pwm(servo_output({}, port=1), tmap)


# --- the codec: sensors ------------------------------------------------------------------

def attitude(w, x, y, z, rates=(0.1, -0.2, 0.3)):
    return mavlink.MAVLink_attitude_quaternion_message(0, w, x, y, z, *rates)


def test_attitude_and_raw_imu_become_an_imu_t_body_to_ned():
    c, s = math.cos(0.3), math.sin(0.3)  # yaw 0.6 rad
    raw = mavlink.MAVLink_raw_imu_message(0, 100, -50, -1000, 0, 0, 0, 0, 0, 0)
    accel = codec.accel_from_raw_imu(raw)
    np.testing.assert_allclose(accel, np.array([100, -50, -1000]) * 9.80665e-3)
    msg = codec.imu_from_attitude(attitude(c, 0.0, 0.0, s), accel)
    assert isinstance(msg, senlcm.imu_t)
    np.testing.assert_allclose(msg.orientation, [0.0, 0.0, s, c], atol=1e-7)  # x, y, z, w
    np.testing.assert_allclose(msg.angRate, [0.1, -0.2, 0.3], atol=1e-7)
    np.testing.assert_allclose(msg.xyz_ddot, accel)


@pytest.mark.parametrize("q,words", [
    ((math.nan, 0.0, 0.0, 0.0), "non-finite"),
    ((0.5, 0.0, 0.0, 0.0), "not a unit quaternion"),
])
def test_a_bad_attitude_is_rejected_with_its_reason(q, words):
    with pytest.raises(BadMessage, match=f"ATTITUDE_QUATERNION: .*{words}"):
        codec.imu_from_attitude(attitude(*q), [0.0, 0.0, -9.8])


def test_scaled_pressure2_becomes_a_depth_t_with_the_launch_density_and_surface():
    press = 1010.0 + 1029.0 * 9.81 * 3.5 / 100.0
    msg = codec.depth_from_pressure(mavlink.MAVLink_scaled_pressure2_message(0, press, 0, 0),
                                    1010.0, 1029.0, 9.81)
    assert isinstance(msg, senlcm.depth_t)
    assert msg.depth == pytest.approx(3.5, abs=1e-4) and msg.pressure == pytest.approx(press)
    for bad in (math.nan, -3.0):
        with pytest.raises(BadMessage, match="SCALED_PRESSURE2"):
            codec.depth_from_pressure(mavlink.MAVLink_scaled_pressure2_message(0, bad, 0, 0),
                                      1010.0, 1029.0, 9.81)


def battery_status(cells, current=-1, temperature=32767, remaining=-1, ext=(0, 0, 0, 0)):
    voltages = list(cells) + [65535] * (10 - len(cells))
    return mavlink.MAVLink_battery_status_message(0, 0, 0, temperature, voltages, current,
                                                  -1, -1, remaining, voltages_ext=ext)


def test_battery_status_and_sys_status_become_battery_t_in_its_units():
    msg = codec.battery_from_battery_status(battery_status([15800], 1234, 2550, 87))
    assert isinstance(msg, senlcm.battery_t)
    assert (msg.voltage, msg.current, msg.temperature, msg.charge) == pytest.approx(
        (15.8, 12340.0, 25.5, 87.0))
    # ArduPilot splits a pack above 65.534 V over the first cells.
    assert codec.battery_from_battery_status(battery_status([65534, 4466])).voltage == 70.0
    unknown = codec.battery_from_battery_status(battery_status([]))
    assert all(math.isnan(v) for v in (unknown.voltage, unknown.current, unknown.temperature,
                                       unknown.charge))
    sys_status = mavlink.MAVLink_sys_status_message(0, 0, 0, 0, 16200, 500, 40, 0, 0, 0, 0, 0, 0)
    msg = codec.battery_from_sys_status(sys_status)
    assert (msg.voltage, msg.current, msg.charge) == pytest.approx((16.2, 5000.0, 40.0))
    assert math.isnan(msg.temperature)


def sys_status(present=0, present_ext=0, enabled_ext=0, health_ext=0):
    return mavlink.MAVLink_sys_status_message(
        present, present, present, 0, 16000, -1, -1, 0, 0, 0, 0, 0, 0,
        onboard_control_sensors_present_extended=present_ext,
        onboard_control_sensors_enabled_extended=enabled_ext,
        onboard_control_sensors_health_extended=health_ext)


def test_the_sys_status_leak_bit_and_ardusubs_statustext_become_a_leak():
    used, leak = mavlink.MAV_SYS_STATUS_EXTENSION_USED, mavlink.MAV_SYS_STATUS_SENSOR_LEAK
    assert (used, leak) == (0x80000000, 0x02)  # common.xml: MAV_SYS_STATUS_SENSOR_EXTENDED
    assert codec.leak_from_sys_status(sys_status()) is None  # mainline ArduSub: no bits
    assert codec.leak_from_sys_status(sys_status(0, leak, leak, 0)) is None  # not flagged used
    assert codec.leak_from_sys_status(sys_status(used, leak, 0, 0)) is None  # not enabled
    assert codec.leak_from_sys_status(sys_status(used, leak, leak, leak)) is False  # healthy
    assert codec.leak_from_sys_status(sys_status(used, leak, leak, 0)) is True  # wet
    assert codec.leak_from_sys_status(sys_status(used, leak | 1, leak | 1, 1)) is True
    text = mavlink.MAVLink_statustext_message
    assert codec.is_leak_statustext(text(mavlink.MAV_SEVERITY_CRITICAL, b"Leak Detected"))
    assert codec.is_leak_statustext(text(2, b"Leak Detected\x00\x00"))
    assert not codec.is_leak_statustext(text(2, b"Internal temperature critical!"))
    monitor = codec.LeakMonitor()
    assert not monitor.leaking(0.0) and monitor.how(0.0) == "no leak reported"
    monitor.statustext(10.0)  # ArduSub says wet, and again every 20 s while it is
    assert monitor.leaking(10.0) and monitor.leaking(34.9) and not monitor.leaking(35.1)
    monitor.sys_status(True)
    assert monitor.leaking(100.0) and "MAV_SYS_STATUS_SENSOR_LEAK" in monitor.how(100.0)
    monitor.sys_status(False)
    assert not monitor.leaking(100.0)
    msg = codec.leak_msg(True)
    assert isinstance(msg, auvlcm.leak_t) and msg.leak and msg.source == "ardusub"


# --- the codec: parameters ---------------------------------------------------------------

def test_the_parameters_needed_are_read_and_a_wrong_one_is_named_with_the_value_it_needs():
    names = codec.required_parameters(HEAVY.autopilot)
    assert names[:4] == ["SERVO1_FUNCTION", "MOT_1_DIRECTION", "SERVO2_FUNCTION",
                         "MOT_2_DIRECTION"]
    assert names[-2:] == ["SYSID_MYGCS", "RC_OVERRIDE_TIME"] and len(names) == 18
    good = ardusub_parameters()
    assert codec.parameter_problems(good, HEAVY.autopilot, HEAVY.thruster_names, 255) == []

    def problems(**changes):
        values = {**good, **changes}
        for name, value in changes.items():
            if value is None:
                values.pop(name)
        return codec.parameter_problems(values, HEAVY.autopilot, HEAVY.thruster_names, 255)

    assert problems(SERVO3_FUNCTION=33.0) == [
        "SERVO3_FUNCTION is 33 (Motor1), needs 53 (RCIN3) for thruster T3"]
    assert problems(SERVO8_FUNCTION=None) == [
        "SERVO8_FUNCTION: no PARAM_VALUE (needs 58, RCIN8, for thruster T8)"]
    assert problems(MOT_4_DIRECTION=0.0) == ["MOT_4_DIRECTION is 0, needs 1 or -1 (thruster T4)"]
    assert problems(SYSID_MYGCS=254.0) == [
        "SYSID_MYGCS is 254, needs 255 (--source-system): ArduSub takes RC overrides only "
        "from its GCS"]
    renamed = {**good, "MAV_GCS_SYSID": 255.0}
    renamed.pop("SYSID_MYGCS")
    assert codec.parameter_problems(renamed, HEAVY.autopilot, HEAVY.thruster_names, 255) == []
    renamed["MAV_GCS_SYSID"] = 1.0
    assert codec.parameter_problems(renamed, HEAVY.autopilot, HEAVY.thruster_names, 255)[0] \
        .startswith("MAV_GCS_SYSID is 1, needs 255")
    assert problems(SYSID_MYGCS=None)[0].startswith(
        "SYSID_MYGCS (or MAV_GCS_SYSID) unanswered, needs 255")
    for timeout in (-1.0, 0.0, 0.2):
        assert problems(RC_OVERRIDE_TIME=timeout)[0].startswith(
            f"RC_OVERRIDE_TIME is {timeout:g}, needs at least 0.5 s")
    assert len(problems(SERVO1_FUNCTION=0.0, SERVO2_FUNCTION=52.5)) == 2
    assert codec.motor_directions({**good, "MOT_2_DIRECTION": -1.0}, HEAVY.autopilot)[2] == -1


# --- the codec: clocks -------------------------------------------------------------------

def test_the_watchdog_sends_neutral_after_its_timeout_and_keeps_sending_it():
    dog = codec.Watchdog(timeout_s=0.5, resend_s=0.2)
    assert dog.neutral_due(0.0)  # nothing yet: neutral
    dog.pwm(10.0)
    assert not dog.neutral_due(10.3) and not dog.neutral_due(10.5)
    assert dog.neutral_due(10.51)
    assert not dog.neutral_due(10.6) and dog.neutral_due(10.72)
    sent = sum(dog.neutral_due(10.72 + 0.01 * k) for k in range(1, 301))  # 3 s more
    assert sent in (14, 15)  # every 0.2 s (0.21 at this sampling), past the 3 s
    # RC_OVERRIDE_TIME after which ArduSub would drop the override
    dog.pwm(14.0)
    assert not dog.neutral_due(14.1)


def test_the_link_is_lost_after_three_seconds_without_a_heartbeat():
    link = codec.LinkMonitor(3.0)
    assert link.state(0.0) == "NO_LINK"
    link.heartbeat(1.0)
    assert link.state(3.9) == "OK" and link.state(4.01) == "LINK_LOST"
    dog = codec.Watchdog()
    assert codec.bridge_state(link, dog, 4.5) == "LINK_LOST: no HEARTBEAT for 3.5 s"
    link.heartbeat(5.0)
    assert codec.bridge_state(link, dog, 5.0).startswith("NEUTRAL: no THRUSTER_PWM yet")
    dog.pwm(5.0)
    assert codec.bridge_state(link, dog, 5.1) == "OK"


def test_the_decimator_passes_the_vehicle_rate_of_a_faster_stream():
    fast = codec.Decimator(20.0)
    assert sum(fast.take(k / 50.0) for k in range(500)) in range(195, 206)  # 10 s at 50 Hz
    jittery = codec.Decimator(20.0)
    rng = np.random.default_rng(0)
    times = np.arange(200) * 0.05 + rng.uniform(-0.01, 0.01, 200)
    assert all(jittery.take(t) for t in times)  # at the rate: every sample
    gap = codec.Decimator(20.0)
    assert gap.take(0.0) and gap.take(5.0) and not gap.take(5.01)  # no burst after a gap


def test_the_periodic_timers_keep_their_phase_and_skip_a_stall():
    beat = codec.Periodic(1.0)
    assert beat.due(0.0) and not beat.due(0.99) and beat.due(1.02) and beat.due(2.0)
    assert beat.due(7.5) and not beat.due(8.0) and beat.due(8.5)  # after a stall: from 7.5
    later = codec.Periodic(10.0, immediately=False)
    assert not later.due(0.0) and not later.due(9.9) and later.due(10.0)


def test_a_stream_that_stopped_is_asked_for_again():
    rates = {31: 20.0, 137: 5.0, 147: 1.0}
    assert codec.silent_streams(rates, {31: 99.0, 137: 93.0}, 100.0, 5.0) == {137: 5.0,
                                                                              147: 1.0}
    assert codec.silent_streams(rates, dict.fromkeys(rates, 99.0), 100.0, 5.0) == {}


# --- the shell against the fake autopilot -----------------------------------------------

class ManualClock:
    def __init__(self):
        self.t = 1000.0

    def __call__(self) -> float:
        return self.t


class Rig:
    """A bridge (udpin on 127.0.0.1, LCM memq://, a manual clock) and a fake ArduSub."""

    def __init__(self, vehicle="bluerov2_heavy", params=None, arm_result=0, **bridge_kw):
        self.vehicle = load_vehicle(vehicle)
        port = free_udp_port()
        self.mav = open_mavlink(f"udpin:127.0.0.1:{port}", 255)  # bound before the fake sends
        self.lc = lcm.LCM("memq://")
        self.clock = ManualClock()
        self.stream = io.StringIO()
        self.bridge = ArduSubBridge(self.mav, self.lc, self.vehicle, "ROV", clock=self.clock,
                                    stream=self.stream, **bridge_kw)
        self.fake = FakeAutopilot(port, params, arm_result=arm_result).start()
        self.seen: dict[str, list] = {}
        for name, kind in (("IMU", senlcm.imu_t), ("DEPTH", senlcm.depth_t),
                           ("BATTERY", senlcm.battery_t), ("LEAK", auvlcm.leak_t),
                           ("THRUSTER_APPLIED", auvlcm.thruster_pwm_t)):
            self.lc.subscribe(f"ROV.{name}", self._catch(name, kind))

    def _catch(self, name, kind):
        def on(channel, data):
            self.seen.setdefault(name, []).append(kind.decode(data))
        return on

    def until(self, condition, what: str, timeout_s: float = 15.0) -> None:
        """Step the bridge until ``condition()``; the timeout only keeps a failure finite."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                pytest.fail(f"never: {what}")
            self.bridge.step(0.01)

    def advance(self, seconds: float, steps: int = 1) -> None:
        for _ in range(steps):
            self.clock.t += seconds / steps
            self.bridge.step(0.0)

    def pwm(self, values) -> None:
        self.lc.publish("ROV.THRUSTER_PWM", messages.pwm_msg(values).encode())
        self.bridge.step(0.0)

    def close(self) -> None:
        self.fake.close()
        self.mav.close()


@pytest.fixture
def rigs():
    made = []

    def make(**kw) -> Rig:
        rig = Rig(**kw)
        made.append(rig)
        return rig

    yield make
    for rig in made:
        rig.close()


def started(rigs, **kw) -> Rig:
    rig = rigs(**kw)
    assert rig.bridge.start()
    return rig


def test_it_reads_the_parameters_first_then_requests_the_streams_then_arms(rigs):
    rig = started(rigs, arm=True)
    fake = rig.fake
    asked = {m.param_id for m in fake.messages("PARAM_REQUEST_READ")}
    assert asked == set(codec.required_parameters(HEAVY.autopilot))
    last_read = fake.order("PARAM_REQUEST_READ")[-1]
    rig.until(lambda: fake.overrides(), "an override")
    assert fake.order("RC_CHANNELS_OVERRIDE")[0] > last_read
    arming = fake.order("COMMAND_LONG", lambda m: m.command == 400)
    assert arming and arming[0] > last_read and fake.commands(400)[0].param1 == 1
    assert fake.overrides()[0] == NEUTRAL_8 and rig.bridge.armed_by_bridge and fake.armed
    intervals = {int(m.param1): m.param2 for m in fake.commands(511)}
    assert intervals == {31: 50000.0, 27: 50000.0, 137: 200000.0, 36: 50000.0,
                         147: 1e6, 1: 1e6}  # the Heavy's IMU at 20 Hz, depth at 5 Hz


def test_each_pwm_message_becomes_one_override_on_the_mapped_channels(rigs):
    rig = started(rigs)
    sent = [[1100 + 8 * k + i for i in range(8)] for k in range(50)]
    for pwm in sent:
        rig.pwm(pwm)
    assert rig.bridge.counts["overrides"] == 50
    last = tuple(3000 - p for p in sent[-1]) + (0,) * 10  # the Heavy: all eight reversed
    rig.until(lambda: last in rig.fake.overrides(), "the last PWM at the autopilot")
    carried = [o for o in rig.fake.overrides() if o != NEUTRAL_8]
    assert 45 <= len(carried) <= 50
    assert carried[-1] == last


def test_unused_channels_high_outputs_and_motor_directions_reach_the_autopilot(rigs, tmp_path):
    doc = yaml.safe_load((ROOT / "auvstack" / "vehicles" / "mola.yaml").read_text())
    doc["autopilot"] = {"outputs": [1, 2, 3, 4, 9, 10, 11, 12],
                        "reversed": [False, True, False, False, False, False, True, False]}
    path = tmp_path / "wired.yaml"
    path.write_text(yaml.safe_dump(doc))
    params = ardusub_parameters([1, 2, 3, 4, 9, 10, 11, 12])
    params.update(MOT_2_DIRECTION=-1.0, MOT_9_DIRECTION=-1.0)
    rig = started(rigs, vehicle=str(path), params=params)
    pwm = [1600, 1610, 1620, 1630, 1640, 1650, 1660, 1670]
    rig.pwm(pwm)
    expected = ((1600, 1610, 1620, 1630) + (65535,) * 4  # thruster 2: reversed, MOT -1
                + (3000 - 1640, 1650, 3000 - 1660, 1670) + (0,) * 6)
    rig.until(lambda: expected in rig.fake.overrides(), "the mapped override")
    rig.until(lambda: rig.seen.get("THRUSTER_APPLIED")
              and list(rig.seen["THRUSTER_APPLIED"][-1].pwm_us) == pwm,
              "THRUSTER_APPLIED mapped back from SERVO_OUTPUT_RAW")


def test_thruster_applied_is_what_the_autopilot_outputs_not_what_was_asked(rigs):
    rig = started(rigs)
    rig.until(lambda: rig.seen.get("THRUSTER_APPLIED")
              and list(rig.seen["THRUSTER_APPLIED"][-1].pwm_us) == [1500] * 8, "neutral applied")
    rig.pwm([1700] * 8)
    rig.until(lambda: list(rig.seen["THRUSTER_APPLIED"][-1].pwm_us) == [1700] * 8,
              "the asked PWM applied")
    # The autopilot now outputs something else on SERVO1 (T1, mirrored).
    rig.fake.rc[0], rig.fake.rc_time[0] = 1650, time.monotonic()
    rig.until(lambda: list(rig.seen["THRUSTER_APPLIED"][-1].pwm_us) == [1350] + [1700] * 7,
              "the autopilot's own output")


def test_it_sends_a_gcs_heartbeat_every_second(rigs):
    rig = started(rigs)
    before = rig.bridge.counts["heartbeats"]
    rig.advance(5.05, steps=101)
    assert rig.bridge.counts["heartbeats"] - before == 5
    rig.until(lambda: len(rig.fake.messages("HEARTBEAT")) >= before + 5, "five heartbeats")
    beat = rig.fake.messages("HEARTBEAT")[-1]
    assert (beat.type, beat.autopilot, beat.get_srcSystem()) == (6, 8, 255)  # GCS, INVALID


def test_the_watchdog_puts_neutral_on_every_mapped_channel_and_keeps_it_there(rigs):
    rig = started(rigs)
    rig.pwm([1800] * 8)
    fake = rig.fake
    rig.until(lambda: fake.order("RC_CHANNELS_OVERRIDE", lambda m: m.chan1_raw == 1200),
              "the PWM at the autopilot (T1 mirrored)")
    asked = fake.order("RC_CHANNELS_OVERRIDE", lambda m: m.chan1_raw == 1200)[-1]
    neutral = rig.bridge.counts["neutral overrides"]
    rig.advance(0.45)
    assert rig.bridge.counts["neutral overrides"] == neutral
    rig.advance(0.1)  # 0.55 s without PWM
    assert rig.bridge.counts["neutral overrides"] == neutral + 1
    rig.advance(3.5, steps=70)  # past ArduSub's RC_OVERRIDE_TIME: still neutral
    assert 14 <= rig.bridge.counts["neutral overrides"] - neutral - 1 <= 18  # every 0.2 s

    def neutral_after_the_pwm():
        later = fake.order("RC_CHANNELS_OVERRIDE", lambda m: m.chan1_raw == 1500)
        return later and later[-1] > asked

    rig.until(neutral_after_the_pwm, "neutral after the PWM")
    assert fake.overrides()[-1] == NEUTRAL_8
    # The clock jumped 4 s: the state is the link's until the next heartbeat comes.
    rig.until(lambda: rig.bridge.link.state(rig.clock()) == "OK", "a heartbeat")
    assert rig.bridge.report(rig.clock()).startswith("NEUTRAL: no valid THRUSTER_PWM for 4.0 s")


def test_on_stop_it_sends_neutral_then_releases_then_disarms(rigs):
    rig = started(rigs, arm=True)
    rig.pwm([1300] * 8)
    rig.bridge.stop()
    fake = rig.fake
    rig.until(lambda: any(m.param1 == 0 for m in fake.commands(400)), "the disarm")
    overrides = fake.overrides()
    assert overrides[-2:] == [NEUTRAL_8, RELEASE]
    release_at = fake.order("RC_CHANNELS_OVERRIDE")[-1]
    disarm_at = fake.order("COMMAND_LONG", lambda m: m.command == 400 and m.param1 == 0)[0]
    assert disarm_at > release_at and not fake.armed
    rig.advance(2.0, steps=20)  # the watchdog stays quiet after the release
    time.sleep(0.2)
    assert fake.overrides()[-1] == RELEASE


def test_imu_depth_and_battery_come_out_on_lcm_in_the_contracts_units(rigs):
    rig = started(rigs, fluid_density=1029.0, surface_pressure_mbar=1013.25)
    def from_battery_status():  # SYS_STATUS, with no temperature, stands in before it
        return [b for b in rig.seen.get("BATTERY", []) if not math.isnan(b.temperature)]

    rig.until(lambda: rig.seen.get("IMU") and rig.seen.get("DEPTH") and from_battery_status(),
              "IMU, DEPTH and BATTERY")
    fake = rig.fake
    imu = rig.seen["IMU"][-1]
    w, x, y, z = fake.quaternion_wxyz
    np.testing.assert_allclose(imu.orientation, [x, y, z, w], atol=1e-6)
    np.testing.assert_allclose(imu.angRate, fake.rates, atol=1e-6)
    np.testing.assert_allclose(imu.xyz_ddot, np.array(fake.accel_mg) * 9.80665e-3)
    depth = rig.seen["DEPTH"][-1]
    assert depth.depth == pytest.approx(2.0 * 9.81 / HEAVY.g, abs=1e-4)  # ρ g z at 9.81
    assert depth.pressure == pytest.approx(fake.press_abs, abs=1e-3)
    battery = from_battery_status()[-1]
    assert (battery.voltage, battery.current, battery.temperature, battery.charge) == \
        pytest.approx((15.8, 12340.0, 25.5, 87.0))
    assert imu.header.frame_id == "imu" and depth.header.frame_id == "depth"


def test_ardusubs_leak_statustext_is_a_leak_on_lcm_at_once_and_held_between_repeats(rigs):
    rig = started(rigs)
    rig.until(lambda: rig.seen.get("LEAK"), "a first LEAK (with SYS_STATUS)")
    assert not any(m.leak for m in rig.seen["LEAK"])
    assert all(m.source == "ardusub" and m.header.frame_id == "leak" for m in rig.seen["LEAK"])
    rig.fake.leak = True  # mainline ArduSub: the STATUSTEXT alone
    rig.until(lambda: rig.seen["LEAK"][-1].leak, "LEAK true")
    assert "LEAK: leak (STATUSTEXT 'Leak Detected'" in rig.stream.getvalue()
    rig.fake.leak = False  # ArduSub says nothing when it is dry again
    rig.advance(20.0, steps=4)  # the bridge's clock: within ArduSub's 20 s repeat
    count = len(rig.seen["LEAK"])
    rig.until(lambda: len(rig.seen["LEAK"]) > count + 1, "LEAKs with the SYS_STATUS stream")
    assert rig.seen["LEAK"][-1].leak
    rig.advance(6.0, steps=2)  # 26 s after the last STATUSTEXT
    count = len(rig.seen["LEAK"])
    rig.until(lambda: len(rig.seen["LEAK"]) > count + 1, "LEAKs after the hold")
    assert not rig.seen["LEAK"][-1].leak
    assert "LEAK: dry (no leak reported)" in rig.stream.getvalue()


def test_a_sys_status_leak_bit_says_wet_and_dry(rigs):
    rig = started(rigs)
    rig.fake.leak_bit = True
    rig.until(lambda: rig.seen.get("LEAK") and len(rig.seen["LEAK"]) > 2, "LEAKs")
    assert not rig.seen["LEAK"][-1].leak
    rig.fake.leak_text_period_s = 1e6  # the text once: the bit alone says the rest
    rig.fake.leak = True
    rig.until(lambda: rig.seen["LEAK"][-1].leak, "LEAK true")
    rig.advance(30.0, steps=3)  # past the STATUSTEXT's hold: the bit still says wet
    count = len(rig.seen["LEAK"])
    rig.until(lambda: len(rig.seen["LEAK"]) > count + 1, "LEAKs with the bit")
    assert rig.seen["LEAK"][-1].leak
    assert rig.bridge.leak.how(rig.clock()) == "SYS_STATUS MAV_SYS_STATUS_SENSOR_LEAK"
    rig.fake.leak = False
    rig.until(lambda: not rig.seen["LEAK"][-1].leak, "LEAK false from the bit")


def test_a_nan_attitude_and_another_system_are_rejected_counted_and_never_published(rigs):
    rig = started(rigs)
    rig.until(lambda: rig.seen.get("IMU"), "a first IMU")
    rig.fake.send(mavlink.MAVLink_attitude_quaternion_message(0, math.nan, 0, 0, 0, 0, 0, 0))
    rig.until(lambda: rig.bridge.rejects.by_channel.get("MAVLink ATTITUDE_QUATERNION"),
              "the NaN attitude rejected")
    rig.fake.send_from(7, mavlink.MAVLink_attitude_quaternion_message(0, 0, 1, 0, 0, 0, 0, 0))
    rig.until(lambda: rig.bridge.foreign[(7, 1)] >= 1, "system 7 ignored")
    rig.advance(0.1, steps=5)
    assert all(np.all(np.isfinite(m.orientation)) for m in rig.seen["IMU"])
    assert not any(abs(m.orientation[0]) > 0.5 for m in rig.seen["IMU"])  # system 7's roll π
    assert "ignoring MAVLink from system 7 component 1" in rig.stream.getvalue()
    assert "ignored" in rig.bridge.summary()


def test_a_silent_autopilot_is_a_lost_link_and_its_return_restores_it(rigs):
    rig = started(rigs)
    rig.pwm([1500] * 8)
    assert rig.bridge.report(rig.clock()) == "OK"
    rig.fake.heartbeats = False
    time.sleep(1.2)  # any heartbeat still in flight arrives before the clock jumps
    rig.bridge.step(0.0)
    rig.clock.t += 3.5
    rig.bridge.step(0.0)
    assert rig.bridge.report(rig.clock()).startswith("LINK_LOST: no HEARTBEAT for 3.5 s")
    assert "LINK_LOST: no HEARTBEAT" in rig.stream.getvalue()
    rig.fake.heartbeats = True
    rig.until(lambda: rig.bridge.link.state(rig.clock()) == "OK", "the link back")
    assert not rig.bridge.report(rig.clock()).startswith("LINK_LOST")


def test_an_arming_refusal_is_one_line_and_leaves_the_thrusters_released(rigs):
    rig = rigs(arm=True, arm_result=mavlink.MAV_RESULT_DENIED)
    with pytest.raises(DeviceError, match=r"refused to arm \(MAV_RESULT_DENIED\)"):
        rig.bridge.start()
    rig.bridge.stop()
    rig.until(lambda: rig.fake.overrides() and rig.fake.overrides()[-1] == RELEASE,
              "the release")
    assert NEUTRAL_8 in rig.fake.overrides()


def test_an_autopilot_that_calls_its_gcs_id_mav_gcs_sysid_is_accepted(rigs, monkeypatch):
    monkeypatch.setattr("drivers.ardusub.PARAM_TRIES", 2)  # SYSID_MYGCS goes unanswered
    params = ardusub_parameters()
    params["MAV_GCS_SYSID"] = params.pop("SYSID_MYGCS")
    rig = started(rigs, params=params)
    asked = [m.param_id for m in rig.fake.messages("PARAM_REQUEST_READ")]
    assert "SYSID_MYGCS" in asked and asked[-1] == "MAV_GCS_SYSID"
    assert rig.bridge.tmap is not None


def test_a_pwm_before_the_checks_is_dropped_not_queued(rigs):
    rig = rigs()
    rig.lc.publish("ROV.THRUSTER_PWM", messages.pwm_msg([1900] * 8).encode())
    assert rig.bridge.start()
    rig.advance(0.05, steps=5)
    assert rig.bridge.counts["overrides"] == 0
    assert all(o[0] != 1100 for o in rig.fake.overrides())


# --- the command line -------------------------------------------------------------------

def bridge_cli(port: int, *extra: str) -> list[str]:
    return [PYTHON, "-m", "drivers.ardusub", "--mavlink", f"udpin:127.0.0.1:{port}",
            "--vehicle", "bluerov2_heavy", "--lcm-url", "memq://", "--prefix", "ROV", *extra]


def test_a_wrong_servo_function_refuses_in_one_line_exit_2_before_any_override():
    port = free_udp_port()
    params = ardusub_parameters()
    params["SERVO3_FUNCTION"] = 33.0  # Motor1, not RCIN3
    fake = FakeAutopilot(port, params).start()
    try:
        r = subprocess.run(bridge_cli(port, "--arm"), capture_output=True, text=True,
                           timeout=60, cwd=ROOT)
    finally:
        fake.close()
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert lines[0] == ("ardusub: error: SERVO3_FUNCTION is 33 (Motor1), needs 53 (RCIN3) "
                        "for thruster T3")
    assert fake.messages("PARAM_REQUEST_READ")
    assert not fake.messages("RC_CHANNELS_OVERRIDE") and not fake.commands(400)


@pytest.mark.parametrize("args,needle", [
    (["--fluid-density", "5000"], "--fluid-density 5000"),
    (["--source-system", "0"], "--source-system 0"),
    (["--watchdog", "0"], "--watchdog 0"),
    (["--mavlink", "udpin:127.0.0.1:notaport"], "--mavlink"),
])
def test_bad_arguments_are_one_line_exit_2(args, needle):
    r = run_cli("-m", "drivers.ardusub", "--vehicle", "mola", "--lcm-url", "memq://", *args)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and needle in lines[0], r.stderr


def test_a_vehicle_without_wiring_is_refused_in_one_line(tmp_path):
    doc = yaml.safe_load((ROOT / "auvstack" / "vehicles" / "mola.yaml").read_text())
    doc.pop("autopilot")
    path = tmp_path / "unwired.yaml"
    path.write_text(yaml.safe_dump(doc))
    r = run_cli("-m", "drivers.ardusub", "--vehicle", str(path), "--lcm-url", "memq://")
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "no autopilot block" in lines[0], r.stderr
    with pytest.raises(ConfigError, match="no autopilot block"):
        ArduSubBridge(None, lcm.LCM("memq://"), load_vehicle(path))


def test_drivers_need_none_of_the_labs_packages():
    code = ("import sys, drivers.ardusub, drivers.mavlink_codec\n"
            "print(sorted(m for m in ('torch', 'gymnasium', 'stable_baselines3', "
            "'sb3_contrib') if m in sys.modules))")
    r = run_cli("-c", code)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stderr


@pytest.mark.processes
def test_sigterm_sends_neutral_releases_and_disarms(procs):
    port = free_udp_port()
    fake = FakeAutopilot(port)
    node = procs.python(*bridge_cli(port, "--arm")[1:])
    try:
        time.sleep(0.5)  # the node binds its port before the fake's first heartbeat
        fake.start()
        deadline = time.monotonic() + 30
        while not (fake.armed and fake.overrides()) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert fake.armed and fake.overrides(), "never armed"
        node.send_signal(signal.SIGTERM)
        assert node.wait(timeout=20) == 0, node.stderr.read()
        deadline = time.monotonic() + 10  # the fake's thread takes what is in flight
        while fake.overrides()[-1:] != [RELEASE] and time.monotonic() < deadline:
            time.sleep(0.05)
        assert fake.overrides()[-2:] == [NEUTRAL_8, RELEASE]
        disarm = fake.order("COMMAND_LONG", lambda m: m.command == 400 and m.param1 == 0)
        assert disarm and disarm[0] > fake.order("RC_CHANNELS_OVERRIDE")[-1]
        assert not fake.armed
    finally:
        fake.close()
