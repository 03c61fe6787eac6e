"""The arm: models, IK, force estimation, Ruckig smoothing, the RobotInterface. Knows nothing of trees."""

from skillgrade.robot.angle_bounds import (
    THETA_CAP_RAD,
    ThetaMaxResult,
    ThetaMaxTable,
    theta_max,
    theta_min,
)
from skillgrade.robot.force_estimation import (
    EstimatedWrench,
    TorqueSensorModel,
    TorqueSensorSpec,
    WrenchEstimator,
)
from skillgrade.robot.ik import DlsIk, IkResult
from skillgrade.robot.interface import ContactModel, JointState, RobotInterface, no_contact
from skillgrade.robot.link_clearance import LinkClearance
from skillgrade.robot.models import (
    ARM_NAMES,
    TOOL_FRAME,
    ArmModel,
    JointLimits,
    LinkCapsule,
    load_arm,
)
from skillgrade.robot.placement import (
    DEFAULT_BASE_RPY_RAD,
    DEFAULT_BASE_XYZ_M,
    GRADING_LINE_Y_M,
    GRADING_X_RANGE_M,
)
from skillgrade.robot.reachability import PoseShortfall, ReachabilityReport, check_reachable, poses_along_x
from skillgrade.robot.simulated_arm import SimulatedArm, TorqueLimitEvent
from skillgrade.robot.smoothing import (
    JointTrajectory,
    ToolMotionLimits,
    ToolMotionSmoother,
    ToolMotionState,
    ToolTrajectory,
    plan_joint_trajectory,
    plan_tool_trajectory,
)

__all__ = [
    "ARM_NAMES", "DEFAULT_BASE_RPY_RAD", "DEFAULT_BASE_XYZ_M", "GRADING_LINE_Y_M",
    "GRADING_X_RANGE_M", "THETA_CAP_RAD", "TOOL_FRAME", "ArmModel", "ContactModel", "DlsIk",
    "EstimatedWrench", "IkResult", "JointLimits", "JointState", "JointTrajectory", "LinkCapsule",
    "LinkClearance", "PoseShortfall", "ReachabilityReport", "RobotInterface", "SimulatedArm", "ThetaMaxResult",
    "ThetaMaxTable", "ToolMotionLimits", "ToolMotionSmoother", "ToolMotionState", "ToolTrajectory",
    "TorqueLimitEvent", "TorqueSensorModel", "TorqueSensorSpec", "WrenchEstimator",
    "check_reachable", "load_arm", "no_contact", "plan_joint_trajectory", "plan_tool_trajectory",
    "poses_along_x", "theta_max", "theta_min",
]
