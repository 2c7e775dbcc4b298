"""Where a training run keeps its weights-only snapshots: one place for their names, used by
training, shipping and the learning curve (no SB3 import, so listing them stays cheap)."""

from __future__ import annotations

from pathlib import Path


def snapshot_file(run_dir: Path, env_steps: int) -> Path:
    """The weights-only snapshot a run writes at the checkpoint after ``env_steps``."""
    return Path(run_dir) / "snapshots" / f"policy_{int(env_steps)}.safetensors"


def run_snapshots(run_dir: Path) -> dict[int, Path]:
    """A run's snapshots by env steps, in order (the names :func:`snapshot_file` writes)."""
    found = {}
    for path in (Path(run_dir) / "snapshots").glob("policy_*.safetensors"):
        steps = path.stem.removeprefix("policy_")
        if steps.isdigit() and path == snapshot_file(run_dir, int(steps)):
            found[int(steps)] = path
    return dict(sorted(found.items()))
