"""The grading tool's pose as a rigid transform (paper Fig. 4; convention of ``world_model.tool``).

The tool-control frame ``T`` sits at ``p_control``, the centre of the plate's trailing lower edge,
with its axes in the box frame

- ``x_T = (cos theta, 0, sin theta)``: along the plate, rising forward (travel direction +x);
- ``y_T = (0, 1, 0)``: along the trailing edge, parallel to the box y axis (no roll, no yaw);
- ``z_T = (-sin theta, 0, cos theta)``: normal of the plate's upper face, the one the robot holds.

So ``R_box_T = Rot_y(-theta)``. Of the six pose coordinates the grading task commands four
(x, z, theta and the fixed lateral y); the other two rotations are held at zero.

The flange frame ``F`` of the arm has its z axis pointing out of the arm, into the tool: it sits
``mount_offset_m`` above the centre of the upper face, looking down onto it, so ``z_F = -z_T``,
``x_F = x_T`` and ``p_F = p_control + (length/2) x_T + mount_offset z_T``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from skillgrade.world_model.tool import ToolGeometry, ToolPose


def tool_rotation(theta_rad: float) -> np.ndarray:
    """Box-frame rotation ``R_box_T`` of the tool-control frame at grading angle ``theta_rad``."""
    c, s = math.cos(theta_rad), math.sin(theta_rad)
    return np.array((c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)).reshape(3, 3)  # flat: faster to build


def tool_pose_to_se3(pose: ToolPose) -> pin.SE3:
    """The box-frame placement of the tool-control frame for ``pose``."""
    return pin.SE3(tool_rotation(pose.theta_rad), np.array((pose.x_m, pose.y_m, pose.z_m)))


class ToolPlacement:
    """One reused placement of the tool-control frame, refilled from a pose: what
    :func:`tool_pose_to_se3` returns, without building three objects every control cycle (the IK's
    target, issue 12). :meth:`of` returns the same object each time, valid until the next call."""

    def __init__(self) -> None:
        self._placement = pin.SE3.Identity()
        self._rotation = np.eye(3)
        self._translation = np.zeros(3)

    def of(self, pose: ToolPose) -> pin.SE3:
        """The placement for ``pose``, as :func:`tool_pose_to_se3` gives it."""
        c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
        r, t = self._rotation, self._translation
        r[0, 0], r[0, 2], r[2, 0], r[2, 2] = c, -s, s, c  # the rest of Rot_y stays 0 and 1
        t[0], t[1], t[2] = pose.x_m, pose.y_m, pose.z_m
        placement = self._placement
        placement.rotation = r
        placement.translation = t
        return placement


def se3_to_tool_pose(placement: pin.SE3) -> ToolPose:
    """The tool pose of a tool-control placement; theta is read from the x axis' rise (rad).

    Roll and yaw deviations, which the grading task holds at zero, are dropped.
    """
    m = placement.homogeneous  # one copy out of pinocchio, read by item: the cheapest way here
    return ToolPose(m.item(0, 3), m.item(1, 3), m.item(2, 3), math.atan2(m.item(2, 0), m.item(0, 0)))


def flange_to_tool(tool: ToolGeometry) -> pin.SE3:
    """Placement of the tool-control frame in the flange frame (``F_M_T``), metres."""
    rotation = np.diag([1.0, -1.0, -1.0])  # x_T = x_F, z_T = -z_F
    return pin.SE3(rotation, np.array([-tool.length_m / 2, 0.0, tool.mount_offset_m]))


def tool_com_in_tool_frame(tool: ToolGeometry) -> np.ndarray:
    """Tool centre of mass in the tool-control frame (m): halfway between face centre and flange.

    The plate and its mount are modelled as one rigid body; this places the mass between the two.
    """
    return np.array([tool.length_m / 2, 0.0, tool.mount_offset_m / 2])
