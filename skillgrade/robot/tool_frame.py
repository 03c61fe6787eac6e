"""The grading tool's pose as a rigid transform (paper Fig. 4; convention of ``world_model.tool``).

The tool-control frame ``T`` sits at ``p_control``, the centre of the plate's trailing lower edge,
with its axes in the box frame, for the grading angle ``theta`` and the yaw ``psi`` about the
vertical (issue 15, side-casting)

- ``x_T = (cos theta cos psi, cos theta sin psi, sin theta)``: along the plate, rising forward in
  its own vertical plane, whose horizontal direction is ``(cos psi, sin psi, 0)`` (travel +x at
  ``psi = 0``);
- ``y_T = (-sin psi, cos psi, 0)``: along the trailing edge, horizontal (no roll);
- ``z_T = (-sin theta cos psi, -sin theta sin psi, cos theta)``: normal of the plate's upper face,
  the one the robot holds.

So ``R_box_T = Rot_z(psi) @ Rot_y(-theta)``: the paper's plate ``Rot_y(-theta)`` turned about the
vertical through ``p_control``; at ``psi = 0`` it is exactly ``Rot_y(-theta)``, to the bit. Of the
six pose coordinates the grading task commands five (x, z, theta, the lateral y fixed per line and
psi held per pass); the roll about ``x_T`` is held at zero. :func:`se3_to_tool_pose` reads them
back as the yaw-pitch-roll (z-y-x) angles of ``R_box_T``, dropping the roll.

The flange frame ``F`` of the arm has its z axis pointing out of the arm, into the tool: it sits
``mount_offset_m`` above the centre of the upper face, looking down onto it, so ``z_F = -z_T``,
``x_F = x_T`` and ``p_F = p_control + (length/2) x_T + mount_offset z_T``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from skillgrade.world_model.tool import ToolGeometry, ToolPose


def tool_rotation(theta_rad: float, psi_rad: float = 0.0) -> np.ndarray:
    """Box-frame rotation ``R_box_T = Rot_z(psi) @ Rot_y(-theta)`` of the tool-control frame at
    grading angle ``theta_rad`` and yaw ``psi_rad`` (rad; module docstring)."""
    c, s = math.cos(theta_rad), math.sin(theta_rad)
    if psi_rad == 0.0:  # the paper's plate: Rot_y(-theta), the same matrix as before issue 15
        return np.array((c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)).reshape(3, 3)  # flat: faster
    cp, sp = math.cos(psi_rad), math.sin(psi_rad)
    return np.array((cp * c, -sp, -cp * s, sp * c, cp, -sp * s, s, 0.0, c)).reshape(3, 3)


def tool_pose_to_se3(pose: ToolPose) -> pin.SE3:
    """The box-frame placement of the tool-control frame for ``pose`` (its yaw included)."""
    return pin.SE3(
        tool_rotation(pose.theta_rad, pose.psi_rad), np.array((pose.x_m, pose.y_m, pose.z_m))
    )


class ToolPlacement:
    """One reused placement of the tool-control frame, refilled from a pose: what
    :func:`tool_pose_to_se3` returns, without building three objects every control cycle (the IK's
    target, issue 12). :meth:`of` returns the same object each time, valid until the next call."""

    def __init__(self) -> None:
        self._placement = pin.SE3.Identity()
        self._rotation = np.eye(3)
        self._translation = np.zeros(3)
        self._yawed = False  # whether the rotation's entries off Rot_y hold a yaw

    def of(self, pose: ToolPose) -> pin.SE3:
        """The placement for ``pose``, as :func:`tool_pose_to_se3` gives it (to the bit)."""
        c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
        r, t = self._rotation, self._translation
        psi = pose.psi_rad
        if psi == 0.0:
            if self._yawed:  # back to Rot_y: its constant entries again
                r[0, 1], r[1, 0], r[1, 1], r[1, 2] = 0.0, 0.0, 1.0, 0.0
                self._yawed = False
            r[0, 0], r[0, 2], r[2, 0], r[2, 2] = c, -s, s, c  # the rest of Rot_y stays 0 and 1
        else:  # eight entries of Rot_z(psi) Rot_y(-theta); r[2, 1] stays 0
            cp, sp = math.cos(psi), math.sin(psi)
            r[0, 0], r[0, 1], r[0, 2] = cp * c, -sp, -cp * s
            r[1, 0], r[1, 1], r[1, 2] = sp * c, cp, -sp * s
            r[2, 0], r[2, 2] = s, c
            self._yawed = True
        t[0], t[1], t[2] = pose.x_m, pose.y_m, pose.z_m
        placement = self._placement
        placement.rotation = r
        placement.translation = t
        return placement


def se3_to_tool_pose(placement: pin.SE3) -> ToolPose:
    """The tool pose of a tool-control placement: the z-y-x (yaw-pitch-roll) angles of its rotation.

    The yaw is the heading of the plate's x axis, ``psi = atan2(R10, R00)``, and theta its rise
    above the horizontal, ``atan2(R20, hypot(R00, R10))``, in [-pi/2, pi/2]; both are exact
    whatever the roll about ``x_T``, which the grading task holds at zero and is dropped. At
    ``theta = +-pi/2`` (the plate vertical) the yaw is undefined (gimbal lock); grading angles stay
    below the paper's 60 deg cap. A plate tipped back past the vertical reads as yawed by pi.
    """
    m = placement.homogeneous  # one copy out of pinocchio, read by item: the cheapest way here
    r00, r10 = m.item(0, 0), m.item(1, 0)
    return ToolPose(
        m.item(0, 3), m.item(1, 3), m.item(2, 3),
        math.atan2(m.item(2, 0), math.hypot(r00, r10)), math.atan2(r10, r00),
    )


def flange_to_tool(tool: ToolGeometry) -> pin.SE3:
    """Placement of the tool-control frame in the flange frame (``F_M_T``), metres."""
    rotation = np.diag([1.0, -1.0, -1.0])  # x_T = x_F, z_T = -z_F
    return pin.SE3(rotation, np.array([-tool.length_m / 2, 0.0, tool.mount_offset_m]))


def tool_com_in_tool_frame(tool: ToolGeometry) -> np.ndarray:
    """Tool centre of mass in the tool-control frame (m): halfway between face centre and flange.

    The plate and its mount are modelled as one rigid body; this places the mass between the two.
    """
    return np.array([tool.length_m / 2, 0.0, tool.mount_offset_m / 2])
