"""Any level goal: the goal-frame observation, the goal protocol, refusals, and GOAL over LCM."""

from __future__ import annotations

import auvlcm
import lcm
import numpy as np
import pytest
from conftest import Bus, run_lockstep_episode, start_lockstep_stack

from auvstack import messages
from auvstack.rotations import euler_to_quat, quat_multiply, quat_to_rotmat
from auvstack.vehicle import load_vehicle
from auvstack.workspace import Workspace, is_level
from controller_node import task
from controller_node.controllers import load_controller
from controller_node.node import ControllerNode
from evaluation.goals import GOAL_BOX_XY_M, GOAL_DEPTH_M, fly, goal_frame_metrics, goal_pairs
from evaluation.lcm_bus import goal_msg, sim_reset_pose_msg
from evaluation.rollout import evaluate, paper_grid, rollout, rollout_poses
from power_monitor.model import PowerModel

MOLA = load_vehicle("mola")
PAPER_GOAL = np.array([0.0, 0.0, 4.0])
# float32 observations: a policy's rotated run drifts from the original by rounding only
# (measured ≤ 1.4e-3 m over 800 steps on these starts); the PID computes in float64.
TOLERANCE_M = {"pid": 1e-6, "tqc-hp": 1e-2, "tqc-ea": 1e-2}


@pytest.mark.parametrize("name", ["pid", "tqc-hp", "tqc-ea"])
def test_a_rotated_and_moved_goal_gives_the_same_trajectory_rotated(name):
    """Three headings of a moved goal, flown as one batch (one goal per vehicle)."""
    grid = paper_grid()[::61]
    q0 = euler_to_quat(grid[:, 3], grid[:, 4], grid[:, 5])
    base = rollout_poses(load_controller(name, MOLA), grid[:, :3], q0, MOLA)
    headings = (-2.0, np.pi, 1.0)
    goal = np.array([3.0, -2.0, 5.0])
    starts, attitudes, goal_q, rotations = [], [], [], []
    for heading in headings:
        q_d = euler_to_quat(0.0, 0.0, heading)
        R_d = quat_to_rotmat(q_d)
        starts.append(goal + (grid[:, :3] - PAPER_GOAL) @ R_d.T)
        attitudes.append(quat_multiply(np.broadcast_to(q_d, q0.shape), q0))
        goal_q.append(np.broadcast_to(q_d, q0.shape))
        rotations.append(R_d)
    traj = rollout_poses(load_controller(name, MOLA), np.concatenate(starts),
                         np.concatenate(attitudes), MOLA, goal=goal,
                         goal_quaternion=np.concatenate(goal_q))
    n = len(grid)
    for k, (heading, R_d) in enumerate(zip(headings, rotations, strict=True)):
        rows = slice(k * n, (k + 1) * n)
        back = PAPER_GOAL + (traj.position[:, rows] - goal) @ R_d
        assert np.abs(back - base.position).max() <= TOLERANCE_M[name], heading
        assert np.linalg.norm(traj.pos_err[-1, rows], axis=-1).max() < 0.1


def test_the_paper_goal_gives_the_papers_observation_exactly():
    rng = np.random.default_rng(3)
    e_p = rng.normal(size=(50, 3))
    assert np.array_equal(task.in_goal_frame(e_p, task.GOAL_QUATERNION), e_p)


def test_goal_pairs_cover_the_box_at_every_heading_and_the_grid_half_is_the_grid():
    pairs = goal_pairs()
    assert len(pairs) >= 729
    g = pairs.goal_position
    assert np.all(np.abs(g[:, :2]) <= GOAL_BOX_XY_M)
    assert np.all((g[:, 2] >= GOAL_DEPTH_M[0]) & (g[:, 2] <= GOAL_DEPTH_M[1]))
    assert all(is_level(q) for q in pairs.goal_quaternion)
    yaw = 2 * np.arctan2(pairs.goal_quaternion[:, 2], pairs.goal_quaternion[:, 3])
    assert np.histogram(np.mod(yaw, 2 * np.pi), bins=8)[0].min() > 100  # all headings
    grid_half = pairs.select(pairs.half == "grid")
    R_d = quat_to_rotmat(grid_half.goal_quaternion)
    offsets = np.einsum("nji,nj->ni", R_d, grid_half.start_position - grid_half.goal_position)
    np.testing.assert_allclose(offsets, paper_grid()[:, :3] - PAPER_GOAL, atol=1e-12)
    rand = pairs.select(pairs.half == "random")
    d = rand.start_position - rand.goal_position
    assert np.all(np.abs(d) <= [5.0, 5.0, 2.0])
    assert goal_pairs().goal_position.tobytes() == g.tobytes()  # a fixed seed


def test_the_grid_half_of_the_goal_protocol_has_the_grids_metrics():
    """The symmetry, measured: grid episodes, each rotated to a random goal."""
    pairs = goal_pairs()
    idx = np.flatnonzero(pairs.half == "grid")[::97]
    sub = pairs.select(idx)
    power = PowerModel(MOLA.supply_voltage)
    ctrl = load_controller("pid", MOLA)
    moved = goal_frame_metrics(fly(ctrl, sub, MOLA), sub, power)
    grid = evaluate(rollout(load_controller("pid", MOLA), paper_grid()[idx], MOLA), power)
    for f in ("rmse_x", "rmse_y", "rmse_z", "rmse_theta", "settling_time_s", "mean_power_w"):
        np.testing.assert_allclose(getattr(moved, f), getattr(grid, f), rtol=1e-6, err_msg=f)


