import math

import numpy as np
import pinocchio as pin
import pytest

from skillgrade.robot.smoothing import (
    ToolMotionLimits,
    ToolMotionSmoother,
    plan_joint_trajectory,
    plan_tool_trajectory,
)
from skillgrade.world_model.tool import ToolPose

DT = 0.001
START = ToolPose(0.125, 0.33, 0.15, math.radians(10))


def _run(smoother, commands):
    """Positions (x, z, theta, psi), velocities and accelerations of the smoother's states under
    ``commands``: (vx, vz, theta) or (vx, vz, theta, psi) per cycle."""
    states = [smoother.state]
    for command in commands:
        states.append(smoother.update(*command))
    pos = np.array([[s.pose.x_m, s.pose.z_m, s.pose.theta_rad, s.pose.psi_rad] for s in states])
    vel = np.array([s.velocity for s in states])
    acc = np.array([s.acceleration for s in states])
    return pos, vel, acc


def test_online_smoothing_stays_within_velocity_acceleration_and_jerk_limits():
    limits = ToolMotionLimits()
    smoother = ToolMotionSmoother(START, DT, limits)
    rng = np.random.default_rng(0)
    commands = []
    for _ in range(40):  # setpoints jumping every 100 ms, some beyond the limits
        cmd = (rng.uniform(0, 0.08), rng.uniform(-0.08, 0.08), math.radians(rng.uniform(10, 60)),
               math.radians(rng.uniform(-45, 45)))
        commands += [cmd] * 100
    pos, vel, acc = _run(smoother, commands)
    eps = 1e-9
    assert np.all(np.abs(vel) <= np.array(limits.velocity) + eps)
    assert np.all(np.abs(acc) <= np.array(limits.acceleration) + eps)
    jerk = np.diff(acc, axis=0) / DT
    assert np.all(np.abs(jerk) <= np.array(limits.jerk) * (1 + 1e-6) + eps)
    # positions integrate the velocities (no jumps)
    assert np.all(np.abs(np.diff(pos, axis=0)) <= np.array(limits.velocity) * DT + eps)


def test_velocity_targets_beyond_the_limit_are_clipped():
    smoother = ToolMotionSmoother(START, DT)
    _, vel, _ = _run(smoother, [(1.0, -1.0, START.theta_rad)] * 2000)
    assert vel[-1, 0] == pytest.approx(0.05) and vel[-1, 1] == pytest.approx(-0.05)


def test_angle_reaches_its_target_and_rests():
    smoother = ToolMotionSmoother(START, DT)
    pos, vel, _ = _run(smoother, [(0.0, 0.0, math.radians(45))] * 2000)
    assert pos[-1, 2] == pytest.approx(math.radians(45), abs=1e-9)
    assert vel[-1, 2] == pytest.approx(0, abs=1e-9)
    assert pos[-1, 0] == pytest.approx(START.x_m) and smoother.state.pose.y_m == START.y_m


def test_axes_are_independent():
    """A new angle does not slow the progress: no synchronisation across axes."""
    a = ToolMotionSmoother(START, DT)
    b = ToolMotionSmoother(START, DT)
    pa, _, _ = _run(a, [(0.03, 0.0, START.theta_rad)] * 500)
    pb, _, _ = _run(b, [(0.03, 0.0, math.radians(60))] * 500)
    np.testing.assert_allclose(pa[:, 0], pb[:, 0], atol=1e-12)


def test_tool_trajectory_is_complete_and_limited():
    goal = ToolPose(0.125, 0.33, 0.10, math.radians(45))
    limits = ToolMotionLimits()
    traj = plan_tool_trajectory(START, goal, limits)
    t = np.arange(0.0, traj.duration_s + DT, DT)
    samples = [traj.at(s) for s in t]
    vel = np.array([v for _, v in samples])
    assert np.all(np.abs(vel) <= np.array(limits.velocity) + 1e-9)
    end, v_end = traj.at(traj.duration_s)
    expected = (goal.x_m, goal.z_m, goal.theta_rad)
    assert (end.x_m, end.z_m, end.theta_rad) == pytest.approx(expected, abs=1e-9)
    assert np.allclose(v_end, 0, atol=1e-9)


def test_joint_trajectory_reaches_the_goal_within_joint_speed_limits(gen3, gen3_ik):
    goal = gen3_ik.solve(ToolPose(0.7, 0.33, 0.1, math.radians(40))).q
    traj = plan_joint_trajectory(gen3, gen3.home_q, goal, velocity_fraction=1.0)
    for t in np.arange(0.0, traj.duration_s, 0.005):
        _, v = traj.at(t)
        assert np.all(np.abs(v) <= gen3.limits.velocity_rad_s + 1e-9)
    q_end, v_end = traj.at(traj.duration_s)
    assert np.linalg.norm(pin.difference(gen3.model, q_end, goal)) < 1e-9
    assert np.allclose(v_end, 0, atol=1e-9)


