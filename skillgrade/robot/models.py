"""Arm models: the authored Gen3 or an example-robot-data arm, placed in the box frame (DESIGN §5).

:func:`load_arm` builds a pinocchio model whose world frame *is* the box frame (the base placement
is folded into the root joints), appends the grading tool (a frame at ``p_control`` plus its mass on
the flange body, see :mod:`skillgrade.robot.tool_frame`) and collects what the rest of the package
needs: joint limits per velocity coordinate (position, velocity, torque) and one collision capsule
per link. Capsules are built in code because coal rejects URDF ``<capsule>``: each link's capsule
runs from its joint origin to the next joint origin (the last one to the flange), with a radius
per arm; the tool mount (flange to plate) gets a thin capsule of its own. The plate itself carries
none: it touches the material by design.

Arms: ``gen3`` (default; ``skillgrade/robot/urdf/gen3.urdf``, authored from Kinova's published
kinematics, paper Sec. V), and from the installed example-robot-data wheel ``panda``
(``panda_collision.urdf``, fingers locked), ``ur5``, ``xarm7`` and ``kinova`` (the 6-DOF Jaco2).
Continuous joints make ``nq != nv``: configurations ``q`` are pinocchio configuration vectors;
:meth:`ArmModel.angles` and :meth:`ArmModel.q_from_angles` convert to and from joint angles (rad).
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from skillgrade.robot.tool_frame import flange_to_tool, se3_to_tool_pose, tool_com_in_tool_frame
from skillgrade.world_model.tool import ToolGeometry, ToolPose

TOOL_FRAME = "tool_control"
"""Name of the frame at ``p_control`` added to every loaded model."""

TOOL_MOUNT_RADIUS_M = 0.02
"""Radius of the tool mount's capsule, flange to plate face centre (m)."""

_DEFAULT_VELOCITY_RAD_S = 1.0  # for URDFs that leave a limit at 0 or infinity
_DEFAULT_TORQUE_NM = 50.0


@dataclass(frozen=True)
class _ArmSpec:
    """Where an arm's URDF lives and what the package needs to know about it."""

    urdf: str  # relative to the example-robot-data robots folder, or "gen3"
    flange_frame: str
    link_radius_m: tuple[float, ...]  # per actuated joint (its link's capsule)
    home_angles_rad: tuple[float, ...]  # tool down over the default line (IK solution), IK seed
    locked_joints: tuple[str, ...] = ()


_SPECS: dict[str, _ArmSpec] = {
    "gen3": _ArmSpec(
        "gen3",
        "end_effector_link",
        (0.05, 0.05, 0.05, 0.05, 0.04, 0.04, 0.04),
        (-0.41, 1.34, 0.29, 1.76, 0.77, 0.31, 0.49),  # tool down over the line, default base
    ),
    "panda": _ArmSpec(
        "panda_description/urdf/panda_collision.urdf",
        "panda_link8",
        (0.06,) * 7,
        (0.0, 0.2, 0.0, -2.2, 0.0, 2.4, 0.785),
        ("panda_finger_joint1", "panda_finger_joint2"),
    ),
    "ur5": _ArmSpec(
        "ur_description/urdf/ur5_robot.urdf",
        "tool0",
        (0.06,) * 6,
        (0.0, -1.6, 1.6, -1.57, -1.57, 0.0),
    ),
    "xarm7": _ArmSpec(
        "xarm_description/urdf/xarm7.urdf",
        "link_eef",
        (0.05,) * 7,
        (0.0, 0.3, 0.0, 1.2, 0.0, 0.9, 0.0),
    ),
    "kinova": _ArmSpec(
        "kinova_description/robots/kinova.urdf",
        "j2s6s200_end_effector",
        (0.045,) * 6,
        (1.29, 2.06, 4.93, -2.22, 3.79, 0.43),
    ),
}

ARM_NAMES: tuple[str, ...] = tuple(_SPECS)
"""Names :func:`load_arm` accepts."""


