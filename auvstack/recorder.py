"""Recording every channel with LCM's own ``lcm-logger``: the one place that starts it.

    python -m auvstack.recorder --lcm-url URL FILE      (what ``mola-launch --log`` runs)

Why a shim in front of the real logger: lcm-logger makes one subscription (".*"), and
LCM's C library gives every subscription a queue of 30 messages (``lcm_subscribe``'s
default; lcm-logger does not change it). The receive thread drops a message when that
queue is full, i.e. when lcm-logger's main thread has not run for as long as 30
messages take to arrive: about 7 ms at the 4,000 msg/s of a full-speed lockstep
mission. On a busy 2-core machine a normal-priority process is descheduled that long
several times a minute (measured: ~0.1 % of messages lost in bursts on every channel).

This shim raises its own scheduling priority -- ``SCHED_FIFO`` priority
``LOGGER_RT_PRIORITY``, else nice ``LOGGER_NICE`` -- and then *replaces itself* with
the real lcm-logger binary (``execv``), which inherits the priority with all its
threads. lcm-logger only waits on its socket and its disk, so real-time priority costs
the rest of the machine nothing but the microseconds it takes to copy a message. Both
need ``CAP_SYS_NICE`` (root); without it the shim says so in one line and records at
normal priority, which may drop messages at full lockstep speed on a loaded machine.

Measured (``tests/test_faults.py``: 10 min of sim time in ~27 s, ~3,900 msg/s, on this
2-core VM): at normal priority ~150 messages lost per run; at SCHED_FIFO none in 8 runs
of 8. While other work keeps both cores busy (two training runs, even at nice 19),
SCHED_FIFO still loses a burst or a few in most runs. That is the machine, not the
logger: a SCHED_FIFO process that only sleeps 1 ms and measures its wake-up saw 7 stalls
over 5 ms (max 8.5 ms) in 20 s under that load and none in 10 s without it -- the
hypervisor deschedules a busy VM's vCPU. A higher priority for lcm-logger's main thread
alone did not help and the kernel dropped nothing (``RcvbufErrors`` 0). So record
full-speed lockstep missions on a machine with a core to spare.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from auvstack import processes
from auvstack.cli import OneLineArgumentParser, run_main
from auvstack.errors import ConfigError
from auvstack.lcmio import open_lcm, resolve_url

PROG = "recorder"
LOGGER_RT_PRIORITY = 10
LOGGER_NICE = -10
FLUSH_INTERVAL_MS = 100  # lcm-logger's own default: fflush + fdatasync every 100 ms


def logger_binary() -> str:
    """The real ``lcm-logger`` executable: the lcm wheel's binary (its ``bin/lcm-logger``
    script is a Python wrapper that runs it as a child), else one on ``PATH``."""
    try:
        import lcm

        candidate = Path(lcm.LCM_BIN_DIR) / "lcm-logger"
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate.resolve())
    except (ImportError, AttributeError):
        pass
    found = shutil.which("lcm-logger")
    if found is None:
        raise ConfigError("lcm-logger not found: install the lcm wheel (pip install lcm) or "
                          "put LCM's lcm-logger on PATH")
    return found


def raise_priority() -> str:
    """Raise this process's scheduling priority as far as allowed; say which was had."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(LOGGER_RT_PRIORITY))
        return f"SCHED_FIFO {LOGGER_RT_PRIORITY}"
    except (PermissionError, OSError, AttributeError):
        pass
    try:
        os.setpriority(os.PRIO_PROCESS, 0, LOGGER_NICE)
        return f"nice {LOGGER_NICE}"
    except (PermissionError, OSError):
        return "normal"


def priority_of(pid: int) -> str:
    """The scheduling class of a running process, in the words ``raise_priority`` uses."""
    if os.sched_getscheduler(pid) == os.SCHED_FIFO:
        return f"SCHED_FIFO {os.sched_getparam(pid).sched_priority}"
    nice = os.getpriority(os.PRIO_PROCESS, pid)
    return f"nice {nice}" if nice < 0 else "normal"


def recorder_command(url: str, path: str | Path, python: str = sys.executable) -> list[str]:
    """The command that records every channel of ``url`` into ``path`` (overwriting it)."""
    return [python, "-m", "auvstack.recorder", "--lcm-url", url, str(path)]


def start_recorder(url: str, path: str | Path, **popen_kwargs) -> subprocess.Popen:
    """Start the recorder in its own process group (see ``stop_recorder``) and return
    once it is lcm-logger, i.e. subscribed, so that the first messages are not missed."""
    proc = processes.start(recorder_command(url, path), **popen_kwargs)
    wait_until_logging(proc)
    return proc


def wait_until_logging(proc: subprocess.Popen, timeout_s: float = 10.0) -> None:
    """Wait until the recorder process has replaced itself with lcm-logger (Linux: its
    ``/proc/PID/exe``), then give the logger 0.2 s to subscribe."""
    deadline = time.monotonic() + timeout_s
    binary = os.path.realpath(logger_binary())
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            if os.path.realpath(f"/proc/{proc.pid}/exe") == binary:
                break
        except OSError:
            break  # no /proc: fall back to the fixed wait
        time.sleep(0.02)
    time.sleep(0.2)


def stop_recorder(proc: subprocess.Popen, timeout_s: float = 5.0) -> int:
    """SIGINT (lcm-logger writes out its queue and closes the file), SIGKILL after
    ``timeout_s``. The whole process group is signalled, in case ``lcm-logger`` on PATH
    is itself a wrapper around a child."""
    processes.stop([proc], timeout_s)
    return proc.returncode


def main(argv=None) -> int:
    return run_main(PROG, lambda: _record(argv))


def _record(argv) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("--lcm-url", default=None,
                   help="LCM URL (default: $LCM_DEFAULT_URL, else LCM's own, ttl 0)")
    p.add_argument("file", help="log file to write (overwritten)")
    p.add_argument("--flush-interval", type=int, default=FLUSH_INTERVAL_MS, metavar="MS",
                   help="lcm-logger's fflush + fdatasync interval (default: %(default)s ms)")
    p.add_argument("--verbose", action="store_true", help="let lcm-logger print its summary")
    args = p.parse_args(argv)
    if args.flush_interval < 1:
        raise ConfigError(f"--flush-interval {args.flush_interval}: must be >= 1 ms")
    url = resolve_url(args.lcm_url)
    # The nodes' own check first: the ttl > 0 warning, and the loopback-route hint in one
    # line where multicast is unusable (lcm-logger would only print "Couldn't initialize").
    open_lcm(url, PROG)
    binary = logger_binary()
    out = Path(args.file)
    if not out.parent.is_dir():
        raise ConfigError(f"{out}: directory {out.parent} does not exist")
    had = raise_priority()
    if had == "normal":
        sys.stderr.write(f"{PROG}: lcm-logger runs at normal priority (no CAP_SYS_NICE): at "
                         f"full lockstep speed on a busy machine it may drop messages\n")
        sys.stderr.flush()
    argv_logger = [binary, "-f", f"--lcm-url={url}", str(out)]
    if not args.verbose:
        argv_logger.insert(1, "-q")
    argv_logger.insert(1, f"--flush-interval={args.flush_interval}")
    os.execv(binary, argv_logger)
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
