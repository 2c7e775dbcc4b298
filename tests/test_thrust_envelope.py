"""evaluation/analysis/thrust_envelope.py: the pure-force envelope, by hand and for MOLA."""


import numpy as np
import pytest

from evaluation.analysis import thrust_envelope


def test_max_pure_force_by_hand():
    """Three thrusters along body x, y, z through the centre: no moment arm."""
    configuration = np.zeros((6, 3))
    configuration[:3, :3] = np.eye(3)
    force = thrust_envelope.max_pure_force
    assert force(configuration, (1, 0, 0), -30.0, 50.0) == pytest.approx(50.0)
    assert force(configuration, (-2, 0, 0), -30.0, 50.0) == pytest.approx(30.0)
    assert force(configuration, (1, 1, 0), -30.0, 50.0) == pytest.approx(50.0 * np.sqrt(2))
    # A thruster with a moment arm cannot push without turning: the pure force is 0.
    configuration[4, 0] = 0.5
    assert force(configuration, (1, 0, 0), -30.0, 50.0) == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ValueError, match="non-zero"):
        force(configuration, (0, 0, 0), -30.0, 50.0)
    with pytest.raises(ValueError, match="6 × n"):
        force(configuration[:3], (1, 0, 0), -30.0, 50.0)


def test_mola_pushes_hardest_along_body_z_and_least_along_the_diagonal(capsys):
    assert thrust_envelope.main([]) == 0
    rows = {line.split("|")[1].strip(): [float(c) for c in line.split("|")[2:-1]]
            for line in capsys.readouterr().out.splitlines() if line.startswith("| x")
            or line.startswith("| y")}
    yaw, pitch = rows["x → y (yaw)"], rows["x → z (pitch)"]
    assert yaw[0] == yaw[-1] > yaw[4]  # body x = body y > the diagonal
    assert pitch[-1] > pitch[0] > pitch[4]  # body z the strongest