@dataclass(frozen=True)
class JointLimits:
    """Per velocity coordinate (``nv``) limits of an arm.

    Attributes:
        lower_rad, upper_rad: position limits (rad); ``-inf``/``+inf`` for continuous joints.
        velocity_rad_s: speed limit (rad/s).
        torque_nm: torque limit (N m).
    """

    lower_rad: np.ndarray
    upper_rad: np.ndarray
    velocity_rad_s: np.ndarray
    torque_nm: np.ndarray

    @property
    def bounded(self) -> np.ndarray:
        """Indices of the joints with finite position limits."""
        return np.flatnonzero(np.isfinite(self.lower_rad))


@dataclass(frozen=True)
class LinkCapsule:
    """A collision capsule rigidly attached to a joint's body.

    Attributes:
        name: the link it stands for.
        joint_id: pinocchio joint whose frame carries it.
        placement: capsule centre and axis (local z) in that joint frame.
        radius_m: capsule radius (m).
        half_length_m: half of the segment length between the two hemisphere centres (m).
    """

    name: str
    joint_id: int
    placement: pin.SE3
    radius_m: float
    half_length_m: float


@dataclass(eq=False)
class ArmModel:
    """A loaded arm in the box frame with its grading tool.

    Attributes:
        name: arm name (one of :data:`ARM_NAMES`).
        model, data: pinocchio model (world = box frame, tool mass included) and its data.
        tool: the tool geometry the frame and mass were built from.
        tool_frame_id: frame id of ``p_control`` (:data:`TOOL_FRAME`).
        flange_frame_id: frame id of the flange.
        limits: joint limits per velocity coordinate.
        capsules: collision capsules of the links and the tool mount.
        home_q: a tool-down configuration, the default IK seed.
    """

    name: str
    model: pin.Model
    data: pin.Data
    tool: ToolGeometry
    tool_frame_id: int
    flange_frame_id: int
    limits: JointLimits
    capsules: tuple[LinkCapsule, ...]
    home_q: np.ndarray
    _idx_q: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0, int))
    _continuous: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0, bool))
    _last_pose: tuple[bytes, ToolPose | None] = field(repr=False, default=(b"", None))

    def __post_init__(self) -> None:
        joints = self.model.joints[1:]
        self._idx_q = np.array([j.idx_q for j in joints])
        self._continuous = np.array([j.nq == 2 for j in joints])

    @property
    def nv(self) -> int:
        """Number of joints (velocity coordinates)."""
        return self.model.nv

    def angles(self, q: np.ndarray) -> np.ndarray:
        """Joint angles (rad, ``nv``) of configuration ``q``; continuous ones in (-pi, pi]."""
        a = q[self._idx_q].copy()
        c = self._continuous
        a[c] = np.arctan2(q[self._idx_q[c] + 1], q[self._idx_q[c]])
        return a

    def q_from_angles(self, angles_rad: np.ndarray) -> np.ndarray:
        """The configuration vector of joint angles ``angles_rad`` (rad, ``nv``)."""
        q = np.empty(self.model.nq)
        a = np.asarray(angles_rad, dtype=float)
        c = self._continuous
        q[self._idx_q[~c]] = a[~c]
        q[self._idx_q[c]] = np.cos(a[c])
        q[self._idx_q[c] + 1] = np.sin(a[c])
        return q

    def tool_placement(self, q: np.ndarray) -> pin.SE3:
        """Box-frame placement of the tool-control frame at ``q`` (updates ``data``)."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.tool_frame_id)

    def tool_pose(self, q: np.ndarray) -> ToolPose:
        """The tool pose (box frame, m and rad) at ``q``.

        Each control cycle asks twice at the same ``q`` (the simulated arm for its contact, the
        sensing behaviour for the blackboard), so the last answer is kept: asked again for the same
        ``q``, it returns it without updating ``data`` (:meth:`tool_placement` always does).
        """
        key = q.tobytes()
        last_key, pose = self._last_pose
        if key != last_key or pose is None:
            pose = se3_to_tool_pose(self.tool_placement(q))
            self._last_pose = (key, pose)
        return pose

    def capsule_placements(self, q: np.ndarray) -> list[pin.SE3]:
        """Box-frame placements of :attr:`capsules` at ``q`` (updates ``data``)."""
        pin.forwardKinematics(self.model, self.data, q)
        return [self.data.oMi[c.joint_id] * c.placement for c in self.capsules]


def robots_dir() -> Path:
    """The ``robots`` folder of the installed example-robot-data cmeel wheel."""
    wheel = importlib.metadata.distribution("example-robot-data")
    share = Path(str(wheel.locate_file("cmeel.prefix/share")))
    robots = share / "example-robot-data" / "robots"
    if not robots.is_dir():
        raise FileNotFoundError(f"example-robot-data robots not found under {share}")
    return robots


def gen3_urdf_path() -> Path:
    """Path of the authored Kinova Gen3 7-DOF URDF shipped with the package."""
    return Path(__file__).with_name("urdf") / "gen3.urdf"


def load_arm(
    name: str = "gen3",
    base_xyz_m: tuple[float, float, float] | None = None,
    base_rpy_rad: tuple[float, float, float] | None = None,
    tool: ToolGeometry | None = None,
) -> ArmModel:
    """Load an arm by name, placed in the box frame, carrying the grading tool.

    Args:
        name: one of :data:`ARM_NAMES`.
        base_xyz_m: base position in the box frame (m); default
            :data:`~skillgrade.robot.placement.DEFAULT_BASE_XYZ_M`.
        base_rpy_rad: base roll, pitch, yaw in the box frame (rad, URDF convention); default
            :data:`~skillgrade.robot.placement.DEFAULT_BASE_RPY_RAD`.
        tool: the grading tool; default :class:`ToolGeometry` (the paper's 15 x 10 cm plate).
    """
    from skillgrade.robot import placement  # local: placement documents defaults only

    if name not in _SPECS:
        raise ValueError(f"unknown arm {name!r}; choose one of {', '.join(ARM_NAMES)}")
    spec = _SPECS[name]
    tool = tool or ToolGeometry()
    base = pin.SE3(
        pin.rpy.rpyToMatrix(*(base_rpy_rad or placement.DEFAULT_BASE_RPY_RAD)),
        np.array(base_xyz_m or placement.DEFAULT_BASE_XYZ_M, dtype=float),
    )
    model = _build_model(spec)
    _place_base(model, base)
    flange_id = model.getFrameId(spec.flange_frame)
    if flange_id >= len(model.frames):
        raise ValueError(f"{name}: flange frame {spec.flange_frame!r} not in the URDF")
    tool_id = _add_tool(model, flange_id, tool)
    if len(spec.link_radius_m) != model.nv or len(spec.home_angles_rad) != model.nv:
        raise ValueError(f"{name}: spec has {len(spec.link_radius_m)} joints, model {model.nv}")
    arm = ArmModel(
        name=name,
        model=model,
        data=model.createData(),
        tool=tool,
        tool_frame_id=tool_id,
        flange_frame_id=flange_id,
        limits=_limits(model),
        capsules=_capsules(model, flange_id, tool, spec.link_radius_m),
        home_q=np.zeros(model.nq),
    )
    arm.home_q = arm.q_from_angles(np.array(spec.home_angles_rad))
    return arm


def _build_model(spec: _ArmSpec) -> pin.Model:
    if spec.urdf == "gen3":
        return pin.buildModelFromUrdf(str(gen3_urdf_path()))
    robots = robots_dir()
    model = pin.buildModelFromUrdf(str(robots / spec.urdf))
    if spec.locked_joints:
        ids = [model.getJointId(j) for j in spec.locked_joints]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    return model


def _place_base(model: pin.Model, base: pin.SE3) -> None:
    """Fold the base placement into everything attached to the universe."""
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = base * model.jointPlacements[j]
    for i in range(len(model.frames)):
        frame = model.frames[i]
        if frame.parentJoint == 0 and i > 0:
            frame.placement = base * frame.placement
            model.frames[i] = frame


def _mount_placement(flange: pin.Frame) -> pin.SE3:
    """The flange placement with its z axis pointing out of the arm (joint frame).

    Most URDFs already have it so; some (the Jaco2's ``end_effector``) point z sideways: then the
    frame is turned so that z runs along the last link, from its joint to the flange.
    """
    outward = flange.placement.translation
    if np.linalg.norm(outward) < 1e-6:
        return flange.placement
    outward = outward / np.linalg.norm(outward)
    z_axis = flange.placement.rotation[:, 2]
    if z_axis @ outward > 0.9:
        return flange.placement
    turn = pin.Quaternion.FromTwoVectors(z_axis, outward).matrix()
    return pin.SE3(turn @ flange.placement.rotation, flange.placement.translation)


def _add_tool(model: pin.Model, flange_id: int, tool: ToolGeometry) -> int:
    flange = model.frames[flange_id]
    joint_M_tool = _mount_placement(flange) * flange_to_tool(tool)
    tool_id = model.addFrame(
        pin.Frame(TOOL_FRAME, flange.parentJoint, flange_id, joint_M_tool, pin.FrameType.OP_FRAME)
    )
    if tool.mass_kg > 0:
        com = joint_M_tool.act(tool_com_in_tool_frame(tool))
        r = 0.5 * tool.length_m  # inertia of a small sphere: only gravity matters here
        inertia = pin.Inertia(tool.mass_kg, com, np.eye(3) * 0.4 * tool.mass_kg * r * r)
        model.inertias[flange.parentJoint] = model.inertias[flange.parentJoint] + inertia
    return tool_id


def _limits(model: pin.Model) -> JointLimits:
    nv = model.nv
    lower, upper = np.full(nv, -np.inf), np.full(nv, np.inf)
    for joint in model.joints[1:]:
        if joint.nq == 1:
            lower[joint.idx_v] = model.lowerPositionLimit[joint.idx_q]
            upper[joint.idx_v] = model.upperPositionLimit[joint.idx_q]
    velocity = np.array(model.velocityLimit, dtype=float)
    velocity[~np.isfinite(velocity) | (velocity <= 0) | (velocity > 1e6)] = _DEFAULT_VELOCITY_RAD_S
    torque = np.array(model.effortLimit, dtype=float)
    torque[~np.isfinite(torque) | (torque <= 0) | (torque > 1e6)] = _DEFAULT_TORQUE_NM
    return JointLimits(lower, upper, velocity, torque)


def _segment_capsule(
    name: str, joint_id: int, a: np.ndarray, b: np.ndarray, r: float
) -> LinkCapsule:
    """Capsule around the segment ``a``-``b`` (joint-frame points, m); its axis is local z."""
    d = b - a
    length = float(np.linalg.norm(d))
    rotation = np.eye(3)
    if length > 1e-9:
        rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), d / length).matrix()
    return LinkCapsule(name, joint_id, pin.SE3(rotation, (a + b) / 2), r, length / 2)


def _capsules(
    model: pin.Model, flange_id: int, tool: ToolGeometry, radii: tuple[float, ...]
) -> tuple[LinkCapsule, ...]:
    children: dict[int, list[int]] = {}
    for j in range(1, model.njoints):
        children.setdefault(model.parents[j], []).append(j)
    flange = model.frames[flange_id]
    capsules = []
    for j in range(1, model.njoints):
        ends = [model.jointPlacements[c].translation for c in children.get(j, [])]
        if j == flange.parentJoint:
            ends.append(flange.placement.translation)
        for end in ends or [np.zeros(3)]:
            capsules.append(
                _segment_capsule(model.names[j], j, np.zeros(3), end, radii[model.joints[j].idx_v])
            )
    # tool mount: flange origin to the plate's upper face centre
    face_centre = _mount_placement(flange).act(np.array([0.0, 0.0, tool.mount_offset_m]))
    capsules.append(
        _segment_capsule(
            "tool_mount", flange.parentJoint, flange.placement.translation, face_centre,
            TOOL_MOUNT_RADIUS_M,
        )
    )
    return tuple(capsules)
