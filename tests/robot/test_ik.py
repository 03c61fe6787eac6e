import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from skillgrade.robot.ik import DlsIk
from skillgrade.robot.tool_frame import tool_pose_to_se3
from skillgrade.world_model.tool import ToolPose

DT = 0.001


def _task_path(n: int) -> list[ToolPose]:
    """A grading-like path: along the line, heights of a hill, the angle swinging 10-60 deg."""
    x = np.linspace(0.125, 0.725, n)
    z = 0.10 + 0.05 * np.sin(2 * math.pi * (x - 0.125) / 0.6)
    theta = math.radians(35) + math.radians(25) * np.sin(4 * math.pi * (x - 0.125) / 0.6)
    return [ToolPose(float(a), 0.33, float(b), float(c)) for a, b, c in zip(x, z, theta)]


def test_full_solve_converges_at_every_pose_of_a_task_path(gen3, gen3_ik):
    q = gen3.home_q
    for pose in _task_path(31):
        result = gen3_ik.solve(pose, q0=q)
        assert result.converged, pose
        assert result.position_error_m <= 1e-4 and result.rotation_error_rad <= 1e-3
        assert result.iterations < 50
        q = result.q


def test_one_step_tracking_follows_a_task_path(gen3, gen3_ik):
    """At 1 kHz the tool follows a path traversed at 30 mm/s (the paper's fastest) within 0.2 mm."""
    path = _task_path(601)  # 1 mm apart: 30 ms between poses at 30 mm/s
    q = gen3_ik.solve(path[0]).q
    worst_m, worst_rad = 0.0, 0.0
    for a, b in zip(path[:-1], path[1:]):
        for k in range(1, 34):  # interpolate the target every cycle
            s = k / 33
            target = ToolPose(
                a.x_m + s * (b.x_m - a.x_m), 0.33, a.z_m + s * (b.z_m - a.z_m),
                a.theta_rad + s * (b.theta_rad - a.theta_rad),
            )
            q = pin.integrate(gen3.model, q, gen3_ik.velocity_towards(q, target, DT) * DT)
        err = gen3_ik.pose_error(q, tool_pose_to_se3(b))
        worst_m = max(worst_m, np.linalg.norm(err[:3]))
        worst_rad = max(worst_rad, np.linalg.norm(err[3:]))
    assert worst_m < 2e-4 and worst_rad < 2e-3


def test_step_respects_velocity_limits(gen3, gen3_ik):
    far = ToolPose(0.7, 0.33, 0.25, math.radians(60))
    dq = gen3_ik.velocity_towards(gen3.home_q, far, DT)
    ratio = np.abs(dq) / gen3.limits.velocity_rad_s
    assert ratio.max() == pytest.approx(1.0)  # saturated, scaled, not exceeded


def test_step_never_crosses_a_position_limit(gen3):
    ik = DlsIk(gen3, posture_gain_per_s=0.0)
    angles = gen3.angles(gen3.home_q)
    angles[3] = gen3.limits.upper_rad[3] - 0.1  # joint 4 close to its limit
    q = gen3.q_from_angles(angles)
    unreachable = ToolPose(0.425, 0.0, 0.4, 0.0)  # folding onto the base drives joint 4 up
    reached = -np.inf
    for _ in range(3000):
        q = pin.integrate(gen3.model, q, ik.velocity_towards(q, unreachable, DT) * DT)
        a = gen3.angles(q)
        b = gen3.limits.bounded
        assert b.any()  # the Gen3 has bounded joints: the checks below see them
        assert np.all(a[b] <= gen3.limits.upper_rad[b] - ik.limit_margin_rad + 1e-9)
        assert np.all(a[b] >= gen3.limits.lower_rad[b] + ik.limit_margin_rad - 1e-9)
        reached = max(reached, a[3])
    assert reached == pytest.approx(gen3.limits.upper_rad[3] - ik.limit_margin_rad, abs=1e-6)


def test_continuous_joints_wrap(gen3, gen3_ik):
    """A seed with joint 1 at +pi - 0.01 reaches a target needing -pi + 0.01 the short way."""
    angles = gen3.angles(gen3.home_q)
    target_q = gen3.q_from_angles(angles)
    goal = gen3.tool_placement(target_q)
    seed_angles = angles.copy()
    seed_angles[2] += 0.1
    result = gen3_ik.solve(goal, q0=gen3.q_from_angles(seed_angles))
    assert result.converged
    assert np.linalg.norm(pin.difference(gen3.model, result.q, target_q)) < 0.5


def test_solution_is_deterministic(gen3, gen3_ik):
    pose = ToolPose(0.3, 0.33, 0.1, math.radians(20))
    a, b = gen3_ik.solve(pose), gen3_ik.solve(pose)
    assert np.array_equal(a.q, b.q)


# --- the yaw psi reaches the IK (issue 15) ---

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def _default_pass():
    """The default task's pass (tasks/default.yaml): x along its desired profile every 2 cm on the
    line y = 0.33 m, at the desired heights (the last pass) and 5.5 cm above (the first, the
    initial level's PE)."""
    from skillgrade.task.loader import load_task

    task = load_task(TASKS / "default.yaml")
    desired = task.desired_profile()
    x = np.arange(desired.x_m[0], desired.x_m[-1] + 0.005, 0.02)
    return task.sandbox.grading_line_y_m, x, desired.height_at(x)


