"""Where a GOAL may be, and which goals a controller trained for level goals accepts.

A ``GOAL`` is accepted when its values are finite and its quaternion is a unit one
(:mod:`auvstack.messages`), its position lies in the workspace below, and, for a
controller that only knows level goals (the TQC policies), it is level. controller_node
refuses any other goal with the ``GOAL_REFUSED`` state and keeps holding the previous
one (docs/interface.md, "Goals").

The default workspace is a cylinder around the NED origin: horizontal distance
≤ 200 m and depth 0-100 m. It bounds what a mistyped goal can make the vehicle do;
controller_node's ``--workspace-radius`` and ``--max-depth`` change it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvstack.rotations import quat_to_euler

#: A goal counts as level when its roll and pitch are both within this (rad).
LEVEL_TOLERANCE_RAD = 0.01


@dataclass(frozen=True)
class Workspace:
    """Goals with horizontal distance ≤ ``radius_m`` from the NED origin and depth in
    [0, ``max_depth_m``]."""

    radius_m: float = 200.0
    max_depth_m: float = 100.0

    def __post_init__(self):
        if not (np.isfinite(self.radius_m) and self.radius_m > 0):
            raise ValueError(f"workspace radius must be > 0 m, got {self.radius_m}")
        if not (np.isfinite(self.max_depth_m) and self.max_depth_m > 0):
            raise ValueError(f"workspace max depth must be > 0 m, got {self.max_depth_m}")

    def refusal(self, position) -> str | None:
        """Why ``position`` (NED, m) is outside the workspace, or None."""
        x, y, z = (float(v) for v in position)
        horizontal = float(np.hypot(x, y))
        if horizontal > self.radius_m:
            return (f"goal {horizontal:.1f} m from the origin, outside the workspace radius "
                    f"{self.radius_m:g} m")
        if not 0.0 <= z <= self.max_depth_m:
            return f"goal depth {z:.2f} m outside the workspace 0-{self.max_depth_m:g} m"
        return None


def is_level(quaternion, tolerance_rad: float = LEVEL_TOLERANCE_RAD) -> bool:
    """True when the attitude's roll and pitch are both within ``tolerance_rad`` of 0."""
    return level_refusal(quaternion, tolerance_rad) is None


def level_refusal(quaternion, tolerance_rad: float = LEVEL_TOLERANCE_RAD) -> str | None:
    """Why a goal attitude is not level, or None."""
    roll, pitch, _ = quat_to_euler(np.asarray(quaternion, dtype=float))
    if abs(roll) <= tolerance_rad and abs(pitch) <= tolerance_rad:
        return None
    return (f"goal not level (roll {roll:.3f}, pitch {pitch:.3f} rad): this controller "
            f"was trained for level goals only")
