"""Waypoint missions: the file format, the leg logic, and whole missions over real LCM."""

from __future__ import annotations

import csv
import os
import subprocess

import numpy as np
import pytest
from conftest import PYTHON, ROOT, fresh_lcm_url, run_cli

from auvstack.errors import ConfigError
from auvstack.rotations import euler_to_quat
from mission_runner.mission_file import load_mission
from mission_runner.runner import LegTracker


def write(tmp_path, text: str):
    p = tmp_path / "mission.yaml"
    p.write_text(text)
    return p


def test_the_shipped_survey_loads_with_legs_on_all_four_headings_and_a_depth_change():
    m = load_mission(ROOT / "missions" / "survey.yaml")
    p = np.array([w.position for w in m.waypoints])
    assert np.ptp(p[:, 0]) == 10 and np.ptp(p[:, 1]) == 10  # a 10 x 10 m area
    assert len(set(p[:, 2])) == 2
    legs = np.diff(np.vstack([m.start_position, p]), axis=0)
    headings = {(np.sign(d[0]), np.sign(d[1])) for d in legs if np.any(d[:2])}
    assert headings == {(1, 0), (0, 1), (-1, 0), (0, -1)}


def test_defaults_apply_and_waypoints_override_them(tmp_path):
    m = load_mission(write(tmp_path, """
defaults: {tolerance_m: 0.3, tolerance_rad: 0.2, hold_s: 3, timeout_s: 60}
waypoints:
  - {position: [0, 0, 4], yaw_deg: 0}
  - {position: [5, 0, 4], yaw_deg: 90, hold_s: 5}
"""))
    a, b = m.waypoints
    assert (a.hold_s, b.hold_s, b.timeout_s, b.on_timeout) == (3.0, 5.0, 60.0, "abort")
    np.testing.assert_allclose(b.quaternion, euler_to_quat(0, 0, np.pi / 2))
    assert m.name == "mission" and m.start_position is None


@pytest.mark.parametrize("text,needle", [
    ("waypoints: []\n", "waypoints"),
    ("waypoints:\n  - {yaw_deg: 0}\n", "waypoints[0].position"),
    ("waypoints:\n  - {position: [0, 0], yaw_deg: 0}\n", "waypoints[0].position"),
    ("waypoints:\n  - {position: [0, 0, .nan]}\n", "waypoints[0].position[2]"),
    ("waypoints:\n  - {position: [0, 0, 4], speed: 2}\n", "waypoints[0].speed"),
    ("defaults: {timeout_s: -1}\nwaypoints:\n  - {position: [0, 0, 4]}\n", "defaults.timeout_s"),
    ("defaults: {on_timeout: retry}\nwaypoints:\n  - {position: [0, 0, 4]}\n", "on_timeout"),
    ("waypoints:\n  - {position: [0, 0, 4], yaw_deg: north}\n", "waypoints[0].yaw_deg"),
    ("waypoints:\n  - {position: [0, 0, 4]\n", "malformed YAML"),
    ("current: [0.1]\nwaypoints:\n  - {position: [0, 0, 4]}\n", "current"),
    ("current: [3, 0]\nwaypoints:\n  - {position: [0, 0, 4]}\n", "current"),
    ("home: {yaw_deg: 0}\nwaypoints:\n  - {position: [0, 0, 4]}\n", "home.position"),
])
def test_a_bad_mission_file_is_refused_naming_the_file_and_field(tmp_path, text, needle):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_mission(path)
    assert str(path) in str(err.value) and needle in str(err.value), str(err.value)
    assert "\n" not in str(err.value)


def test_a_bad_mission_file_exits_2_with_one_line_naming_it(tmp_path):
    path = write(tmp_path, "waypoints:\n  - {position: [0, 0, .nan]}\n")
    for module in ("mission_runner", "mission_runner.fly"):
        r = run_cli("-m", module, str(path))
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1, r.stderr
        assert str(path) in lines[0] and "waypoints[0].position[2]" in lines[0], lines[0]


