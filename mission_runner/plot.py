"""The flown path of a mission: top view (east right, north up) and depth over time."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mission_runner.runner import MissionResult  # noqa: E402


def plot_path(result: MissionResult, path: Path, title: str | None = None) -> None:
    t = np.array([s.t for s in result.path])
    p = np.array([s.position for s in result.path])
    wps = np.array([w.position for w in result.mission.waypoints])
    fig, (top, depth) = plt.subplots(1, 2, figsize=(11, 4.5),
                                     gridspec_kw={"width_ratios": [1, 1.4]})
    top.plot(p[:, 1], p[:, 0], lw=1.2, label="flown")
    top.plot(wps[:, 1], wps[:, 0], "k--", lw=0.6, alpha=0.5)
    top.scatter(wps[:, 1], wps[:, 0], marker="x", color="k", zorder=3, label="waypoints")
    for k, w in enumerate(wps):
        top.annotate(str(k + 1), (w[1], w[0]), textcoords="offset points", xytext=(4, 4))
    top.set_xlabel("y east (m)")
    top.set_ylabel("x north (m)")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(alpha=0.3)
    top.legend(loc="best", fontsize=8)
    top.set_title("top view")
    t0 = t[0] if len(t) else 0.0
    depth.plot(t - t0, p[:, 2], lw=1.2, label="depth")
    for leg in result.legs:
        depth.axvline(leg.end_s - t0, color="k", lw=0.5, alpha=0.3)
        depth.plot([leg.start_s - t0, leg.end_s - t0], [leg.waypoint.position[2]] * 2, "k--",
                   lw=0.8, alpha=0.6)
    depth.invert_yaxis()
    depth.set_xlabel("time (s); a line per reached or failed leg")
    depth.set_ylabel("z down (m)")
    depth.grid(alpha=0.3)
    depth.set_title("depth and each leg's goal depth (dashed)")
    fig.suptitle(title or result.summary(), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
