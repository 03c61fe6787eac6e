"""Sensors into the blackboard, once per control cycle (DESIGN §2: sensors -> blackboard).

Reads the arm's joint state and its estimated tool wrench (the real arm estimates it from joint
torques; the grading rules act on this estimate, never on a simulator's true force), computes the
measured tool pose by forward kinematics, and appends the sample to the pass's force log.

A torque-based estimate drifts (DESIGN §4: users of the real arm report 10-20 N), so before each
pass :class:`TareForce` averages it with the tool at rest in free air, as an integrator zeroes a
force sensor; :class:`ReadSensors` subtracts that offset from every reading.
"""

from __future__ import annotations

import numpy as np
import py_trees

from skillgrade.behaviours import keys
from skillgrade.clock import Clock
from skillgrade.robot.interface import RobotInterface
from skillgrade.robot.models import ArmModel
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess


class ReadSensors(py_trees.behaviour.Behaviour):
    """Writes ``TOOL_STATE`` and ``FORCE`` (the estimate minus ``FORCE_OFFSET``, if tared) and
    logs the sample in ``FORCE_LOG``. Always SUCCESS."""

    def __init__(self, robot: RobotInterface, arm: ArmModel, log_force: bool = True, name: str = "read sensors") -> None:
        super().__init__(name)
        self.robot = robot
        self.arm = arm
        self.log_force = log_force
        self.board = BoardAccess(name, read=(wm.FORCE_LOG, keys.FORCE_OFFSET), write=(keys.TOOL_STATE, keys.FORCE))

    def update(self) -> py_trees.common.Status:
        joints = self.robot.read_joint_state()
        pose = self.arm.tool_pose(joints.q)
        fx, fy, fz = self.robot.read_wrench().force_n.tolist()
        offset = self.board.get_or(keys.FORCE_OFFSET, None)
        if offset is not None:
            fx, fy, fz = fx - offset.fx_n, fy - offset.fy_n, fz - offset.fz_n
        force = keys.ForceReading(fx, fy, fz)
        self.board.set(keys.TOOL_STATE, keys.ToolState(joints.time_s, pose, joints.q))
        self.board.set(keys.FORCE, force)
        if self.log_force:
            self.board.get(wm.FORCE_LOG).append(joints.time_s, pose.x_m, pose.z_m, pose.theta_rad, force.magnitude_n)
        return py_trees.common.Status.SUCCESS


class TareForce(py_trees.behaviour.Behaviour):
    """Holds the arm still for ``duration_s`` (s) in free air and writes the mean estimated force
    as ``FORCE_OFFSET``. RUNNING while it averages (one reading per tick), then SUCCESS."""

    def __init__(self, robot: RobotInterface, clock: Clock, duration_s: float = 0.5, name: str = "tare force") -> None:
        super().__init__(name)
        self.robot = robot
        self.clock = clock
        self.duration_s = duration_s
        self.board = BoardAccess(name, write=(keys.FORCE_OFFSET,))
        self._samples: list[np.ndarray] = []
        self._start_s = 0.0

    def initialise(self) -> None:
        self._samples = []
        self._start_s = self.clock.now_s()

    def update(self) -> py_trees.common.Status:
        self._samples.append(np.asarray(self.robot.read_wrench().force_n, dtype=float))
        if self.clock.now_s() - self._start_s < self.duration_s:
            self.robot.stop()
            return py_trees.common.Status.RUNNING
        fx, fy, fz = (float(v) for v in np.mean(self._samples, axis=0))
        self.board.set(keys.FORCE_OFFSET, keys.ForceReading(fx, fy, fz))
        self.feedback_message = f"offset ({fx:.1f}, {fy:.1f}, {fz:.1f}) N from {len(self._samples)} readings"
        return py_trees.common.Status.SUCCESS
