"""Jerk-limited motion with Ruckig: the online tool smoother and full approach/retreat trajectories.

During a pass the adaptation rules produce, every control cycle, a progress speed (paper Table I),
a vertical velocity (insertion rule, eq. 3) and a grading angle (Algorithm 1). Fed raw to the arm
these jump; :class:`ToolMotionSmoother` runs one Ruckig step per cycle over (progress x, height z,
angle theta) with per-axis interfaces (velocity, velocity, position) and no synchronisation, so
each axis follows its own setpoint as fast as the declared velocity, acceleration and jerk limits
allow. Its output is the tool target the IK tracks
(:meth:`skillgrade.robot.ik.DlsIk.velocity_towards`).

Approach and retreat are complete, time-synchronised Ruckig trajectories computed once:
:func:`plan_tool_trajectory` between two tool poses (tracked by the IK) and
:func:`plan_joint_trajectory` between two configurations, whose joint velocities respect the
arm's limits by construction.

Ruckig community-edition pitfalls handled here (DESIGN §5): the velocity interface ignores
``max_velocity`` (targets are clipped to it), ``min/max_position`` are ignored (positions are not
bounded by Ruckig), there are no intermediate waypoints, the state is fed back with
``pass_to_input`` and the period ``dt_s`` is constant.
"""

from __future__ import annotations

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


@dataclass(frozen=True)
class ToolMotionLimits:
    """Kinematic limits of the tool's (x, z, theta) motion, in that order.

    Attributes:
        velocity: maximum speed per axis (m/s, m/s, rad/s).
        acceleration: maximum acceleration per axis (m/s^2, m/s^2, rad/s^2).
        jerk: maximum jerk per axis (m/s^3, m/s^3, rad/s^3).

    Defaults: 5 cm/s along x (above the paper's fastest progress, 30 mm/s, Table I), 5 cm/s in z,
    1 rad/s in theta; accelerations within the Gen3's 0.4 m/s^2 Cartesian limit (DESIGN §5).
    """

    velocity: tuple[float, float, float] = (0.05, 0.05, 1.0)
    acceleration: tuple[float, float, float] = (0.25, 0.25, 4.0)
    jerk: tuple[float, float, float] = (2.5, 2.5, 40.0)

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            values = getattr(self, name)
            if len(values) != 3 or not all(v > 0 for v in values):
                raise ValueError(f"{name} needs three positive values, got {values}")


@dataclass(frozen=True)
class ToolMotionState:
    """Smoothed tool state after one cycle.

    Attributes:
        pose: tool target (box frame; y held at the value given at reset).
        velocity: (vx m/s, vz m/s, dtheta rad/s).
        acceleration: (ax m/s^2, az m/s^2, ddtheta rad/s^2).
    """

    pose: ToolPose
    velocity: np.ndarray
    acceleration: np.ndarray


class ToolMotionSmoother:
    """Online Ruckig smoothing of (x, z, theta), one :meth:`update` per control cycle.

    Args:
        start: tool pose to start from (at rest unless ``reset`` says otherwise).
        dt_s: control period (s), constant.
        limits: kinematic limits of the tool motion.
    """

    def __init__(
        self, start: ToolPose, dt_s: float, limits: ToolMotionLimits | None = None
    ) -> None:
        self.dt_s = dt_s
        self.limits = limits or ToolMotionLimits()
        self._otg = Ruckig(3, dt_s)
        self._inp = InputParameter(3)
        self._out = OutputParameter(3)
        self._vmax_x, self._vmax_z = self.limits.velocity[0], self.limits.velocity[1]
        inp = self._inp
        inp.max_velocity = list(self.limits.velocity)
        inp.max_acceleration = list(self.limits.acceleration)
        inp.max_jerk = list(self.limits.jerk)
        inp.per_dof_control_interface = [
            ControlInterface.Velocity, ControlInterface.Velocity, ControlInterface.Position
        ]
        inp.synchronization = Synchronization.No
        self.reset(start)

    def reset(self, pose: ToolPose, velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """Restart from ``pose`` moving at ``velocity`` (m/s, m/s, rad/s), zero acceleration."""
        self._y_m = pose.y_m
        inp = self._inp
        inp.current_position = [pose.x_m, pose.z_m, pose.theta_rad]
        inp.current_velocity = list(velocity)
        inp.current_acceleration = [0.0, 0.0, 0.0]
        self._target_position = [pose.x_m, pose.z_m, pose.theta_rad]  # x and z: unused (velocity)
        inp.target_position = self._target_position
        inp.target_velocity = [0.0, 0.0, 0.0]
        inp.target_acceleration = [0.0, 0.0, 0.0]
        self._state = ToolMotionState(pose, np.array(velocity, float), np.zeros(3))

    @property
    def state(self) -> ToolMotionState:
        """The latest smoothed state."""
        return self._state

    def update(
        self, x_velocity_mps: float, z_velocity_mps: float, theta_rad: float
    ) -> ToolMotionState:
        """One cycle towards progress speed ``x_velocity_mps`` (m/s), vertical speed
        ``z_velocity_mps`` (m/s) and angle ``theta_rad`` (rad); the state one period later."""
        vx, vz = self._vmax_x, self._vmax_z
        inp = self._inp
        inp.target_velocity = [
            min(max(x_velocity_mps, -vx), vx), min(max(z_velocity_mps, -vz), vz), 0.0
        ]
        self._target_position[2] = theta_rad
        inp.target_position = self._target_position
        result = self._otg.update(inp, self._out)
        if result not in (Result.Working, Result.Finished):
            raise RuntimeError(f"Ruckig failed: {result}")
        out = self._out
        out.pass_to_input(inp)
        p = out.new_position
        rates = np.array((out.new_velocity, out.new_acceleration))  # one array, two rows
        self._state = ToolMotionState(ToolPose(p[0], self._y_m, p[1], p[2]), rates[0], rates[1])
        return self._state


class ToolTrajectory:
    """A complete jerk-limited tool motion between two poses (y interpolated linearly in time)."""

    def __init__(
        self, start: ToolPose, goal: ToolPose, limits: ToolMotionLimits | None = None
    ) -> None:
        limits = limits or ToolMotionLimits()
        inp = InputParameter(3)
        inp.current_position = [start.x_m, start.z_m, start.theta_rad]
        inp.target_position = [goal.x_m, goal.z_m, goal.theta_rad]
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
        """Tool pose and (vx m/s, vz m/s, dtheta rad/s) at time ``t_s`` (s) from the start."""
        t = min(max(t_s, 0.0), self.duration_s)
        p, v, _ = self._traj.at_time(t)
        s = t / self.duration_s if self.duration_s > 0 else 1.0
        return ToolPose(p[0], self._y0 + s * (self._y1 - self._y0), p[1], p[2]), np.array(v)


def plan_tool_trajectory(
    start: ToolPose, goal: ToolPose, limits: ToolMotionLimits | None = None
) -> ToolTrajectory:
    """Approach or retreat between two tool poses as one Ruckig trajectory."""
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