class _Node:
    """controller_node's shell on an in-process bus, driven by calling its handlers."""

    def __init__(self, controller: str, workspace=None):
        self.lc = lcm.LCM("memq://")
        self.node = ControllerNode(load_controller(controller, MOLA), MOLA, self.lc, "MOLA",
                                   clock="sim", workspace=workspace)
        odo = messages.odometry_msg([1.0, 2.0, 5.0], [0, 0, 0, 1.0], np.zeros(6))
        self.node._on_truth(odo)

    def goal(self, position, quaternion):
        return self.node._on_goal(goal_msg(position, quaternion))

    def step(self):
        self.node.control_step(self.node.stamps["truth"], 0.0)
        return self.node.state


@pytest.mark.parametrize("name", ["tqc-hp", "tqc-ea"])
def test_a_policy_refuses_a_tilted_goal_and_keeps_its_previous_one(name):
    node = _Node(name)
    assert node.goal([2.0, 3.0, 6.0], euler_to_quat(0.0, 0.0, 2.5)) is None
    assert node.step() == "OK"
    before = node.node.goal_position.copy(), node.node.goal_quaternion.copy()
    node.goal([9.0, 9.0, 9.0], euler_to_quat(0.3, 0.0, 0.0))
    state = node.step()
    assert state.startswith("GOAL_REFUSED") and "not level" in state
    assert np.array_equal(node.node.goal_position, before[0])
    assert np.array_equal(node.node.goal_quaternion, before[1])
    node.goal([1.0, 1.0, 4.0], euler_to_quat(0.0, 0.0, -1.0))
    assert node.step() == "OK"
    np.testing.assert_array_equal(node.node.goal_position, [1.0, 1.0, 4.0])


def test_the_pid_takes_a_tilted_goal():
    node = _Node("pid")
    node.goal([2.0, 3.0, 6.0], euler_to_quat(0.3, -0.2, 1.0))
    assert node.step() == "OK"
    np.testing.assert_array_equal(node.node.goal_position, [2.0, 3.0, 6.0])


@pytest.mark.parametrize("position,needle", [
    ([250.0, 0.0, 4.0], "workspace radius"),
    ([0.0, 0.0, -1.0], "depth"),
    ([0.0, 0.0, 150.0], "depth"),
])
def test_a_goal_outside_the_workspace_is_refused_by_every_controller(position, needle):
    for name in ("pid", "tqc-hp"):
        node = _Node(name)
        node.goal(position, [0, 0, 0, 1.0])
        state = node.step()
        assert state.startswith("GOAL_REFUSED") and needle in state
        np.testing.assert_array_equal(node.node.goal_position, PAPER_GOAL)
    node = _Node("pid", Workspace(radius_m=300.0, max_depth_m=200.0))
    node.goal([250.0, 0.0, 150.0], [0, 0, 0, 1.0])
    assert node.step() == "OK"


def test_a_malformed_goal_is_counted_and_changes_nothing():
    node = _Node("tqc-hp")
    assert "non-finite" in node.goal([1.0, 2.0, float("nan")], [0, 0, 0, 1.0])
    m = goal_msg([1.0, 2.0, 3.0], [0, 0, 0.5, 1.0])
    assert "unit quaternion" in node.node._on_goal(m)
    assert node.step() == "OK"
    np.testing.assert_array_equal(node.node.goal_position, PAPER_GOAL)


@pytest.mark.parametrize("name", ["pid", "tqc-hp"])
def test_goals_over_lcm_equal_in_process(procs, lcm_url, name):
    """Four pairs of the goal protocol, both halves, through the real processes: the PID
    and a policy (every shipped policy flies the same runtime path)."""
    pairs = goal_pairs()
    sub = pairs.select(np.array([0, 600, 729, 1329]))
    assert set(sub.half) == {"grid", "random"}
    start_lockstep_stack(procs, lcm_url, name, noise="off", with_power=False)
    bus = Bus(lcm_url)
    final = []
    for i in range(len(sub)):
        states = run_lockstep_episode(
            bus, sim_reset_pose_msg(sub.start_position[i], sub.start_quaternion[i]), 800,
            goal=goal_msg(sub.goal_position[i], sub.goal_quaternion[i]))
        final.append([states[-1].pose.position.x, states[-1].pose.position.y,
                      states[-1].pose.position.z])
        status = bus.decoded("MOLA.CONTROLLER_STATUS", auvlcm.controller_status_t)
        assert status and status[-1].state == "OK"
    traj = fly(load_controller(name, MOLA), sub, MOLA)
    np.testing.assert_allclose(final, traj.position[-1], rtol=0, atol=1e-9)
    assert np.linalg.norm(np.array(final) - sub.goal_position, axis=-1).max() < 0.25
