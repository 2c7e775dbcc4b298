"""A fake ArduSub autopilot for the ArduSub bridge's tests: MAVLink 2 over UDP, on
127.0.0.1 only, written with pymavlink.

It behaves as ArduSub does where the bridge relies on it (ArduPilot's GCS_MAVLink and
RC_Channels, https://ardupilot.org/sub/docs/parameters.html):

- it sends to ``udpout:127.0.0.1:PORT`` (the bridge listens with ``udpin``, as behind
  BlueOS) a HEARTBEAT (MAV_TYPE_SUBMARINE, MAV_AUTOPILOT_ARDUPILOTMEGA) at 1 Hz, and
  streams ATTITUDE_QUATERNION and RAW_IMU (50 Hz), SCALED_PRESSURE2 (10 Hz),
  BATTERY_STATUS and SYS_STATUS (5 Hz) and SERVO_OUTPUT_RAW (20 Hz);
- it answers PARAM_REQUEST_READ with PARAM_VALUE from its parameter table, and
  COMMAND_LONG with COMMAND_ACK (arming as ``arm_result`` says);
- it takes RC_CHANNELS_OVERRIDE only from system SYSID_MYGCS: channels 1-8 UINT16_MAX
  leave as is and 0 releases, channels 9-18 0 and UINT16_MAX leave as is and
  UINT16_MAX - 1 releases; an override expires after RC_OVERRIDE_TIME;
- SERVO_OUTPUT_RAW reports output n as RC channel n where SERVOn_FUNCTION is RCINn (0,
  no pulses, with no override: there is no RC receiver), 1500 for a motor function;
- while ``leak`` is set it sends ArduSub's STATUSTEXT "Leak Detected"
  (MAV_SEVERITY_CRITICAL) at once and every ``leak_text_period_s`` (ArduSub: 20 s,
  ArduSub/failsafe.cpp), and, with ``leak_bit``, reports its leak detector in SYS_STATUS's
  extended fields (MAV_SYS_STATUS_SENSOR_LEAK present and enabled, healthy while dry).

Everything the bridge sends is recorded, in order, with the time it arrived.
"""

from __future__ import annotations

import math
import os
import socket
import threading
import time

UINT16_MAX = 65535
RCIN1 = 51


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that no socket holds now."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ardusub_parameters(outputs=range(1, 9)) -> dict[str, float]:
    """The parameters of an ArduSub set up for the per-thruster method on ``outputs``."""
    params = {"SYSID_MYGCS": 255.0, "RC_OVERRIDE_TIME": 3.0}
    for n in outputs:
        params[f"SERVO{n}_FUNCTION"] = float(RCIN1 + n - 1)
        params[f"MOT_{n}_DIRECTION"] = 1.0
    return params


def _mavlink():
    os.environ.setdefault("MAVLINK20", "1")
    from pymavlink import mavutil

    return mavutil


