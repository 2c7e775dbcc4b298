"""make bench-power: power_monitor keeps up with 1 kHz of 8-thruster PWM (count them)."""

from __future__ import annotations

import time

import auvlcm
import lcm
from _util import private_url, start, stop

from auvstack.lcmio import subscribe


def main(rate_hz: float = 1000.0, seconds: float = 5.0):
    url = private_url()
    mon = start("-m", "power_monitor", "--lcm-url", url)
    lc = lcm.LCM(url)
    got = []
    subscribe(lc, "MOLA.POWER", lambda c, d: got.append(d))
    time.sleep(1.5)
    msg = auvlcm.thruster_pwm_t()
    msg.num_thrusters = 8
    sent, t0 = 0, time.perf_counter()
    period = 1.0 / rate_hz
    try:
        while sent < rate_hz * seconds:
            target = t0 + sent * period
            while time.perf_counter() < target:
                lc.handle_timeout(0)
            msg.header.sequence = sent
            msg.header.timestamp = int(sent * period * 1e6)
            msg.pwm_us = [1500 + (sent + j) % 400 for j in range(8)]
            lc.publish("MOLA.THRUSTER_PWM", msg.encode())
            sent += 1
        end = time.perf_counter() + 3
        while len(got) < sent and time.perf_counter() < end:
            lc.handle_timeout(20)
        achieved = sent / (time.perf_counter() - t0)
    finally:
        stop(mon)
    print(f"power_monitor: {sent} PWM messages at {rate_hz:.0f} Hz (sent at {achieved:.0f} Hz), "
          f"{len(got)} POWER messages back, {sent - len(got)} dropped")


if __name__ == "__main__":
    main()
