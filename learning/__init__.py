"""The RL lab: the training environment, TQC/SAC/TD3 training seeded by a PID's flights,
PID tuning and the demonstrator's design. Apart from the vehicle runtime
(controller_node), which never imports it; install with the ``[train]`` extra.

Training configs name repository files (demonstrator gains, ``init_from``) relative to
``REPO_ROOT``, so that a config works in every clone; runs write under ``runs/``.
"""

from pathlib import Path

from auvstack import REPO_ROOT  # noqa: F401  (the lab's configs name files relative to it)

CONFIG_DIR = Path(__file__).resolve().parent / "config"
