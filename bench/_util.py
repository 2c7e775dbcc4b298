"""Shared helpers for the benchmarks (real processes on a private LCM URL)."""

from __future__ import annotations

import os
import random
import subprocess
import sys

from auvstack import REPO_ROOT

ROOT = REPO_ROOT


def private_url() -> str:
    return (f"udpm://239.255.{random.randint(1, 254)}.{random.randint(1, 254)}:"
            f"{random.randint(20000, 60000)}?ttl=0&recv_buf_size=4194304")


def start(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, *args], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=dict(os.environ, PYTHONUNBUFFERED="1"))


def stop(*procs: subprocess.Popen) -> None:
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(5)
        except subprocess.TimeoutExpired:
            p.kill()