def test_joint_trajectory_takes_continuous_joints_the_short_way(gen3):
    a = gen3.angles(gen3.home_q)
    start, goal = a.copy(), a.copy()
    start[0], goal[0] = math.pi - 0.1, -math.pi + 0.1  # 0.2 rad apart across the wrap
    traj = plan_joint_trajectory(gen3, gen3.q_from_angles(start), gen3.q_from_angles(goal))
    assert traj.duration_s < 1.0


def test_bad_limits_are_refused():
    with pytest.raises(ValueError):
        ToolMotionLimits(velocity=(0.05, 0.0, 1.0))


# --- the yaw psi, a fourth axis (issue 15) ---

YAWED = ToolMotionLimits(
    velocity=(0.05, 0.05, 1.0, 0.5), acceleration=(0.25, 0.25, 4.0, 1.5), jerk=(2.5, 2.5, 40.0, 10.0)
)


def test_three_limits_give_the_yaw_thetas_and_four_are_kept():
    three = ToolMotionLimits(velocity=(0.05, 0.05, 0.8), acceleration=(0.2, 0.2, 3.0), jerk=(2.0, 2.0, 30.0))
    assert three.velocity == (0.05, 0.05, 0.8, 0.8)
    assert three.acceleration == (0.2, 0.2, 3.0, 3.0) and three.jerk == (2.0, 2.0, 30.0, 30.0)
    assert YAWED.velocity == (0.05, 0.05, 1.0, 0.5)
    assert len(ToolMotionLimits().velocity) == 4
    for bad in ((0.05, 1.0), (0.05, 0.05, 1.0, 0.0), (0.05, 0.05, 1.0, 1.0, 1.0), (0.05, 0.05, 1.0, -1.0)):
        with pytest.raises(ValueError):
            ToolMotionLimits(velocity=bad)


def test_a_yaw_step_is_reached_within_its_own_limits():
    smoother = ToolMotionSmoother(START, DT, YAWED)
    goal = math.radians(35)
    pos, vel, acc = _run(smoother, [(0.02, 0.0, START.theta_rad, goal)] * 3000)
    eps = 1e-9
    assert np.abs(vel[:, 3]).max() == pytest.approx(YAWED.velocity[3], rel=1e-6)  # 0.61 rad: cruises
    assert np.abs(vel[:, 3]).max() <= YAWED.velocity[3] + eps
    assert np.abs(acc[:, 3]).max() <= YAWED.acceleration[3] + eps
    assert np.abs(np.diff(acc[:, 3]) / DT).max() <= YAWED.jerk[3] * (1 + 1e-6) + eps
    assert np.abs(np.diff(pos[:, 3])).max() <= YAWED.velocity[3] * DT + eps
    assert pos[-1, 3] == pytest.approx(goal, abs=1e-9) and vel[-1, 3] == pytest.approx(0.0, abs=1e-9)
    assert smoother.state.pose.psi_rad == pos[-1, 3]
    # the yaw does not slow the progress, nor the angle (no synchronisation)
    assert vel[-1, 0] == pytest.approx(0.02) and np.all(pos[:, 2] == START.theta_rad)


def test_no_yaw_given_holds_the_yaw_of_the_reset_pose():
    start = ToolPose(0.2, 0.33, 0.15, math.radians(20), math.radians(-30))
    smoother = ToolMotionSmoother(start, DT)
    pos, vel, _ = _run(smoother, [(0.02, 0.0, math.radians(40))] * 500)
    assert np.all(pos[:, 3] == start.psi_rad) and np.all(vel[:, 3] == 0.0)
    smoother.update(0.02, 0.0, math.radians(40), math.radians(10))  # a yaw target given once...
    pos, _, _ = _run(smoother, [(0.02, 0.0, math.radians(40))] * 2000)  # ...then none: back
    assert pos[-1, 3] == pytest.approx(start.psi_rad, abs=1e-9)
    smoother.reset(ToolPose(0.3, 0.33, 0.15, 0.3, 0.2), velocity=(0.01, 0.0, 0.0))
    assert list(smoother.state.velocity) == [0.01, 0.0, 0.0, 0.0]
    pos, _, _ = _run(smoother, [(0.0, 0.0, 0.3)] * 10)
    assert np.all(pos[:, 3] == 0.2)
    with pytest.raises(ValueError):
        smoother.reset(START, velocity=(0.0, 0.0))


