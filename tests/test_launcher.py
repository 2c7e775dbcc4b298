"""The launcher with real child processes, lcm-logger and lcm-logplayer."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import PYTHON, ROOT, Bus, run_cli

SLEEPER = [PYTHON, "-c", "import time\nwhile True: time.sleep(1)"]


def write_launch(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "test.yaml"
    p.write_text(body)
    return p


def sleepers_file(tmp_path, respawn_b=False):
    cmd = "[" + ", ".join(f'"{a}"' for a in SLEEPER).replace("\n", "\\n") + "]"
    return write_launch(tmp_path, f"""
processes:
  - {{name: a, command: {cmd}, lcm_args: false, start_delay: 0.1}}
  - {{name: b, command: {cmd}, lcm_args: false, start_delay: 0.1,
     respawn: {str(respawn_b).lower()}}}
  - {{name: c, command: {cmd}, lcm_args: false, start_delay: 0.1}}
""")


def start_launcher(path, *extra):
    return subprocess.Popen([PYTHON, "-m", "auvstack.launcher", str(path), *extra], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, PYTHONUNBUFFERED="1"))


def wait_pids(proc, count, timeout=20):
    pids, lines = {}, []
    end = time.monotonic() + timeout
    while len(pids) < count and time.monotonic() < end:
        line = proc.stderr.readline()
        lines.append(line)
        m = re.search(r"started '(\w+)' \(pid (\d+)\)", line)
        if m:
            pids[m.group(1)] = int(m.group(2))
    assert len(pids) == count, lines
    return pids


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is gone for our purpose only once reaped; check /proc state
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_every_child_within_5_s(tmp_path, sig):
    proc = start_launcher(sleepers_file(tmp_path))
    pids = wait_pids(proc, 3)
    time.sleep(0.3)
    t0 = time.monotonic()
    proc.send_signal(sig)
    proc.wait(timeout=10)
    while any(alive(p) for p in pids.values()) and time.monotonic() - t0 < 5:
        time.sleep(0.05)
    assert not any(alive(p) for p in pids.values())
    assert time.monotonic() - t0 < 5


def test_killed_child_stops_the_rest_and_is_named(tmp_path):
    proc = start_launcher(sleepers_file(tmp_path))
    pids = wait_pids(proc, 3)
    time.sleep(0.3)
    os.kill(pids["b"], signal.SIGKILL)
    rc = proc.wait(timeout=10)
    err = proc.stderr.read()
    assert rc != 0
    assert "'b' died unexpectedly" in err
    time.sleep(0.2)
    assert not alive(pids["a"]) and not alive(pids["c"])


def test_respawn_restarts_a_child(tmp_path):
    proc = start_launcher(sleepers_file(tmp_path, respawn_b=True))
    pids = wait_pids(proc, 3)
    time.sleep(0.3)
    os.kill(pids["b"], signal.SIGKILL)
    new = wait_pids(proc, 0)  # noqa: F841 (drain)
    end = time.monotonic() + 10
    seen = ""
    while time.monotonic() < end and "respawning" not in seen:
        seen += proc.stderr.readline()
    assert "respawning" in seen
    assert proc.poll() is None
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=10)


def test_log_records_a_file_that_lcm_logplayer_replays(tmp_path, lcm_url):
    launch = write_launch(tmp_path, """
processes:
  - name: sim
    command: ["{python}", "-m", "sim_node", "--max-steps", "40", "--noise", "off"]
    exits: true
""")
    log = tmp_path / "run.lcmlog"
    r = subprocess.run([PYTHON, "-m", "auvstack.launcher", str(launch), "--lcm-url", lcm_url,
                        "--log-file", str(log)], cwd=ROOT, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert log.exists() and log.stat().st_size > 0
    import lcm

    recorded = [e.channel for e in lcm.EventLog(str(log), "r")]
    assert recorded.count("MOLA.SIM_STATE") >= 30
    bus = Bus(lcm_url)
    player = subprocess.Popen([str(Path(sys.executable).parent / "lcm-logplayer"),
                               f"--lcm-url={lcm_url}", "-s", "4", str(log)])
    try:
        bus.wait_for(lambda: len(bus.received.get("MOLA.SIM_STATE", [])) >= 30, 20,
                     "replayed SIM_STATE")
    finally:
        player.wait(timeout=20)


@pytest.mark.parametrize("body,needle", [
    ("processes:\n  - {name: a, command: [x], colour: red}\n", "colour"),
    ("processes:\n  - {name: a}\n", "command"),
    ("processes:\n  - {name: a, command: [x]\n  bad: [\n", "malformed YAML"),
    ("processes: []\n", "processes"),
])
def test_bad_launch_files_exit_2_with_one_line(tmp_path, body, needle):
    path = write_launch(tmp_path, body)
    r = run_cli("-m", "auvstack.launcher", str(path))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and needle in lines[0], r.stderr


def test_missing_launch_file_exits_2(tmp_path):
    r = run_cli("-m", "auvstack.launcher", str(tmp_path / "nope.yaml"))
    assert r.returncode == 2 and "nope.yaml" in r.stderr


def test_shipped_launch_files_load():
    from auvstack.launcher import load_launch_file

    for name in ("sim", "mission", "hardware"):
        lf = load_launch_file(ROOT / "launch" / f"{name}.yaml")
        names = [p.name for p in lf.processes]
        assert ("sim" in names) == (name != "hardware")
        assert "controller" in names and "power" in names


def test_launch_arguments_replace_their_defaults_and_unknown_ones_exit_2(tmp_path):
    from auvstack.launcher import load_launch_file, resolve_command

    lf = load_launch_file(ROOT / "launch" / "sim.yaml")
    values = lf.with_arguments(["controller:=tqc-hp"])
    ctrl = next(p for p in lf.processes if p.name == "controller")
    cmd = resolve_command(ctrl, "udpm://239.255.1.1:7667?ttl=0", "MOLA", values)
    assert cmd[cmd.index("--controller") + 1] == "tqc-hp"
    assert cmd[cmd.index("--vehicle") + 1] == "mola"
    for bad, needle in (("colour:=red", "colour"), ("controller=pid", "NAME:=VALUE")):
        r = run_cli("-m", "auvstack.launcher", str(ROOT / "launch" / "sim.yaml"), bad)
        assert r.returncode == 2 and needle in r.stderr and len(r.stderr.splitlines()) == 1


def test_the_hardware_launch_records_and_navigates_by_dead_reckoning_only():
    from auvstack.launcher import load_launch_file, resolve_command

    lf = load_launch_file(ROOT / "launch" / "hardware.yaml")
    assert lf.record and "logger" not in [p.name for p in lf.processes]
    ctrl = next(p for p in lf.processes if p.name == "controller")
    cmd = resolve_command(ctrl, "udpm://239.255.1.1:7667?ttl=0", "MOLA",
                          lf.with_arguments(["initial_fix:=1,2,0.5"]))
    assert cmd[cmd.index("--nav") + 1] == "dead-reckoning"
    assert cmd[cmd.index("--initial-fix") + 1] == "1,2,0.5"
    # the one compensation docs/results.md measured for every latency of 0-50 ms
    assert cmd[cmd.index("--compensate-delay") + 1] == "0.035"
    assert cmd[cmd.index("--allocation") + 1] == "least-squares"
    cmd = resolve_command(ctrl, "udpm://239.255.1.1:7667?ttl=0", "MOLA",
                          lf.with_arguments(["allocation:=min-power"]))
    assert cmd[cmd.index("--allocation") + 1] == "min-power"
    assert "nav" not in lf.arguments  # no way to start the vehicle on ground truth
