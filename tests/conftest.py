"""Shared fixtures: a private LCM URL per test and real child processes."""

from __future__ import annotations

import os
import random
import subprocess
import sys

import pytest

from auvstack import REPO_ROOT
from auvstack.processes import ProcessGroup
from auvstack.recorder import start_recorder

ROOT = REPO_ROOT
PYTHON = sys.executable


@pytest.fixture
def lcm_url() -> str:
    """A multicast URL of this test's own (random group and port, ttl 0)."""
    return fresh_lcm_url()


def fresh_lcm_url() -> str:
    """A new random multicast group and a UDP port no other socket holds (ttl 0)."""
    import socket

    group = f"239.255.{random.randint(1, 254)}.{random.randint(1, 254)}"
    while True:
        port = random.randint(20000, 60000)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            try:
                s.bind(("0.0.0.0", port))  # fails where any socket is bound (LCM's bind would)
            except OSError:
                continue
        break
    # A large receive buffer: the test process may be descheduled while a lockstep run
    # publishes thousands of messages per second.
    return f"udpm://{group}:{port}?ttl=0&recv_buf_size=4194304"


class Procs(ProcessGroup):
    """Starts node processes and makes sure none outlives the test (the product's own
    supervisor, auvstack.processes)."""

    def start(self, *args: str, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw):
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        env.update(kw.pop("env", {}))
        kw.setdefault("stdin", None)  # as subprocess.Popen: a test may pipe into a node
        return super().start(args, stdout=stdout, stderr=stderr, cwd=kw.pop("cwd", ROOT),
                             env=env, text=True, **kw)

    def python(self, *args: str, **kw):
        return self.start(PYTHON, *args, **kw)

    def record(self, url: str, path) -> subprocess.Popen:
        """The product's recorder: the real lcm-logger, at raised priority, subscribed."""
        return self.add(start_recorder(url, path, stdout=subprocess.PIPE,
                                       stderr=subprocess.PIPE, cwd=ROOT, text=True))


@pytest.fixture
def procs():
    p = Procs()
    yield p
    p.stop_all()


def run_cli(*args: str, timeout: float = 60, **kw) -> subprocess.CompletedProcess:
    """Run a tool to completion, capturing output."""
    return subprocess.run([PYTHON, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=kw.pop("cwd", ROOT), **kw)


def start_lockstep_stack(procs: Procs, url: str, controller: str = "pid", noise: str = "off",
                         extra_sim=(), extra_ctrl=(), with_power: bool = True):
    args = ("--lcm-url", url)
    sim = procs.python("-m", "sim_node", "--lockstep", "--noise", noise, *args, *extra_sim)
    ctrl = procs.python("-m", "controller_node", "--controller", controller, "--clock", "sim",
                        *args, *extra_ctrl)
    power = procs.python("-m", "power_monitor", *args) if with_power else None
    return sim, ctrl, power




from evaluation.lcm_bus import Bus, run_lockstep_episode, sim_reset_msg  # noqa: E402,F401

#: a test whose body calls one of these starts processes or trains: not a unit test
_SLOW_CALLS = ("run_cli(", "subprocess.", "start_launcher(", ".main([", "fly(tmp_path",
               "curve.table(")


def pytest_collection_modifyitems(config, items):
    """Tests that start real processes (LCM nodes, the launcher, a CLI run) or train a
    policy are marked ``processes``, so that ``make test-fast`` runs the in-process unit
    tests alone: by their fixtures (``procs``, ``lcm_url``), a ``training`` mark, or a call
    in their body that starts a process or a training."""
    import inspect

    slow_body: dict = {}  # per test function: its parametrized items share one source
    for item in items:
        fixtures = set(getattr(item, "fixturenames", ()))
        function = getattr(item, "function", None)
        if function not in slow_body:
            try:
                body = inspect.getsource(function)
            except (OSError, TypeError):
                body = ""
            slow_body[function] = any(call in body for call in _SLOW_CALLS)
        if (fixtures & {"procs", "lcm_url"} or item.get_closest_marker("training")
                or slow_body[function]):
            item.add_marker(pytest.mark.processes)
    # Longest first: pytest-xdist hands the tests out in this order, so the modules that
    # train start at once and the in-process unit tests fill the gaps at the end, instead
    # of a training test starting late and running on alone. A module's tests stay
    # together and in their order (its module-scoped fixtures are set up once).
    def rank(item) -> int:
        return 0 if item.get_closest_marker("training") else \
            1 if item.get_closest_marker("processes") else 2

    def module(item) -> str:
        return item.nodeid.split("::")[0]

    module_rank: dict[str, int] = {}
    for item in items:
        module_rank[module(item)] = min(module_rank.get(module(item), 2), rank(item))
    order = {id(item): i for i, item in enumerate(items)}
    items.sort(key=lambda item: (module_rank[module(item)], order[id(item)]))
