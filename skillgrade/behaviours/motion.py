"""Motion: the rules' outputs through Ruckig and IK to the arm (paper Sec. IV-A; DESIGN §2).

Each control cycle, :class:`TrackRules` feeds the speed rule's progress speed, the insertion rule's
vertical speed, the angle rule's target angle and the pass plan's yaw (``PassPlan.yaw_rad``, held
through the pass; side-casting, issue 15) to the online Ruckig smoother, which keeps the tool's
(x, z, theta, psi) motion within its velocity, acceleration and jerk limits; one damped-least-
squares IK step turns the smoothed target into joint velocities within the joint limits, sent
through the robot interface. :class:`FollowTrajectory` plays a complete Ruckig trajectory
(approach, retreat; x, z, theta and psi synchronised) the same way.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import py_trees

from skillgrade.behaviours import keys
from skillgrade.behaviours.sensing import ReadSensors
from skillgrade.clock import Clock
from skillgrade.robot.ik import DlsIk
from skillgrade.robot.interface import RobotInterface
from skillgrade.robot.models import ArmModel
from skillgrade.robot.smoothing import ToolMotionLimits, ToolMotionSmoother, plan_tool_trajectory
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.tool import ToolPose

Status = py_trees.common.Status


class TrackRules(py_trees.behaviour.Behaviour):
    """Smooths the rules' outputs and commands one cycle of joint velocities. Always SUCCESS.

    Reads ``PASS_PLAN``, ``TOOL_STATE``, ``PROGRESS_SPEED``, ``INSERTION`` and ``ANGLE``. The
    smoother restarts from the measured pose, at rest, when a new pass plan appears, and turns the
    plate to the plan's yaw ``yaw_rad`` (rad) within its psi limits, then holds it. The approach
    should already bring the plate to that yaw: a turn left to this behaviour happens in the
    material.
    """

    def __init__(
        self, robot: RobotInterface, ik: DlsIk, dt_s: float, limits: ToolMotionLimits, name: str = "track rules"
    ) -> None:
        super().__init__(name)
        self.robot = robot
        self.ik = ik
        self.dt_s = dt_s
        self.limits = limits
        self.smoother: ToolMotionSmoother | None = None
        self._plan: keys.PassPlan | None = None
        self.board = BoardAccess(
            name, read=(keys.PASS_PLAN, keys.TOOL_STATE, keys.PROGRESS_SPEED, keys.INSERTION, keys.ANGLE)
        )

    def update(self) -> Status:
        state = self.board.get(keys.TOOL_STATE)
        plan = self.board.get(keys.PASS_PLAN)
        if plan is not self._plan:
            self._plan = plan
            self.smoother = ToolMotionSmoother(state.pose, self.dt_s, self.limits)
        target = self.smoother.update(
            self.board.get(keys.PROGRESS_SPEED),
            self.board.get(keys.INSERTION).v_z_m_s,
            self.board.get(keys.ANGLE).theta_rad,
            plan.yaw_rad,
        )
        # A yawed plate drives the arm to a joint limit in the material (the Gen3's shoulder at
        # steep angles): there the other joints take over the task (DlsIk, resolve_at_limits), or
        # the tool would sit centimetres off its target. A square pass tracks as it always did.
        resolve = plan.yaw_rad != 0.0
        self.robot.send_joint_velocity(self.ik.velocity_towards(state.q, target.pose, self.dt_s, resolve or None))
        return Status.SUCCESS


class FollowTrajectory(py_trees.behaviour.Behaviour):
    """Moves the tool along one complete Ruckig trajectory to a goal chosen when it starts.

    ``goal`` is called in :meth:`initialise` (when the behaviour starts) with the measured pose and
    returns the goal pose (its yaw ``psi_rad`` included). RUNNING while the trajectory plays (one
    command per tick) and while the tool settles on the goal (within ``SETTLE_M`` of its position
    and ``SETTLE_RAD`` of its angle and of its yaw, for at most ``SETTLE_S``);
    then SUCCESS without a command, so that the next behaviour commands this cycle (the
    trajectory ends at rest). Reads ``TOOL_STATE``.
    """

    SETTLE_M = 1e-3
    SETTLE_RAD = 0.01
    SETTLE_S = 2.0

    def __init__(
        self,
        robot: RobotInterface,
        ik: DlsIk,
        clock: Clock,
        dt_s: float,
        limits: ToolMotionLimits,
        goal: Callable[[ToolPose], ToolPose],
        name: str,
    ) -> None:
        super().__init__(name)
        self.robot = robot
        self.ik = ik
        self.clock = clock
        self.dt_s = dt_s
        self.limits = limits
        self.goal = goal
        self.board = BoardAccess(name, read=(keys.TOOL_STATE,))
        self._trajectory = None
        self._start_s = 0.0

    def initialise(self) -> None:
        start = self.board.get(keys.TOOL_STATE).pose
        self._goal = self.goal(start)
        self._trajectory = plan_tool_trajectory(start, self._goal, self.limits)
        self._start_s = self.clock.now_s()

    def update(self) -> Status:
        elapsed = self.clock.now_s() - self._start_s
        state = self.board.get(keys.TOOL_STATE)
        if elapsed >= self._trajectory.duration_s and (
            self._settled(state.pose) or elapsed >= self._trajectory.duration_s + self.SETTLE_S
        ):
            return Status.SUCCESS
        target, _ = self._trajectory.at(elapsed + self.dt_s)
        self.robot.send_joint_velocity(self.ik.velocity_towards(state.q, target, self.dt_s))
        return Status.RUNNING

    def _settled(self, pose: ToolPose) -> bool:
        goal = self._goal
        distance = math.dist((pose.x_m, pose.y_m, pose.z_m), (goal.x_m, goal.y_m, goal.z_m))
        return (
            distance <= self.SETTLE_M
            and abs(pose.theta_rad - goal.theta_rad) <= self.SETTLE_RAD
            # the yaw's difference the short way round: psi is read in (-pi, pi]
            and abs(math.remainder(pose.psi_rad - goal.psi_rad, math.tau)) <= self.SETTLE_RAD
        )


def move_to(
    name: str,
    robot: RobotInterface,
    arm: ArmModel,
    ik: DlsIk,
    clock: Clock,
    dt_s: float,
    limits: ToolMotionLimits,
    goal: Callable[[ToolPose], ToolPose],
) -> py_trees.behaviour.Behaviour:
    """A subtree that reads the sensors and follows one trajectory to ``goal``, every tick until
    the tool has arrived."""
    return py_trees.composites.Sequence(name, memory=False, children=[
        ReadSensors(robot, arm, log_force=False, name=f"{name}: sensors"),
        FollowTrajectory(robot, ik, clock, dt_s, limits, goal, name=f"{name}: move"),
    ])
