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