def test_home_is_the_files_home_else_its_start_else_where_the_mission_began(tmp_path):
    text = ("defaults: {hold_s: 4, tolerance_m: 0.5}\n"
            "waypoints:\n  - {position: [5, 0, 4], yaw_deg: 90}\n")
    began = np.array([1.0, 2.0, 3.0])
    home = load_mission(write(tmp_path, "home: {position: [0, 1, 2], yaw_deg: 45}\n"
                              "start: {position: [9, 9, 9]}\n" + text)).home(began)
    assert list(home.position) == [0, 1, 2] and home.yaw_deg == 45
    assert (home.hold_s, home.tolerance_m) == (4.0, 0.5)  # the file's defaults
    home = load_mission(write(tmp_path, "start: {position: [9, 9, 9]}\n" + text)).home(began)
    assert list(home.position) == [9, 9, 9]
    assert list(load_mission(write(tmp_path, text)).home(began).position) == [1, 2, 3]
    m = load_mission(write(tmp_path, "current: [0.2, -0.1]\n" + text))
    assert m.current_ned == (0.2, -0.1, 0.0)
    assert load_mission(ROOT / "missions" / "survey.yaml").current_ned == (0.0, 0.0, 0.0)


def test_a_missing_mission_file_exits_2(tmp_path):
    r = run_cli("-m", "mission_runner.fly", str(tmp_path / "none.yaml"))
    assert r.returncode == 2 and "none.yaml" in r.stderr


def _tracker(**kw):
    m_kw = {"tolerance_m": 0.3, "tolerance_rad": 0.2, "hold_s": 1.0, "timeout_s": 10.0} | kw
    from mission_runner.mission_file import Waypoint

    wp = Waypoint(position=np.array([1.0, 0.0, 4.0]), yaw_deg=0.0, on_timeout="abort", **m_kw)
    return LegTracker(wp, 0.0)


def test_a_leg_is_reached_after_holding_within_tolerance_for_hold_s():
    tr = _tracker()
    level = np.array([0.0, 0.0, 0.0, 1.0])
    assert tr.update(0.0, np.array([0.0, 0.0, 4.0]), level) is None  # 1 m away
    for k in range(40):  # 0.05 s steps, inside from t = 0.05
        out = tr.update(0.05 * (k + 1), np.array([0.9, 0.0, 4.0]), level)
        if out:
            break
    assert out == "reached" and 0.05 * (k + 1) == pytest.approx(1.05)
    assert tr.hold_max[0] == pytest.approx(0.1)


def test_leaving_the_tolerance_restarts_the_hold_and_a_leg_times_out():
    tr = _tracker(timeout_s=2.0)
    level = np.array([0.0, 0.0, 0.0, 1.0])
    tilted = euler_to_quat(0.3, 0.0, 0.0)
    t, out = 0.0, None
    while out is None:
        t += 0.05
        inside = int(t / 0.05) % 15 != 0  # out of tolerance every 0.75 s: never 1 s inside
        out = tr.update(t, np.array([1.0, 0.0, 4.0]), level if inside else tilted)
    assert out == "timeout" and t == pytest.approx(2.0)


def fly(tmp_path, mission_text: str, controller="pid", timeout=240):
    path = write(tmp_path, mission_text)
    env = dict(os.environ, MOLA_RUNS_DIR=str(tmp_path / "runs"), PYTHONUNBUFFERED="1")
    r = subprocess.run([PYTHON, "-m", "mission_runner.fly", str(path), "--lockstep",
                        "--controller", controller, "--lcm-url", fresh_lcm_url()],
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT, env=env)
    runs = list((tmp_path / "runs" / "missions").glob("*"))
    legs = list(csv.DictReader((runs[0] / "legs.csv").open())) if runs else []
    return r, legs, runs


@pytest.mark.parametrize("controller", ["pid", "tqc-hp"])
def test_a_mission_in_lockstep_reaches_every_waypoint(tmp_path, controller):
    r, legs, runs = fly(tmp_path, """
name: square
start: {position: [0, 0, 4], yaw_deg: 0}
defaults: {hold_s: 2, timeout_s: 40}
waypoints:
  - {position: [4, 0, 4], yaw_deg: 0}
  - {position: [4, 4, 5], yaw_deg: 90}
  - {position: [0, 0, 4], yaw_deg: -135}
""", controller)
    out = r.stdout
    assert r.returncode == 0, out[-3000:]
    assert [leg["outcome"] for leg in legs] == ["reached"] * 3
    assert all(float(leg["energy_j"]) > 0 for leg in legs)
    assert "square: 3/3 waypoints reached" in out and out.count("] leg ") == 3
    assert (runs[0] / "path.png").exists() and list((tmp_path / "runs" / "logs").glob("*.lcmlog"))


