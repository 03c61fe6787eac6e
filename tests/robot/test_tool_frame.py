import math

import numpy as np
import pinocchio as pin
import pytest

from skillgrade.robot.tool_frame import (
    flange_to_tool,
    se3_to_tool_pose,
    tool_pose_to_se3,
    tool_rotation,
)
from skillgrade.world_model.tool import ToolGeometry, ToolPose


@pytest.mark.parametrize("theta_deg", [0.0, 10.0, 45.0, 60.0, 90.0])
def test_axes_follow_the_tool_convention(theta_deg):
    th = math.radians(theta_deg)
    r = tool_rotation(th)
    np.testing.assert_allclose(r[:, 0], [math.cos(th), 0, math.sin(th)], atol=1e-15)
    np.testing.assert_allclose(r[:, 1], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(r[:, 2], [-math.sin(th), 0, math.cos(th)], atol=1e-15)
    assert np.linalg.det(r) == pytest.approx(1.0)


def test_pose_round_trip():
    pose = ToolPose(0.3, 0.33, 0.12, math.radians(37))
    back = se3_to_tool_pose(tool_pose_to_se3(pose))
    assert (back.x_m, back.y_m, back.z_m, back.theta_rad) == pytest.approx(
        (pose.x_m, pose.y_m, pose.z_m, pose.theta_rad), abs=1e-12
    )


def test_flange_sits_above_the_face_centre_looking_down_onto_it():
    tool = ToolGeometry()
    pose = ToolPose(0.4, 0.33, 0.1, math.radians(30))
    m_tool = tool_pose_to_se3(pose)
    m_flange = m_tool * flange_to_tool(tool).inverse()
    x_t, z_t = m_tool.rotation[:, 0], m_tool.rotation[:, 2]
    face_centre = m_tool.translation + tool.length_m / 2 * x_t
    flange_expected = face_centre + tool.mount_offset_m * z_t
    np.testing.assert_allclose(m_flange.translation, flange_expected, atol=1e-15)
    np.testing.assert_allclose(m_flange.rotation[:, 2], -z_t, atol=1e-15)
    leading = face_centre + tool.length_m / 2 * x_t
    np.testing.assert_allclose(pose.leading_edge(tool), leading[[0, 2]])
    assert isinstance(m_flange, pin.SE3)


def test_the_reused_placement_equals_a_new_one_to_the_bit():
    from skillgrade.robot.tool_frame import ToolPlacement

    reused = ToolPlacement()
    rng = np.random.default_rng(8)
    for _ in range(100):
        pose = ToolPose(*rng.uniform(-1, 1, 3), float(rng.uniform(-math.pi, math.pi)))
        assert np.array_equal(reused.of(pose).homogeneous, tool_pose_to_se3(pose).homogeneous)


def _rot_z(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@pytest.mark.parametrize("theta_deg", [0.0, 10.0, 45.0, 60.0, 80.0])
@pytest.mark.parametrize("psi_deg", [-60.0, -35.0, 20.0, 45.0, 60.0])
def test_a_yaw_turns_the_axes_about_the_vertical(theta_deg, psi_deg):
    """R_box_T = Rot_z(psi) Rot_y(-theta): x_T = (cos th cos psi, cos th sin psi, sin th), the edge
    y_T = (-sin psi, cos psi, 0) and z_T = (-sin th cos psi, -sin th sin psi, cos th)."""
    th, psi = math.radians(theta_deg), math.radians(psi_deg)
    r = tool_rotation(th, psi)
    np.testing.assert_allclose(r, _rot_z(psi) @ _rot_y(-th), atol=1e-15)
    ct, st, cp, sp = math.cos(th), math.sin(th), math.cos(psi), math.sin(psi)
    np.testing.assert_allclose(r[:, 0], [ct * cp, ct * sp, st], atol=1e-15)
    np.testing.assert_allclose(r[:, 1], [-sp, cp, 0.0], atol=1e-15)
    np.testing.assert_allclose(r[:, 2], [-st * cp, -st * sp, ct], atol=1e-15)
    assert np.linalg.det(r) == pytest.approx(1.0)


def test_at_zero_yaw_the_rotation_is_the_paper_plates_to_the_bit():
    """psi = 0 gives exactly the Rot_y(-theta) built before the yaw (issue 15), zero signs too."""
    for theta in np.linspace(-math.pi, math.pi, 181):
        c, s = math.cos(theta), math.sin(theta)
        before = np.array((c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)).reshape(3, 3)
        for r in (tool_rotation(theta), tool_rotation(theta, 0.0)):
            assert np.array_equal(r, before) and np.array_equal(np.signbit(r), np.signbit(before))
        pose = ToolPose(0.3, 0.33, 0.1, float(theta))
        assert np.array_equal(tool_pose_to_se3(pose).rotation, before)


def test_yawed_pose_round_trip():
    rng = np.random.default_rng(15)
    for _ in range(500):
        pose = ToolPose(
            *rng.uniform(-1, 1, 3), math.radians(rng.uniform(0, 80)), math.radians(rng.uniform(-60, 60))
        )
        back = se3_to_tool_pose(tool_pose_to_se3(pose))
        assert (back.x_m, back.y_m, back.z_m, back.theta_rad, back.psi_rad) == pytest.approx(
            (pose.x_m, pose.y_m, pose.z_m, pose.theta_rad, pose.psi_rad), abs=1e-12
        )


def test_the_read_back_drops_the_roll_and_keeps_yaw_and_angle():
    """A roll about the plate's own x axis leaves x_T, and so theta and psi, unchanged."""
    pose = ToolPose(0.4, 0.33, 0.1, math.radians(40), math.radians(-25))
    rolled = tool_pose_to_se3(pose) * pin.SE3(pin.utils.rotate("x", 0.05), np.zeros(3))
    back = se3_to_tool_pose(rolled)
    assert (back.theta_rad, back.psi_rad) == pytest.approx((pose.theta_rad, pose.psi_rad), abs=1e-12)


def test_the_yawed_plate_rises_in_its_own_vertical_plane():
    """Points along the yawed plate (x_T) stay in the vertical plane through p_control along
    (cos psi, sin psi, 0); the trailing edge's +y end trails behind (-x) for a positive yaw."""
    tool = ToolGeometry()
    pose = ToolPose(0.4, 0.33, 0.1, math.radians(30), math.radians(35))
    m = tool_pose_to_se3(pose)
    heading = np.array([math.cos(pose.psi_rad), math.sin(pose.psi_rad), 0.0])
    front = m.act(np.array([tool.length_m, 0.0, 0.0])) - m.translation
    edge_end = m.act(np.array([0.0, tool.width_m / 2, 0.0])) - m.translation
    assert np.cross(heading, front)[2] == pytest.approx(0.0, abs=1e-15)  # no sideways part
    assert front[:2] @ heading[:2] == pytest.approx(tool.length_m * math.cos(pose.theta_rad))
    assert edge_end[0] < 0 and edge_end[1] > 0 and edge_end[2] == 0.0


def test_the_reused_placement_equals_a_new_one_to_the_bit_with_and_without_yaw():
    from skillgrade.robot.tool_frame import ToolPlacement

    reused = ToolPlacement()
    rng = np.random.default_rng(9)
    for k in range(300):  # yawed and square poses in turn: the reused matrix switches back
        psi = 0.0 if k % 3 == 0 else float(rng.uniform(-math.pi, math.pi))
        pose = ToolPose(*rng.uniform(-1, 1, 3), float(rng.uniform(-math.pi, math.pi)), psi)
        assert np.array_equal(reused.of(pose).homogeneous, tool_pose_to_se3(pose).homogeneous)