def _smoother_before_the_yaw(start, limits):
    """The 3-DOF smoother of before issue 15: Ruckig over (x, z, theta) alone."""
    from ruckig import ControlInterface, InputParameter, OutputParameter, Ruckig, Synchronization

    otg, inp, out = Ruckig(3, DT), InputParameter(3), OutputParameter(3)
    inp.max_velocity, inp.max_acceleration = list(limits.velocity[:3]), list(limits.acceleration[:3])
    inp.max_jerk = list(limits.jerk[:3])
    inp.per_dof_control_interface = [ControlInterface.Velocity] * 2 + [ControlInterface.Position]
    inp.synchronization = Synchronization.No
    inp.current_position = [start.x_m, start.z_m, start.theta_rad]
    inp.current_velocity = inp.current_acceleration = [0.0] * 3
    inp.target_position, inp.target_acceleration = [start.x_m, start.z_m, 0.0], [0.0] * 3

    def update(vx, vz, th):
        inp.target_velocity = [min(max(vx, -0.05), 0.05), min(max(vz, -0.05), 0.05), 0.0]
        inp.target_position = [start.x_m, start.z_m, th]
        otg.update(inp, out)
        out.pass_to_input(inp)
        return list(out.new_position), list(out.new_velocity)

    return update


def test_without_a_yaw_the_smoother_moves_as_before_to_the_bit():
    limits = ToolMotionLimits()
    smoother, before = ToolMotionSmoother(START, DT, limits), _smoother_before_the_yaw(START, limits)
    rng = np.random.default_rng(4)
    for _ in range(30):
        cmd = (rng.uniform(0, 0.08), rng.uniform(-0.08, 0.08), math.radians(rng.uniform(10, 60)))
        for _ in range(50):
            state = smoother.update(*cmd)
            p, v = before(*cmd)
            assert [state.pose.x_m, state.pose.z_m, state.pose.theta_rad] == p
            assert list(state.velocity[:3]) == v and state.pose.psi_rad == 0.0


def test_tool_trajectory_turns_the_yaw_in_sync():
    goal = ToolPose(0.2, 0.33, 0.12, math.radians(30), math.radians(40))
    traj = plan_tool_trajectory(START, goal, YAWED)
    t = np.arange(0.0, traj.duration_s + DT, DT)
    samples = [traj.at(s) for s in t]
    vel = np.array([v for _, v in samples])
    psi = np.array([p.psi_rad for p, _ in samples])
    assert vel.shape[1] == 4 and np.all(np.abs(vel) <= np.array(YAWED.velocity) + 1e-9)
    assert np.all(np.diff(psi) >= -1e-12)  # one monotonic turn
    # synchronised: the yaw (0.70 rad at 0.5 rad/s) is the longest axis; all end together
    assert traj.duration_s > goal.psi_rad / YAWED.velocity[3]
    end, v_end = traj.at(traj.duration_s)
    assert (end.x_m, end.z_m, end.theta_rad, end.psi_rad) == pytest.approx(
        (goal.x_m, goal.z_m, goal.theta_rad, goal.psi_rad), abs=1e-9
    )
    assert np.allclose(v_end, 0, atol=1e-9)
    half, _ = traj.at(traj.duration_s / 2)
    assert 0 < half.x_m - START.x_m < goal.x_m - START.x_m  # the other axes move meanwhile


def test_a_tool_trajectory_without_a_yaw_is_the_one_before():
    """psi 0 to 0: the same motion as the 3-DOF trajectory of before issue 15."""
    from ruckig import InputParameter

    goal = ToolPose(0.3, 0.33, 0.10, math.radians(45))
    limits = ToolMotionLimits()
    traj = plan_tool_trajectory(START, goal, limits)
    inp = InputParameter(3)
    inp.current_position = [START.x_m, START.z_m, START.theta_rad]
    inp.target_position = [goal.x_m, goal.z_m, goal.theta_rad]
    inp.max_velocity, inp.max_acceleration = list(limits.velocity[:3]), list(limits.acceleration[:3])
    inp.max_jerk = list(limits.jerk[:3])
    from skillgrade.robot.smoothing import _calculate

    before = _calculate(inp)
    assert traj.duration_s == pytest.approx(before.duration, abs=1e-12)
    for t in np.linspace(0, traj.duration_s, 50):
        pose, v = traj.at(t)
        p, v3, _ = before.at_time(t)
        assert [pose.x_m, pose.z_m, pose.theta_rad] == pytest.approx(p, abs=1e-12)
        assert pose.psi_rad == 0.0 and v[3] == 0.0 and list(v[:3]) == pytest.approx(v3, abs=1e-12)
