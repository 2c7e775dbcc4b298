"""Fly one mission over LCM and report it: the main job of ``make run-sim``.

Publishes SIM_RESET at the start pose (default: the paper's Fig. 3 start), follows
SIM_STATE, POWER and CONTROLLER_STATUS, prints a live one-line status every second
(time, position error, attitude error, power, controller state) and at the end a
summary (RMSE x, y, z, θ, settling time, energy, log file), then exits 0.
"""

from __future__ import annotations

import os
import sys
import time

import auvlcm
import navlcm
import numpy as np

from auvstack import DEFAULT_GOAL_POSITION, FIG3_START, auth, lcmio, messages, metrics
from auvstack.cli import (
    OneLineArgumentParser,
    add_auth_argument,
    add_lcm_arguments,
    parse_numbers,
    run_main,
)
from auvstack.rotations import attitude_error, euler_to_quat

PROG = "mission"
FIG3_START_TEXT = ",".join(f"{v:.7f}" for v in FIG3_START)


def main(argv=None) -> int:
    p = OneLineArgumentParser(prog=PROG, description=__doc__)
    add_lcm_arguments(p)
    p.add_argument("--start", default=FIG3_START_TEXT,
                   help="x,y,z,roll,pitch,yaw (m, rad); default the paper's Fig. 3 start")
    p.add_argument("--duration", type=float, default=40.0, help="mission length, s")
    p.add_argument("--seed", type=int, default=1, help="the sensors' noise seed (SIM_RESET)")
    add_auth_argument(p)
    args = p.parse_args(argv)

    def body():
        start = parse_numbers(args.start, 6, "--start", "x,y,z,roll,pitch,yaw")
        lc = lcmio.open_lcm(args.lcm_url, PROG)
        ch = lcmio.Channels(args.prefix)
        goal = np.array(DEFAULT_GOAL_POSITION)
        goal_q = np.array([0.0, 0.0, 0.0, 1.0])
        samples: list[tuple[float, np.ndarray, np.ndarray]] = []
        power = {"w": 0.0, "energy": 0.0}
        status = {"state": "?"}
        t0 = [None]

        def on_state(chan, data):
            try:
                m = navlcm.odometry_light_t.decode(data)
                pos, q, _ = messages.odometry_from_msg(m)
            except Exception:
                return
            if t0[0] is None:
                return
            samples.append((time.monotonic() - t0[0], pos - goal,
                            attitude_error(q[None], goal_q[None])[0]))

        def on_power(chan, data):
            try:
                m = auvlcm.power_t.decode(data)
            except Exception:
                return
            if t0[0] is not None:
                power["w"], power["energy"] = m.total_w, m.energy_j

        def on_status(chan, data):
            try:
                status["state"] = auvlcm.controller_status_t.decode(data).state
            except Exception:
                pass

        lcmio.subscribe(lc, ch.SIM_STATE, on_state)
        lcmio.subscribe(lc, ch.POWER, on_power)
        lcmio.subscribe(lc, ch.CONTROLLER_STATUS, on_status)
        reset = auvlcm.sim_reset_t()
        messages.fill_pose(reset.pose, start[:3], euler_to_quat(*start[3:]))
        reset.seed = args.seed
        reset.header.timestamp = lcmio.now_us()
        key = auth.key_from_args(args.auth_key)
        lc.publish(ch.SIM_RESET, auth.encode_command(ch.SIM_RESET, reset,
                                                     auth.Signer(key) if key else None))
        t0[0] = time.monotonic()
        next_print = 1.0
        while time.monotonic() - t0[0] < args.duration:
            lcmio.handle(lc, 50)
            t = time.monotonic() - t0[0]
            if t >= next_print and samples:
                _, e_p, e_th = samples[-1]
                print(f"t={t:5.1f} s  |e_p|={np.linalg.norm(e_p):6.3f} m  "
                      f"theta={np.linalg.norm(e_th):5.3f} rad  power={power['w']:6.1f} W  "
                      f"controller={status['state']}", flush=True)
                next_print += 1.0
        if len(samples) < 10:
            sys.stderr.write(f"{PROG}: error: only {len(samples)} SIM_STATE messages in "
                             f"{args.duration:.0f} s: is sim_node running on this URL?\n")
            return 1
        e_p = np.array([s[1] for s in samples])[:, None, :]
        e_th = np.array([s[2] for s in samples])[:, None, :]
        dt = float(np.median(np.diff([s[0] for s in samples])))
        m = metrics.episode_metrics(e_p, e_th, np.zeros((1, 1)), dt)
        ts = m.settling_time_s[0]
        print(f"summary: RMSE x {m.rmse_x[0]:.3f} m, y {m.rmse_y[0]:.3f} m, z {m.rmse_z[0]:.3f} m,"
              f" theta {m.rmse_theta[0]:.3f} rad; settling time "
              f"{'not settled' if not np.isfinite(ts) else f'{ts:.1f} s'}; energy "
              f"{power['energy']:.0f} J; final error {m.final_position_error_m[0]:.3f} m / "
              f"{m.final_attitude_error_rad[0]:.3f} rad", flush=True)
        log = os.environ.get("MOLA_LOG_FILE")
        if log:
            print(f"log file: {log}", flush=True)
        return 0

    return run_main(PROG, body)


if __name__ == "__main__":
    sys.exit(main())
