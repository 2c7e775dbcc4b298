"""power_monitor's LCM shell and its offline twin (the same code for both).

For every THRUSTER_PWM message: validate (count and skip a wrong thruster count or
garbage; clamp out-of-range PWM as the ESC would, and count it), convert with the
one :class:`~power_monitor.model.PowerModel`, integrate energy on the message's own
timestamp, publish POWER stamped with the PWM's timestamp. SIM_RESET zeroes the
energy and the mean.
"""

from __future__ import annotations

import auvlcm
import numpy as np

from auvstack import auth, lcmio, messages
from power_monitor.model import EnergyIntegrator, PowerModel

PROG = "power_monitor"


class PowerMonitor:
    """Pure bookkeeping: PWM messages in, power_t messages out (no I/O here)."""

    def __init__(self, model: PowerModel, num_thrusters: int = 8, cap_s: float = 0.5):
        self.model = model
        self.n = num_thrusters
        self.integrator = EnergyIntegrator(num_thrusters, cap_s)
        self.rejects = lcmio.RejectLog(PROG)
        self.clamped = 0
        self.messages = 0
        self.first_stamp_us: int | None = None
        self.last_stamp_us: int | None = None

    def on_pwm(self, msg) -> auvlcm.power_t | str:
        """A power_t for a valid message, else the reason it was rejected."""
        try:
            pwm, out_of_range = messages.pwm_from_msg(msg, self.n)
        except messages.BadMessage as err:
            return str(err)
        self.clamped += out_of_range
        self.messages += 1
        stamp = int(msg.header.timestamp)
        if self.first_stamp_us is None:
            self.first_stamp_us = stamp
        self.last_stamp_us = stamp
        watts = self.model.watts(pwm)
        self.integrator.update(stamp, watts)
        out = auvlcm.power_t()
        out.num_thrusters = self.n
        out.thruster_w = [float(w) for w in watts]
        out.total_w = float(np.sum(watts))
        out.mean_w = self.integrator.mean_w
        out.energy_j = float(np.sum(self.integrator.energy_j))
        out.bus_voltage = self.model.voltage
        return out

    def on_reset(self) -> None:
        self.integrator.reset()

    def report(self) -> dict:
        e = self.integrator.lifetime_energy_j
        duration = 0.0
        if self.first_stamp_us is not None:
            duration = (self.last_stamp_us - self.first_stamp_us) * 1e-6
        return {
            "pwm_messages": self.messages,
            "rejected_messages": self.rejects.count,
            "clamped_values": self.clamped,
            "duration_s": duration,
            "thruster_energy_j": [float(v) for v in e],
            "total_energy_j": float(np.sum(e)),
            "mean_power_w": float(np.sum(e) / duration) if duration > 0 else 0.0,
        }


def run_live(lc, monitor: PowerMonitor, prefix: str, should_run) -> None:
    ch = lcmio.Channels(prefix)
    stamper = lcmio.Stamper()
    subs = lcmio.SafeSubscriber(lc, monitor.rejects)

    def on_pwm(msg):
        out = monitor.on_pwm(msg)
        if isinstance(out, str):
            return out
        stamper.stamp(out, ch.POWER, msg.header.timestamp)
        lc.publish(ch.POWER, out.encode())
        return None

    def on_reset(msg):
        monitor.on_reset()

    # With or without authentication on the bus: the power monitor reads both types.
    subs.subscribe(ch.THRUSTER_PWM, auth.readable(auvlcm.thruster_pwm_t), on_pwm)
    subs.subscribe(ch.SIM_RESET, auth.readable(auvlcm.sim_reset_t), on_reset)
    while should_run():
        lcmio.handle(lc, 100)


def process_log(path: str, monitor: PowerMonitor, prefix: str) -> dict:
    """The energy report of an LCM log file: the same handlers, no network."""
    import lcm

    from auvstack.errors import ConfigError

    ch = lcmio.Channels(prefix)
    try:
        log = lcm.EventLog(path, "r")
    except OSError as err:
        raise ConfigError(f"cannot read LCM log ({err})", source=path) from err
    for event in log:
        if event.channel == ch.THRUSTER_PWM:
            try:
                msg = lcmio.decode_any(auth.readable(auvlcm.thruster_pwm_t), event.data)
            except Exception as err:
                monitor.rejects.reject(event.channel, f"cannot decode: {err}")
                continue
            out = monitor.on_pwm(msg)
            if isinstance(out, str):
                monitor.rejects.reject(event.channel, out)
        elif event.channel == ch.SIM_RESET:
            try:
                lcmio.decode_any(auth.readable(auvlcm.sim_reset_t), event.data)
            except Exception as err:
                monitor.rejects.reject(event.channel, f"cannot decode: {err}")
                continue
            monitor.on_reset()
    log.close()
    return monitor.report()
