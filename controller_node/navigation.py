"""Navigation: ground truth (simulation) or dead reckoning from DVL + IMU + depth.

Dead reckoning (batched over N vehicles; controller_node runs N = 1, the robustness
evaluation all 729) uses only what the vehicle has:

- attitude q and body rates ω from the IMU (newest sample);
- body velocity at the origin from the DVL, corrected for its lever arm:
  v = v_dvl − ω × r_dvl (the DVL measures v + ω × r_dvl);
- between DVL samples (5 Hz on MOLA), and without bottom lock (sentinel), the velocity
  is propagated with the IMU's specific force: v̇ = f + R(q)ᵀ [0, 0, g] − ω × v
  (the accelerometer measures f = v̇ + ω × v − Rᵀ g);
- position integrated in NED with the trapezoidal rule on R(q) v between control steps;
- z replaced by the depth sensor at every depth sample (MOLA: 1 Hz).

Initial fix: in simulation every SIM_RESET sets the position (and twist); on hardware
``--initial-fix x,y,z`` sets it at start, and any later SIM_RESET on the bus acts as a
commanded fix (e.g. from a GPS at the surface).
"""

from __future__ import annotations

import numpy as np

from auvstack.rotations import cross, quat_to_rotmat


class DeadReckoning:
    def __init__(self, dvl_lever_arm, gravity: float, initial_position=(0.0, 0.0, 0.0)):
        self.r_dvl = np.asarray(dvl_lever_arm, dtype=float)
        self.g = gravity
        self.fix(np.atleast_2d(initial_position))

    def fix(self, position, nu=None, quaternion=None) -> None:
        """(Re)start from known positions (N, 3), twists (N, 6) and attitudes (N, 4)."""
        self.position = np.atleast_2d(np.asarray(position, dtype=float)).copy()
        n = self.position.shape[0]
        nu = np.zeros((n, 6)) if nu is None else np.atleast_2d(np.asarray(nu, dtype=float))
        self.v_body = nu[:, :3].copy()
        self.omega = nu[:, 3:].copy()
        self.quaternion = (np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)) if quaternion is None
                           else np.atleast_2d(np.asarray(quaternion, dtype=float)).copy())
        self.specific_force: np.ndarray | None = None
        self.last_time_us: int | None = None
        self.bottom_lock = np.zeros(n, dtype=bool)
        self._v_prev_ned: np.ndarray | None = None
        self._a_prev: np.ndarray | None = None
        self.v_dvl = np.zeros((n, 3))
        self._depth_fix: np.ndarray | None = None

    def fix_position(self, position) -> None:
        """A position fix (N, 3) NED: the estimate jumps there; velocity, attitude and the
        integration clock stay."""
        self.position = np.atleast_2d(np.asarray(position, dtype=float)).copy()

    def restart_clock(self) -> None:
        """Forget the time of the last prediction: after a gap in the data, the next
        prediction starts the integration again instead of spanning the gap."""
        self.last_time_us = None

    def estimate(self, i: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Copies of vehicle ``i``'s position (NED), attitude and body twist."""
        return self.position[i].copy(), self.quaternion[i].copy(), self.nu[i].copy()

    def on_imu(self, quaternion, omega, specific_force) -> None:
        self.quaternion = np.atleast_2d(np.asarray(quaternion, dtype=float))
        self.omega = np.atleast_2d(np.asarray(omega, dtype=float))
        self.specific_force = np.atleast_2d(np.asarray(specific_force, dtype=float))

    def on_dvl(self, v_dvl, lock=None) -> None:
        """DVL body velocities (N, 3); ``lock`` (N,) False where there is no bottom lock
        (those keep propagating). A single ``None`` means no lock for the one vehicle."""
        if v_dvl is None:
            self.bottom_lock[:] = False
            return
        v = np.atleast_2d(np.asarray(v_dvl, dtype=float))
        lock = np.ones(len(v), dtype=bool) if lock is None else np.asarray(lock, dtype=bool)
        self.bottom_lock = lock
        # Kept raw: the lever-arm correction uses the rate of the same instant, which
        # may arrive (IMU) after the DVL message.
        self.v_dvl = np.where(lock[:, None], v, 0.0)

    def on_depth(self, depth) -> None:
        """A depth sample of the coming control instant: replaces z after the prediction
        to that instant (applying it before would add one step's displacement to it)."""
        self._depth_fix = np.broadcast_to(np.asarray(depth, dtype=float),
                                          (self.position.shape[0],)).copy()
        if self.last_time_us is None:
            self.position[:, 2] = self._depth_fix

    def _v_dot(self) -> np.ndarray:
        if self.specific_force is None:
            return np.zeros_like(self.v_body)
        R = quat_to_rotmat(self.quaternion)
        gravity_body = np.einsum("nji,j->ni", R, np.array([0.0, 0.0, self.g]))
        return self.specific_force + gravity_body - cross(self.omega, self.v_body)

    def predict(self, time_us: int, dvl_fresh) -> None:
        """Advance to ``time_us``. ``dvl_fresh`` (bool or (N,)): a DVL velocity arrived
        for this instant; elsewhere propagate the velocity with the IMU (trapezoidal)."""
        if self.last_time_us is None:
            self.last_time_us = time_us
            self._take_depth()
            return
        dt = (time_us - self.last_time_us) * 1e-6
        self.last_time_us = time_us
        if dt <= 0:
            return
        R = quat_to_rotmat(self.quaternion)
        v_prev = (np.einsum("nij,nj->ni", R, self.v_body) if self._v_prev_ned is None
                  else self._v_prev_ned)
        fresh = np.broadcast_to(np.asarray(dvl_fresh, dtype=bool), (len(self.v_body),))
        a_now = self._v_dot()
        a_prev = a_now if self._a_prev is None else self._a_prev
        propagated = self.v_body + 0.5 * (a_prev + a_now) * dt  # trapezoidal
        measured = self.v_dvl - cross(self.omega, self.r_dvl)
        self.v_body = np.where(fresh[:, None], measured, propagated)
        self._a_prev = self._v_dot()
        v_ned = np.einsum("nij,nj->ni", R, self.v_body)
        self.position = self.position + 0.5 * (v_prev + v_ned) * dt
        self._v_prev_ned = v_ned
        self._take_depth()

    def _take_depth(self) -> None:
        if self._depth_fix is not None:
            self.position[:, 2] = self._depth_fix
            self._depth_fix = None

    @property
    def nu(self) -> np.ndarray:
        return np.concatenate([self.v_body, self.omega], axis=-1)
