"""Rotations, batched over a leading axis. Quaternions are stored x, y, z, w.

The quaternion q rotates body vectors into NED: v_ned = R(q) v_body
(Fossen 2021, eq. 2.72, written here for the x, y, z, w storage order of
INTERFACE.md). Euler angles (roll, pitch, yaw; ZYX) are for people only.
"""

from __future__ import annotations

import numba as nb
import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis of (..., 3) arrays (broadcasting): ``np.cross``'s numbers
    without its axis bookkeeping, which costs ~15 µs a call at the 20 Hz control rate."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


@nb.njit(cache=True, inline="always")
def rotation_entries(qx, qy, qz, qw):
    """R(q) of a unit quaternion as its nine entries r00, r01, ..., r22 (Fossen 2021,
    eq. 2.72, x, y, z, w storage): the one place R(q) is written, compiled inline into
    :func:`quat_to_rotmat` and into the simulator's kernel."""
    return (1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
            2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
            2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy))


@nb.njit(cache=True)
def _rotmat_rows(q, out):
    for i in range(q.shape[0]):
        (out[i, 0, 0], out[i, 0, 1], out[i, 0, 2], out[i, 1, 0], out[i, 1, 1], out[i, 1, 2],
         out[i, 2, 0], out[i, 2, 1], out[i, 2, 2]) = rotation_entries(q[i, 0], q[i, 1],
                                                                      q[i, 2], q[i, 3])


def quat_to_rotmat(q: np.ndarray) -> np.ndarray:
    """R(q) of a unit quaternion, shape (..., 4) -> (..., 3, 3) (Fossen 2021, eq. 2.72).

    Compiled (numba): with numpy's forty array operations one vehicle took 30 µs, a
    tenth of a lockstep step's budget; compiled it takes ~1 µs."""
    q = np.asarray(q, dtype=float)
    flat = np.ascontiguousarray(q.reshape(-1, 4))
    out = np.empty((flat.shape[0], 3, 3))
    _rotmat_rows(flat, out)
    return out.reshape(q.shape[:-1] + (3, 3))


def euler_to_quat(roll, pitch, yaw) -> np.ndarray:
    """Quaternion (x, y, z, w) of ZYX Euler angles, R = Rz(yaw) Ry(pitch) Rx(roll)
    (Fossen 2021, eq. 2.18 and 2.83). Broadcasts over its arguments."""
    roll, pitch, yaw = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (roll, pitch, yaw)))
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=-1,
    )


def quat_to_euler(q: np.ndarray) -> np.ndarray:
    """ZYX Euler angles (roll, pitch, yaw) of a quaternion; pitch clipped at ±π/2."""
    R = quat_to_rotmat(q)
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    pitch = -np.arcsin(np.clip(R[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.concatenate([-q[..., :3], q[..., 3:]], axis=-1)


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a ⊗ b (x, y, z, w storage), so that R(a ⊗ b) = R(a) R(b)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    av, aw = a[..., :3], a[..., 3:]
    bv, bw = b[..., :3], b[..., 3:]
    vec = aw * bv + bw * av + cross(av, bv)
    w = aw * bw - np.sum(av * bv, axis=-1, keepdims=True)
    return np.concatenate([vec, w], axis=-1)


def quat_log(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis · angle, angle in [0, π]) of a unit quaternion.

    The vector of log(R(q)) in so(3), computed from the quaternion so that it stays
    accurate at angles near 0 and near π, where the matrix formula is ill-conditioned.
    """
    q = np.asarray(q, dtype=float)
    # q and -q are the same rotation: take the one with w >= 0 (angle <= π).
    sign = np.where(q[..., 3:] < 0.0, -1.0, 1.0)
    v = q[..., :3] * sign
    w = q[..., 3] * sign[..., 0]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, w)
    # angle / s -> 2 / w as s -> 0 (first-order series keeps small errors exact).
    safe = s > 1e-12
    scale = np.where(safe, angle / np.where(safe, s, 1.0), 2.0 / np.maximum(w, 1e-300))
    return v * scale[..., None]


def attitude_error(q: np.ndarray, q_goal: np.ndarray) -> np.ndarray:
    """The paper's attitude error e_θ = vee(log(Rᵀ R_d)) (Boré et al., eqs. 2-3).

    Rᵀ R_d is the rotation of conj(q) ⊗ q_d, so e_θ is expressed in the body frame.
    Its norm is θ, the paper's single attitude metric (eq. 4).
    """
    return quat_log(quat_multiply(quat_conjugate(q), q_goal))


def normalize_quat(q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)
