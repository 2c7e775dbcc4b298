"""Navigation: ground truth (simulation) or dead reckoning from DVL + IMU + depth.

Dead reckoning uses only what the vehicle has:

- attitude q and body rates ω from the IMU (newest sample);
- body velocity at the origin from the DVL, corrected for its lever arm:
  v = v_dvl − ω × r_dvl (the DVL measures v + ω × r_dvl);
- between DVL samples (5 Hz on MOLA) the velocity is propagated with the IMU's
  specific force: v̇ = f + R(q)ᵀ [0, 0, g] − ω × v (the accelerometer measures
  f = v̇ + ω × v − Rᵀ g); without bottom lock (sentinel) it is propagated the same way;
- position integrated in NED with the trapezoidal rule on R(q) v between control steps;
- z replaced by the depth sensor at every depth sample (MOLA: 1 Hz).

Initial fix: in simulation every SIM_RESET sets the position (and twist); on hardware
``--initial-fix x,y,z`` sets it at start, and any later SIM_RESET on the bus acts as a
commanded fix (e.g. from a GPS at the surface).
"""

from __future__ import annotations

import numpy as np

from auvstack.rotations import quat_to_rotmat


class DeadReckoning:
    def __init__(self, dvl_lever_arm, gravity: float, initial_position=(0.0, 0.0, 0.0)):
        self.r_dvl = np.asarray(dvl_lever_arm, dtype=float)
        self.g = gravity
        self.fix(initial_position)

    def fix(self, position, nu=None, quaternion=None) -> None:
        self.position = np.asarray(position, dtype=float).copy()
        self.v_body = np.zeros(3) if nu is None else np.asarray(nu[:3], dtype=float).copy()
        self.omega = np.zeros(3) if nu is None else np.asarray(nu[3:], dtype=float).copy()
        self.quaternion = (np.array([0.0, 0.0, 0.0, 1.0]) if quaternion is None
                           else np.asarray(quaternion, dtype=float).copy())
        self.specific_force: np.ndarray | None = None
        self.last_time_us: int | None = None
        self.have_imu = quaternion is not None
        self.bottom_lock = False
        self._v_prev_ned: np.ndarray | None = None

    # Sensor updates (already validated by the node).
    def on_imu(self, quaternion, omega, specific_force) -> None:
        self.quaternion = np.asarray(quaternion, dtype=float)
        self.omega = np.asarray(omega, dtype=float)
        self.specific_force = np.asarray(specific_force, dtype=float)
        self.have_imu = True

    def on_dvl(self, v_dvl) -> None:
        """DVL body velocity, or None without bottom lock (keep propagating)."""
        if v_dvl is None:
            self.bottom_lock = False
            return
        self.bottom_lock = True
        self.v_body = np.asarray(v_dvl, dtype=float) - np.cross(self.omega, self.r_dvl)

    def on_depth(self, depth: float) -> None:
        self.position[2] = depth

    def _v_dot(self) -> np.ndarray:
        if self.specific_force is None:
            return np.zeros(3)
        R = quat_to_rotmat(self.quaternion)
        return self.specific_force + R.T @ np.array([0.0, 0.0, self.g]) - np.cross(
            self.omega, self.v_body)

    def predict(self, time_us: int, dvl_fresh: bool) -> None:
        """Advance to ``time_us``. ``dvl_fresh``: a DVL sample arrived for this instant
        (its velocity is already set); otherwise propagate the velocity with the IMU."""
        if self.last_time_us is None:
            self.last_time_us = time_us
            return
        dt = (time_us - self.last_time_us) * 1e-6
        self.last_time_us = time_us
        if dt <= 0:
            return
        R = quat_to_rotmat(self.quaternion)
        v_prev_ned = R @ self.v_body if self._v_prev_ned is None else self._v_prev_ned
        if not dvl_fresh:
            self.v_body = self.v_body + self._v_dot() * dt
        v_ned = R @ self.v_body
        self.position = self.position + 0.5 * (v_prev_ned + v_ned) * dt
        self._v_prev_ned = v_ned

    @property
    def nu(self) -> np.ndarray:
        return np.concatenate([self.v_body, self.omega])