def test_an_unreachable_waypoint_times_out_and_the_mission_goes_on_or_aborts(tmp_path):
    r, legs, _ = fly(tmp_path, """
start: {position: [0, 0, 4], yaw_deg: 0}
defaults: {hold_s: 1, timeout_s: 3}
waypoints:
  - {position: [30, 0, 4], on_timeout: continue}
  - {position: [0, 0, 4], timeout_s: 30}
  - {position: [40, 0, 4]}
  - {position: [0, 0, 4]}
""")
    assert r.returncode == 1, r.stdout[-3000:]
    assert [leg["outcome"] for leg in legs] == ["timeout", "reached", "timeout"]
    assert "1/4 waypoints reached" in r.stdout and "] leg 4/4" not in r.stdout
    assert "ended early: leg 3 timeout" in r.stdout


def test_a_goal_the_controller_refuses_fails_its_leg_at_once(tmp_path):
    r, legs, _ = fly(tmp_path, """
start: {position: [0, 0, 4], yaw_deg: 0}
waypoints:
  - {position: [0, 0, 150], timeout_s: 60}
""")
    assert r.returncode == 1
    assert legs[0]["outcome"].startswith("refused") and "depth" in legs[0]["outcome"]
    assert float(legs[0]["end_s"]) < 5.0


def _abort_msg(text: str, reasons: int):
    import auvlcm

    msg = auvlcm.abort_t()
    msg.reasons = reasons
    msg.text = text
    return msg


def test_an_abort_stops_the_mission_with_one_line_and_an_unsigned_one_is_refused(
        procs, lcm_url, tmp_path):
    """With a key: an unsigned ABORT is rejected and counted, the mission goes on; the
    signed one stops it at once, exit 3, one line saying why."""
    from conftest import Bus, start_lockstep_stack

    from auvstack import auth

    key = tmp_path / "mola.key"
    key.write_bytes(b"0123456789abcdef0123456789abcdef")
    key.chmod(0o600)
    keyed = ("--auth-key", str(key))
    start_lockstep_stack(procs, lcm_url, "pid", extra_sim=keyed, extra_ctrl=keyed)
    path = write(tmp_path, """
start: {position: [0, 0, 4], yaw_deg: 0}
defaults: {hold_s: 300, timeout_s: 400}
waypoints:
  - {position: [2, 0, 4], yaw_deg: 0}
""")  # five minutes of hold: the ABORTs arrive while it flies
    mission = procs.python("-m", "mission_runner", str(path), "--clock", "sim", "--no-plot",
                           "--out", str(tmp_path / "run"), "--lcm-url", lcm_url, *keyed)
    bus = Bus(lcm_url)
    bus.wait_for(lambda: bus.received.get("MOLA.GOAL"), 60, "the mission's first GOAL")
    bus.publish("MOLA.ABORT", _abort_msg("a forged abort", 1))  # no key: refused
    bus.spin(1.0)
    assert mission.poll() is None  # still flying
    signer = auth.Signer(auth.load_key(key))
    bus.publish("MOLA.ABORT", signer.sign("MOLA.ABORT", _abort_msg("leak in the main hull", 5)))
    out, err = mission.communicate(timeout=60)
    stopped = [line for line in out.splitlines() if line.startswith("ABORT on")]
    assert mission.returncode == 3, out[-2000:] + err[-2000:]
    assert stopped == ["ABORT on MOLA.ABORT: leak in the main hull (reasons 0x5): mission "
                       "stopped"], out
    assert "a forged abort" not in out
    assert "rejected 1 message(s): 1 on MOLA.ABORT" in out
    assert "ended early: ABORT on MOLA.ABORT" in out


def test_without_a_key_a_plain_abort_stops_the_runner_and_garbage_is_counted():
    import lcm

    from mission_runner.runner import MissionResult, MissionRunner

    lc = lcm.LCM("memq://")
    m = load_mission(ROOT / "missions" / "survey.yaml")
    runner = MissionRunner(lc, "MOLA", m, "sim", say=lambda line: None)
    lc.publish("MOLA.ABORT", b"\x00not an abort")
    lc.publish("MOLA.ABORT", _abort_msg("", 2).encode())
    for _ in range(2):
        lc.handle_timeout(100)
    result = MissionResult(m)
    assert runner._aborted(result) and result.exit_code == 3
    assert result.aborted == "ABORT on MOLA.ABORT: no reason given (reasons 0x2)"
    assert runner.rejects.by_channel == {"MOLA.ABORT": 1}
