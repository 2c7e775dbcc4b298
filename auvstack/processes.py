"""Starting and stopping node processes: the one supervisor of the launcher, the LCM
evaluation and the tests.

Every process starts in its own process group (``start_new_session``), so that a signal
reaches whatever it started (the recorder execs lcm-logger; a launcher's children).
Stopping is SIGINT to every group, in the order given (the nodes' own clean shutdown:
lcm-logger flushes and closes its file), then SIGKILL to any still running after a grace
period.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable, Sequence


def start(command: Sequence[str], **popen_kwargs) -> subprocess.Popen:
    """``command`` in its own process group, stdin closed unless given."""
    popen_kwargs.setdefault("stdin", subprocess.DEVNULL)
    return subprocess.Popen(list(command), start_new_session=True, **popen_kwargs)


def signal_group(proc: subprocess.Popen, sig: int) -> None:
    """``sig`` to the process group of ``proc``, if it still runs."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass


def stop(procs: Sequence[subprocess.Popen], grace_s: float = 5.0,
         on_kill: Callable[[subprocess.Popen], None] | None = None) -> None:
    """SIGINT to each of ``procs`` in order, a shared ``grace_s`` for all to exit, then
    SIGKILL to each one left (``on_kill(proc)`` is told first)."""
    for proc in procs:
        signal_group(proc, signal.SIGINT)
    deadline = time.monotonic() + grace_s
    for proc in procs:
        try:
            proc.wait(timeout=max(0.05, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            if on_kill is not None:
                on_kill(proc)
            signal_group(proc, signal.SIGKILL)
            proc.wait()


class ProcessGroup:
    """Processes started together and stopped together, at the latest on leaving a
    ``with`` block: none outlives its owner."""

    def __init__(self, grace_s: float = 5.0):
        self.procs: list[subprocess.Popen] = []
        self.grace_s = grace_s

    def start(self, command: Sequence[str], **popen_kwargs) -> subprocess.Popen:
        return self.add(start(command, **popen_kwargs))

    def add(self, proc: subprocess.Popen) -> subprocess.Popen:
        """Supervise a process started elsewhere (e.g. ``recorder.start_recorder``)."""
        self.procs.append(proc)
        return proc

    def stop_all(self, reverse: bool = False) -> None:
        """Stop every process; ``reverse``: the last started first (so that a recorder
        started first records the others' end)."""
        stop(self.procs[::-1] if reverse else self.procs, self.grace_s)

    def __enter__(self) -> ProcessGroup:
        return self

    def __exit__(self, *exc) -> None:
        self.stop_all()