@pytest.mark.parametrize(
    "psi_deg, closest, least_margin_rad",
    [
        # the plate turned towards +y (away from the arm): the shoulder reaches down and out; at
        # 60 deg from x = 0.51 m on (45 deg too at 45 deg yaw) it stands at the IK's 0.02 rad
        # margin, 2.22 of its 2.24 rad, and the other joints hold the pose
        (35.0, "joint_2", 0.02),
        (45.0, "joint_2", 0.02),
        # turned towards the arm: the wrist bends most, 0.33 rad from its limit (60 deg, x 0.20 m)
        (-35.0, "joint_6", 0.30),
    ],
)
def test_the_gen3_holds_a_yaw_along_the_default_pass(gen3, gen3_ik, psi_deg, closest, least_margin_rad):
    """Converged at every pose of the default pass at 10-60 deg, bounded joints inside their limits
    by at least the IK's margin; ``closest`` comes nearest to its limit."""
    y, x, z_desired = _default_pass()
    lim, bounded = gen3.limits, gen3.limits.bounded
    margin = {}
    for z_path in (z_desired, z_desired + 0.055):
        for theta_deg in (10.0, 20.0, 30.0, 45.0, 60.0):
            q = gen3_ik.home_q
            for xx, zz in zip(x, z_path):
                pose = ToolPose(float(xx), y, float(zz), math.radians(theta_deg), math.radians(psi_deg))
                result = gen3_ik.solve(pose, q0=q)
                assert result.converged, (psi_deg, theta_deg, xx)
                assert result.position_error_m <= 1e-4 and result.rotation_error_rad <= 1e-3
                q = result.q
                back = gen3.tool_pose(q)
                assert back.psi_rad == pytest.approx(pose.psi_rad, abs=1e-3)
                a = gen3.angles(q)[bounded]
                for j, m in zip(bounded, np.minimum(lim.upper_rad[bounded] - a, a - lim.lower_rad[bounded])):
                    name = gen3.model.names[int(j) + 1]
                    margin[name] = min(margin.get(name, np.inf), float(m))
    assert min(margin.values()) >= gen3_ik.limit_margin_rad - 1e-9  # inside the limits
    assert min(margin, key=margin.get) == closest, margin
    assert margin[closest] == pytest.approx(least_margin_rad, abs=0.04), margin


def test_one_step_tracking_follows_a_yawed_pass(gen3, gen3_ik):
    """At 1 kHz the tool follows the line at 30 mm/s with the plate held at 35 deg of yaw, the
    angle swinging 10-60 deg as in the unyawed test above, within the same bounds."""
    path = [ToolPose(p.x_m, p.y_m, p.z_m, p.theta_rad, math.radians(35)) for p in _task_path(301)]
    q = gen3_ik.solve(path[0]).q
    worst_m, worst_rad = 0.0, 0.0
    for a, b in zip(path[:-1], path[1:]):
        for k in range(1, 68):  # 2 mm apart: 67 ms between poses at 30 mm/s
            q = pin.integrate(gen3.model, q, gen3_ik.velocity_towards(q, a.toward(b, k / 67), DT) * DT)
        err = gen3_ik.pose_error(q, tool_pose_to_se3(b))
        worst_m = max(worst_m, np.linalg.norm(err[:3]))
        worst_rad = max(worst_rad, np.linalg.norm(err[3:]))
    assert worst_m < 2e-4 and worst_rad < 2e-3


#: The yawed pose where the shoulder, joint 2, stands at its limit (the IK's margin): the far end
#: of the line at 60 deg, plate turned 35 deg towards +y, 5 cm above the floor.
PINNED = ToolPose(0.65, 0.33, 0.05, math.radians(60), math.radians(35))


def test_a_joint_at_its_limit_leaks_the_posture_unless_the_step_is_solved_again(gen3):
    """Holding PINNED at 40 Hz: the clipped step lets the posture pull leak into the task (the
    tool settles centimetres off); with ``resolve_at_limits`` the other joints take over."""
    dt = 0.025
    errors = {}
    for resolve in (False, True):
        ik = DlsIk(gen3, resolve_at_limits=resolve)
        q = ik.solve(PINNED).q
        assert gen3.angles(q)[1] == pytest.approx(gen3.limits.upper_rad[1] - ik.limit_margin_rad, abs=1e-6)
        for _ in range(800):  # 20 s
            q = pin.integrate(gen3.model, q, ik.velocity_towards(q, PINNED, dt) * dt)
        a = gen3.angles(q)[gen3.limits.bounded]
        assert np.all(np.abs(a) <= gen3.limits.upper_rad[gen3.limits.bounded] - ik.limit_margin_rad + 1e-9)
        errors[resolve] = np.linalg.norm(ik.pose_error(q, tool_pose_to_se3(PINNED))[:3])
    assert errors[False] > 0.01 and errors[True] < 5e-4, errors


def test_solving_again_changes_no_step_where_no_limit_binds(gen3):
    plain, resolving = DlsIk(gen3), DlsIk(gen3, resolve_at_limits=True)
    q = plain.solve(ToolPose(0.3, 0.33, 0.12, math.radians(30), math.radians(20))).q
    for target in _task_path(20):
        for dt in (0.001, 0.025):
            assert np.array_equal(plain.velocity_towards(q, target, dt), resolving.velocity_towards(q, target, dt))