class FakeAutopilot:
    """Runs in a thread of its own once started; ``close()`` stops it."""

    STREAMS_HZ = {"attitude": 50.0, "pressure": 10.0, "battery": 5.0, "servo": 20.0}

    def _rate_hz(self, name: str) -> float:
        if name == "leak_text":
            return 1.0 / self.leak_text_period_s
        return self.STREAMS_HZ.get(name, 1.0)

    def __init__(self, port: int, params: dict[str, float] | None = None, system: int = 1,
                 component: int = 1, arm_result: int = 0):
        mavutil = _mavlink()
        self.mavlink = mavutil.mavlink
        self.port = port
        self.system = system
        self.params = ardusub_parameters() if params is None else dict(params)
        self.arm_result = arm_result
        self.conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=system,
                                               source_component=component,
                                               dialect="ardupilotmega")
        self.lock = threading.Lock()
        self.received: list[tuple[float, object]] = []
        self.rc = [0] * 18  # the RC channels' values; 0: no input
        self.rc_time: list[float | None] = [None] * 18
        self.armed = False
        self.heartbeats = True
        # What the streams report (MAVLink units).
        self.quaternion_wxyz = (math.cos(0.25), 0.0, 0.0, math.sin(0.25))  # yaw 0.5 rad
        self.rates = (0.01, -0.02, 0.03)
        self.accel_mg = (10, -20, -1000)
        self.press_abs = 1013.25 + 1029.0 * 9.81 * 2.0 / 100.0  # 2 m of sea water
        self.cell_mv = (15800,)
        self.current_ca = 1234
        self.temperature_cdeg = 2550
        self.remaining = 87
        self.leak = False
        self.leak_bit = False
        self.leak_text_period_s = 20.0
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._running = False

    # --- control -----------------------------------------------------------------------
    def start(self) -> FakeAutopilot:
        self._running = True
        self._thread.start()
        return self

    def close(self) -> None:
        self._running = False
        if self._thread.is_alive():
            self._thread.join(timeout=5)
        self.conn.close()

    def send(self, msg) -> None:
        """Send one message as the autopilot (thread-safe)."""
        with self.lock:
            self.conn.mav.send(msg)

    def send_from(self, system: int, msg, component: int = 1) -> None:
        """Send one message from another MAVLink system, on another socket."""
        mavutil = _mavlink()
        other = mavutil.mavlink_connection(f"udpout:127.0.0.1:{self.port}",
                                           source_system=system, source_component=component,
                                           dialect="ardupilotmega")
        try:
            other.mav.send(msg)
        finally:
            other.close()

    # --- what the bridge sent ----------------------------------------------------------
    def messages(self, kind: str) -> list:
        with self.lock:
            return [m for _, m in self.received if m.get_type() == kind]

    def overrides(self) -> list[tuple[int, ...]]:
        return [tuple(getattr(m, f"chan{i}_raw") for i in range(1, 19))
                for m in self.messages("RC_CHANNELS_OVERRIDE")]

    def commands(self, command: int) -> list:
        return [m for m in self.messages("COMMAND_LONG") if m.command == command]

    def order(self, kind: str, predicate=lambda m: True) -> list[int]:
        """Indices, in arrival order, of the received messages of ``kind`` that match."""
        with self.lock:
            return [i for i, (_, m) in enumerate(self.received)
                    if m.get_type() == kind and predicate(m)]

    def outputs(self) -> list[int]:
        """SERVO1..16 as this autopilot outputs them now."""
        now = time.monotonic()
        timeout = self.params.get("RC_OVERRIDE_TIME", 3.0)
        out = []
        for n in range(1, 17):
            function = self.params.get(f"SERVO{n}_FUNCTION", 0.0)
            if function == RCIN1 + n - 1:
                started = self.rc_time[n - 1]
                live = started is not None and (timeout < 0 or now - started <= timeout)
                out.append(self.rc[n - 1] if live else 0)
            elif 33 <= function <= 40:
                out.append(1500)
            else:
                out.append(0)
        return out

    # --- the autopilot -----------------------------------------------------------------
    def _handle(self, msg) -> None:
        kind = msg.get_type()
        mav = self.mavlink
        if kind == "PARAM_REQUEST_READ":
            name = msg.param_id
            if name in self.params:
                names = sorted(self.params)
                self.send(mav.MAVLink_param_value_message(
                    name.encode(), self.params[name], mav.MAV_PARAM_TYPE_REAL32, len(names),
                    names.index(name)))
        elif kind == "COMMAND_LONG":
            result = mav.MAV_RESULT_ACCEPTED
            if msg.command == mav.MAV_CMD_COMPONENT_ARM_DISARM:
                result = self.arm_result if msg.param1 == 1 else mav.MAV_RESULT_ACCEPTED
                if result == mav.MAV_RESULT_ACCEPTED:
                    self.armed = msg.param1 == 1
            self.send(mav.MAVLink_command_ack_message(msg.command, result))
        elif kind == "RC_CHANNELS_OVERRIDE" and msg.get_srcSystem() == self.params.get(
                "SYSID_MYGCS"):
            self._override(msg)

    def _override(self, msg) -> None:
        now = time.monotonic()
        for i in range(18):
            value = getattr(msg, f"chan{i + 1}_raw")
            leave = (UINT16_MAX,) if i < 8 else (0, UINT16_MAX)
            release = 0 if i < 8 else UINT16_MAX - 1
            if value in leave:
                continue
            if value == release:
                self.rc[i], self.rc_time[i] = 0, None
            else:
                self.rc[i], self.rc_time[i] = value, now

    def _stream(self, name: str, now: float, last: dict) -> bool:
        if now - last.get(name, -math.inf) < 1.0 / self._rate_hz(name):
            return False
        last[name] = now
        return True

    def _send_streams(self, now: float, last: dict) -> None:
        mav = self.mavlink
        boot_ms = int(now * 1000) & 0xFFFFFFFF
        if self.heartbeats and self._stream("heartbeat", now, last):
            base = mav.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0
            self.send(mav.MAVLink_heartbeat_message(mav.MAV_TYPE_SUBMARINE,
                                                    mav.MAV_AUTOPILOT_ARDUPILOTMEGA, base, 19,
                                                    mav.MAV_STATE_ACTIVE, 3))
        if self._stream("attitude", now, last):
            w, x, y, z = self.quaternion_wxyz
            self.send(mav.MAVLink_raw_imu_message(int(now * 1e6), *self.accel_mg, 0, 0, 0,
                                                  0, 0, 0, 0))
            self.send(mav.MAVLink_attitude_quaternion_message(boot_ms, w, x, y, z, *self.rates))
        if self._stream("pressure", now, last):
            self.send(mav.MAVLink_scaled_pressure2_message(boot_ms, self.press_abs, 0.0, 1500))
        if self._stream("battery", now, last):
            cells = list(self.cell_mv) + [UINT16_MAX] * (10 - len(self.cell_mv))
            self.send(mav.MAVLink_battery_status_message(
                0, 0, 0, self.temperature_cdeg, cells, self.current_ca, -1, -1, self.remaining))
            self.send(self.sys_status())
        if self.leak and self._stream("leak_text", now, last):
            self.send(mav.MAVLink_statustext_message(mav.MAV_SEVERITY_CRITICAL,
                                                     b"Leak Detected"))
        elif not self.leak:
            last.pop("leak_text", None)  # the next leak is reported at once
        if self._stream("servo", now, last):
            self.send(mav.MAVLink_servo_output_raw_message(int(now * 1e6) & 0xFFFFFFFF, 0,
                                                           *self.outputs()))

    def sys_status(self):
        """SYS_STATUS as ArduSub sends it, with the leak bit when ``leak_bit``."""
        mav = self.mavlink
        present = enabled = healthy = 0
        ext = {}
        if self.leak_bit:
            leak = mav.MAV_SYS_STATUS_SENSOR_LEAK
            present = enabled = healthy = mav.MAV_SYS_STATUS_EXTENSION_USED
            ext = {"onboard_control_sensors_present_extended": leak,
                   "onboard_control_sensors_enabled_extended": leak,
                   "onboard_control_sensors_health_extended": 0 if self.leak else leak}
        return mav.MAVLink_sys_status_message(present, enabled, healthy, 0, sum(self.cell_mv),
                                              self.current_ca, self.remaining, 0, 0, 0, 0, 0,
                                              0, **ext)

    def _loop(self) -> None:
        last: dict[str, float] = {}
        while self._running:
            while (msg := self.conn.recv_msg()) is not None:
                if msg.get_type() == "BAD_DATA":
                    continue
                with self.lock:
                    self.received.append((time.monotonic(), msg))
                self._handle(msg)
            self._send_streams(time.monotonic(), last)
            time.sleep(0.002)
