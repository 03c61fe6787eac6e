"""Jerk-limited motion with Ruckig: the online tool smoother and full approach/retreat trajectories.

During a pass the adaptation rules produce, every control cycle, a progress speed (paper Table I),
a vertical velocity (insertion rule, eq. 3) and a grading angle (Algorithm 1); the pass plan holds
a yaw (issue 15, side-casting; ``ToolPose.psi_rad``). Fed raw to the arm these jump;
:class:`ToolMotionSmoother` runs one Ruckig step per cycle over (progress x, height z, angle theta,
yaw psi) with per-axis interfaces (velocity, velocity, position, position) and no synchronisation,
so each axis follows its own setpoint as fast as its own velocity, acceleration and jerk limits
allow. Its output is the tool target the IK tracks
(:meth:`skillgrade.robot.ik.DlsIk.velocity_towards`).

Approach and retreat are complete, time-synchronised Ruckig trajectories computed once:
:func:`plan_tool_trajectory` between two tool poses (x, z, theta and psi synchronised; tracked by
the IK) and :func:`plan_joint_trajectory` between two configurations, whose joint velocities
respect the arm's limits by construction.

Ruckig community-edition pitfalls handled here (DESIGN §5): the velocity interface ignores
``max_velocity`` (targets are clipped to it), ``min/max_position`` are ignored (positions are not
bounded by Ruckig), there are no intermediate waypoints, the state is fed back with
``pass_to_input`` and the period ``dt_s`` is constant. Angles are not wrapped: a yaw target is
reached the way its value says (keep yaws in (-pi, pi), a blade's within +-pi/2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from ruckig import (
    ControlInterface,
    InputParameter,
    OutputParameter,
    Result,
    Ruckig,
    Synchronization,
    Trajectory,
)

from skillgrade.robot.models import ArmModel
from skillgrade.world_model.tool import ToolPose

#: Degrees of freedom of the tool motion: x, z, theta, psi.
TOOL_DOF = 4


@dataclass(frozen=True)
class ToolMotionLimits:
    """Kinematic limits of the tool's (x, z, theta, psi) motion, in that order.

    Attributes:
        velocity: maximum speed per axis (m/s, m/s, rad/s, rad/s).
        acceleration: maximum acceleration per axis (m/s^2, m/s^2, rad/s^2, rad/s^2).
        jerk: maximum jerk per axis (m/s^3, m/s^3, rad/s^3, rad/s^3).

    Each takes four values, or three (x, z, theta; callers from before the yaw, issue 15), in which
    case the yaw psi gets theta's value; after construction each holds four.

    Defaults: 5 cm/s along x (above the paper's fastest progress, 30 mm/s, Table I), 5 cm/s in z,
    1 rad/s in theta and in psi; accelerations within the Gen3's 0.4 m/s^2 Cartesian limit
    (DESIGN §5).
    """

    velocity: tuple[float, ...] = (0.05, 0.05, 1.0, 1.0)
    acceleration: tuple[float, ...] = (0.25, 0.25, 4.0, 4.0)
    jerk: tuple[float, ...] = (2.5, 2.5, 40.0, 40.0)

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            values = tuple(getattr(self, name))
            if len(values) == 3:
                values += (values[2],)  # psi as theta
            if len(values) != TOOL_DOF or not all(v > 0 for v in values):
                raise ValueError(
                    f"{name} needs four positive values (x, z, theta, psi) or three (x, z, theta),"
                    f" got {getattr(self, name)}"
                )
            object.__setattr__(self, name, values)


@dataclass(frozen=True)
class ToolMotionState:
    """Smoothed tool state after one cycle.

    Attributes:
        pose: tool target (box frame; y held at the value given at reset).
        velocity: (vx m/s, vz m/s, dtheta rad/s, dpsi rad/s).
        acceleration: (ax m/s^2, az m/s^2, ddtheta rad/s^2, ddpsi rad/s^2).
    """

    pose: ToolPose
    velocity: np.ndarray
    acceleration: np.ndarray


class ToolMotionSmoother:
    """Online Ruckig smoothing of (x, z, theta, psi), one :meth:`update` per control cycle.

    Args:
        start: tool pose to start from (at rest unless ``reset`` says otherwise); its yaw is the
            one held while :meth:`update` is given none.
        dt_s: control period (s), constant.
        limits: kinematic limits of the tool motion.
    """

    def __init__(
        self, start: ToolPose, dt_s: float, limits: ToolMotionLimits | None = None
    ) -> None:
        self.dt_s = dt_s
        self.limits = limits or ToolMotionLimits()
        self._otg = Ruckig(TOOL_DOF, dt_s)
        self._inp = InputParameter(TOOL_DOF)
        self._out = OutputParameter(TOOL_DOF)
        self._vmax_x, self._vmax_z = self.limits.velocity[0], self.limits.velocity[1]
        inp = self._inp
        inp.max_velocity = list(self.limits.velocity)
        inp.max_acceleration = list(self.limits.acceleration)
        inp.max_jerk = list(self.limits.jerk)
        inp.per_dof_control_interface = [
            ControlInterface.Velocity, ControlInterface.Velocity,
            ControlInterface.Position, ControlInterface.Position,
        ]
        inp.synchronization = Synchronization.No
        self.reset(start)

    def reset(self, pose: ToolPose, velocity: Sequence[float] = (0.0, 0.0, 0.0, 0.0)) -> None:
        """Restart from ``pose`` moving at ``velocity`` (vx m/s, vz m/s, dtheta rad/s[, dpsi
        rad/s]; three values: dpsi 0), zero acceleration. ``pose.psi_rad`` becomes the held yaw."""
        v = [float(a) for a in velocity]
        if len(v) == 3:
            v.append(0.0)
        if len(v) != TOOL_DOF:
            raise ValueError(f"velocity needs three or four values, got {velocity}")
        self._y_m = pose.y_m
        self._psi_hold_rad = pose.psi_rad
        inp = self._inp
        inp.current_position = [pose.x_m, pose.z_m, pose.theta_rad, pose.psi_rad]
        inp.current_velocity = v
        inp.current_acceleration = [0.0] * TOOL_DOF
        # x and z: unused (velocity interface)
        self._target_position = [pose.x_m, pose.z_m, pose.theta_rad, pose.psi_rad]
        inp.target_position = self._target_position
        inp.target_velocity = [0.0] * TOOL_DOF
        inp.target_acceleration = [0.0] * TOOL_DOF
        self._state = ToolMotionState(pose, np.array(v), np.zeros(TOOL_DOF))

    @property
    def state(self) -> ToolMotionState:
        """The latest smoothed state."""
        return self._state

    def update(
        self,
        x_velocity_mps: float,
        z_velocity_mps: float,
        theta_rad: float,
        psi_rad: float | None = None,
    ) -> ToolMotionState:
        """One cycle towards progress speed ``x_velocity_mps`` (m/s), vertical speed
        ``z_velocity_mps`` (m/s), angle ``theta_rad`` (rad) and yaw ``psi_rad`` (rad; None: the
        yaw of the pose given at construction or :meth:`reset`); the state one period later."""
        vx, vz = self._vmax_x, self._vmax_z
        inp = self._inp
        inp.target_velocity = [
            min(max(x_velocity_mps, -vx), vx), min(max(z_velocity_mps, -vz), vz), 0.0, 0.0
        ]
        target = self._target_position
        target[2] = theta_rad
        target[3] = self._psi_hold_rad if psi_rad is None else psi_rad
        inp.target_position = target
        result = self._otg.update(inp, self._out)
        if result not in (Result.Working, Result.Finished):
            raise RuntimeError(f"Ruckig failed: {result}")
        out = self._out
        out.pass_to_input(inp)
        p = out.new_position
        # one array, two rows: from one list, the cheapest way (a cycle's largest cost after Ruckig)
        rates = np.array(out.new_velocity + out.new_acceleration).reshape(2, TOOL_DOF)
        pose = ToolPose(p[0], self._y_m, p[1], p[2], p[3])
        self._state = ToolMotionState(pose, rates[0], rates[1])
        return self._state


class ToolTrajectory:
    """A complete jerk-limited tool motion between two poses: x, z, theta and psi time-synchronised,
    y interpolated linearly in time."""

    def __init__(
        self, start: ToolPose, goal: ToolPose, limits: ToolMotionLimits | None = None
    ) -> None:
        limits = limits or ToolMotionLimits()
        inp = InputParameter(TOOL_DOF)
        inp.current_position = [start.x_m, start.z_m, start.theta_rad, start.psi_rad]
        inp.target_position = [goal.x_m, goal.z_m, goal.theta_rad, goal.psi_rad]
        inp.max_velocity = list(limits.velocity)
        inp.max_acceleration = list(limits.acceleration)
        inp.max_jerk = list(limits.jerk)
        self._traj = _calculate(inp)
        self._y0, self._y1 = start.y_m, goal.y_m

    @property
    def duration_s(self) -> float:
        """Total duration (s)."""
        return float(self._traj.duration)

    def at(self, t_s: float) -> tuple[ToolPose, np.ndarray]:
        """Tool pose and (vx m/s, vz m/s, dtheta rad/s, dpsi rad/s) at time ``t_s`` (s) from the
        start."""
        t = min(max(t_s, 0.0), self.duration_s)
        p, v, _ = self._traj.at_time(t)
        s = t / self.duration_s if self.duration_s > 0 else 1.0
        return ToolPose(p[0], self._y0 + s * (self._y1 - self._y0), p[1], p[2], p[3]), np.array(v)


def plan_tool_trajectory(
    start: ToolPose, goal: ToolPose, limits: ToolMotionLimits | None = None
) -> ToolTrajectory:
    """Approach or retreat between two tool poses (their yaws included) as one Ruckig trajectory."""
    return ToolTrajectory(start, goal, limits)


class JointTrajectory:
    """A complete jerk-limited joint motion, continuous joints taking the short way round.

    Args:
        arm: the arm (its velocity limits bound the motion).
        q_start, q_goal: configuration vectors.
        velocity_fraction: fraction of each joint's velocity limit used (0, 1].
        acceleration_rad_s2, jerk_rad_s3: per-joint acceleration and jerk limits (rad/s^2, rad/s^3).
    """

    def __init__(
        self,
        arm: ArmModel,
        q_start: np.ndarray,
        q_goal: np.ndarray,
        velocity_fraction: float = 0.5,
        acceleration_rad_s2: float = 2.0,
        jerk_rad_s3: float = 20.0,
    ) -> None:
        if not 0 < velocity_fraction <= 1:
            raise ValueError("velocity_fraction must be in (0, 1]")
        self.arm = arm
        self.q_start = np.asarray(q_start, float).copy()
        delta = pin.difference(arm.model, self.q_start, q_goal)
        nv = arm.nv
        inp = InputParameter(nv)
        inp.current_position = [0.0] * nv
        inp.target_position = delta.tolist()
        inp.max_velocity = (velocity_fraction * arm.limits.velocity_rad_s).tolist()
        inp.max_acceleration = [acceleration_rad_s2] * nv
        inp.max_jerk = [jerk_rad_s3] * nv
        self._traj = _calculate(inp)

    @property
    def duration_s(self) -> float:
        """Total duration (s)."""
        return float(self._traj.duration)

    def at(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Configuration and joint velocities (rad/s) at time ``t_s`` (s) from the start."""
        t = min(max(t_s, 0.0), self.duration_s)
        p, v, _ = self._traj.at_time(t)
        return pin.integrate(self.arm.model, self.q_start, np.array(p)), np.array(v)


def plan_joint_trajectory(
    arm: ArmModel, q_start: np.ndarray, q_goal: np.ndarray, velocity_fraction: float = 0.5
) -> JointTrajectory:
    """Approach or retreat in joint space as one Ruckig trajectory within the joint limits."""
    return JointTrajectory(arm, q_start, q_goal, velocity_fraction)


def _calculate(inp: InputParameter) -> Trajectory:
    trajectory = Trajectory(inp.degrees_of_freedom)
    result = Ruckig(inp.degrees_of_freedom).calculate(inp, trajectory)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"Ruckig could not plan the trajectory: {result}")
    return trajectory
