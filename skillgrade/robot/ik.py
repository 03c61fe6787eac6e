"""Inverse kinematics of the tool pose: damped least squares under joint limits (DESIGN §5).

The grading task commands five coordinates of the tool (x, z, theta, with the lateral y fixed per
line and the yaw psi held per pass, issue 15) and holds the roll about the plate at zero
(:mod:`skillgrade.robot.tool_frame`: ``R_box_T = Rot_z(psi) Rot_y(-theta)``), so the target is a
full 6-D placement of the tool-control frame. One damped-least-squares step maps the pose error
``e = log6(M^-1 M_target)`` (tool frame) to joint velocities

    dq = J^T (J J^T + lambda^2 I)^-1 (gain * e / dt) + (I - J^+ J) k_posture (q_home - q)

with ``J = Jlog6(M^-1 M_target) J_tool``; the null-space term keeps a redundant arm (Gen3, Panda,
xArm7) near its tool-down home posture. Joint position limits (with a margin) and velocity limits
are then enforced: a bounded joint may not pass its limit within the step, and the whole vector is
scaled down (direction kept) until every joint respects its speed limit. Continuous joints are
handled through ``pin.difference``/``pin.integrate`` (``nq != nv``).

A joint held at its position limit by that clip (a plate yawed towards +y at a steep angle brings
the Gen3's shoulder, joint 2, there: ``tests/robot/test_ik.py``) takes the posture term out of
the null space: the posture pull then leaks into the task and the tool settles off its target,
by centimetres at 40 Hz. With ``resolve_at_limits`` :meth:`DlsIk.velocity_towards` solves such a
step again with the clipped joints fixed at their clipped velocities and removed from ``J`` and
the posture, until no further joint binds (the saturation-in-null-space idea of Flacco, De Luca &
Khatib, ICRA 2012); steps where no limit binds are unchanged, to the bit. It is off by default
because it changes where the arm ends when chasing an unreachable target: the tree's park pose,
(0.425, -0.05, 0.30) m at 45 deg, is out of the Gen3's reach at its default placement (by 18.9 cm
from the home seed, 8.8 cm at best from 300 random seeds), and the camera then sees the arm.

:meth:`DlsIk.velocity_towards` is the one-step tracker run every control cycle; :meth:`DlsIk.solve`
iterates to convergence for approach poses and reachability checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import pinocchio as pin

from skillgrade.robot.linalg import solve
from skillgrade.robot.models import ArmModel
from skillgrade.robot.tool_frame import ToolPlacement, tool_pose_to_se3
from skillgrade.robot.velocity_limits import clip_to_position_limits, scale_to_speed_limits
from skillgrade.world_model.tool import ToolPose


@dataclass(frozen=True)
class IkResult:
    """Outcome of a full IK solve.

    Attributes:
        q: the final configuration (pinocchio configuration vector).
        converged: whether both tolerances were met.
        position_error_m: remaining distance of ``p_control`` from its target (m).
        rotation_error_rad: remaining orientation error (rad, angle of the rotation).
        iterations: number of DLS iterations used.
    """

    q: np.ndarray
    converged: bool
    position_error_m: float
    rotation_error_rad: float
    iterations: int


class DlsIk:
    """Damped-least-squares IK for the tool-control frame of one arm.

    Args:
        arm: the arm model (its ``data`` is used as scratch).
        damping: lambda of the damped pseudo-inverse (m, rad units of the error).
        gain: fraction of the pose error removed per control cycle by :meth:`velocity_towards`.
        posture_gain_per_s: null-space pull towards ``home_q`` (1/s).
        limit_margin_rad: distance kept from bounded joints' position limits (rad).
        home_q: null-space posture and default seed; the arm's ``home_q`` if None.
        resolve_at_limits: re-solve a tracking step whose joint position limit binds on the other
            joints (module docstring); off: the clipped step, as before issue 15.
    """

    def __init__(
        self,
        arm: ArmModel,
        damping: float = 0.02,
        gain: float = 0.5,
        posture_gain_per_s: float = 1.0,
        limit_margin_rad: float = 0.02,
        home_q: np.ndarray | None = None,
        resolve_at_limits: bool = False,
    ) -> None:
        self.arm = arm
        self.resolve_at_limits = resolve_at_limits
        self.damping = damping
        self.gain = gain
        self.posture_gain_per_s = posture_gain_per_s
        self.limit_margin_rad = limit_margin_rad
        self.home_q = arm.home_q.copy() if home_q is None else np.asarray(home_q, float)
        lim = arm.limits
        self._bounded = lim.bounded
        self._bounded_q = np.array([arm.model.joints[1 + int(i)].idx_q for i in self._bounded], int)
        self._lo = lim.lower_rad[self._bounded] + limit_margin_rad
        self._hi = lim.upper_rad[self._bounded] - limit_margin_rad
        self._vmax = lim.velocity_rad_s
        self._eye6 = np.eye(6) * damping**2
        self._rhs = np.empty((2, 6))  # the task and the posture right-hand sides, reused per step
        self._target = ToolPlacement()
        self._pinned = np.zeros(arm.nv, dtype=bool)  # the joints whose limit bound the last step

    def pose_error(self, q: np.ndarray, target: pin.SE3) -> np.ndarray:
        """6-D error ``log6(M(q)^-1 target)`` in the tool frame (m, rad); updates ``arm.data``."""
        arm = self.arm
        current = arm.tool_placement(q)
        return pin.log6(current.actInv(target)).vector

    def velocity_towards(
        self, q: np.ndarray, target: ToolPose | pin.SE3, dt_s: float, resolve_at_limits: bool | None = None
    ) -> np.ndarray:
        """Joint velocities (rad/s, ``nv``) moving the tool towards ``target`` in one cycle.

        The result respects the joint velocity limits and does not carry a bounded joint past its
        position limit (minus the margin) within ``dt_s`` (s); where such a limit binds, with
        ``resolve_at_limits`` (this call's, else the solver's) the other joints take over the task
        and the posture (module docstring). ``target``'s yaw ``psi_rad`` is part of the 6-D target
        like its other coordinates.
        """
        resolve = self.resolve_at_limits if resolve_at_limits is None else resolve_at_limits
        goal = target if isinstance(target, pin.SE3) else self._target.of(target)
        rate = self.gain / dt_s
        if self.posture_gain_per_s <= 0:  # no posture to leak: the clipped step converges anyway
            return self._limit(q, self._dls_step(q, goal, rate), dt_s)
        err, jac, jjt = self._task_terms(q, goal)
        posture = self.posture_gain_per_s * pin.difference(self.arm.model, q, self.home_q)
        # one solve for both the task and the null-space projection of the posture
        rhs = self._rhs
        np.multiply(err, rate, out=rhs[0])
        np.matmul(jac, posture, out=rhs[1])
        sol = jac.T @ solve(jjt, rhs.T)
        dq, clipped, binds = _tracking_step(
            sol, posture, q, self._bounded, self._bounded_q, self._lo, self._hi, self._vmax, dt_s,
            self._pinned,
        )
        if not (binds and resolve):
            return dq
        return self._with_pinned_joints(q, err, jac, posture, rate, clipped, dt_s)

    def _with_pinned_joints(
        self, q: np.ndarray, err: np.ndarray, jac: np.ndarray, posture: np.ndarray, rate: float,
        dq: np.ndarray, dt_s: float,
    ) -> np.ndarray:
        """The tracking step with the joints whose position limit binds (``self._pinned``) fixed at
        their clipped velocities ``dq`` (rad/s) and the task and posture solved on the others,
        until no further limit binds; then scaled to the speed limits (module docstring)."""
        fixed = np.zeros(dq.size, dtype=bool)
        rhs = np.empty((6, 2))
        for _ in range(self._bounded.size):
            fixed |= self._pinned
            free_jac = jac.copy()
            free_jac[:, fixed] = 0.0
            free_posture = np.where(fixed, 0.0, posture)
            rhs[:, 0] = rate * err - jac[:, fixed] @ dq[fixed]
            rhs[:, 1] = free_jac @ free_posture
            sol = free_jac.T @ solve(free_jac @ free_jac.T + self._eye6, rhs)
            step = sol[:, 0] + free_posture - sol[:, 1]
            step[fixed] = dq[fixed]
            dq = step
            if not _clip_marking(
                dq, q, self._bounded, self._bounded_q, self._lo, self._hi, dt_s, self._pinned
            ):
                break  # no further joint binds
        return scale_to_speed_limits(dq, self._vmax)

    def solve(
        self,
        target: ToolPose | pin.SE3,
        q0: np.ndarray | None = None,
        max_iterations: int = 300,
        tolerance_m: float = 1e-4,
        tolerance_rad: float = 1e-3,
        max_step_rad: float = 0.2,
    ) -> IkResult:
        """Iterate DLS steps from ``q0`` (default ``home_q``) until the pose is reached.

        Each iteration moves no joint by more than ``max_step_rad`` (rad) and keeps bounded joints
        inside their limits; convergence needs position error <= ``tolerance_m`` (m) and rotation
        error <= ``tolerance_rad`` (rad).
        """
        goal = _as_se3(target)
        q = (self.home_q if q0 is None else q0).copy()
        model = self.arm.model
        err, jac, jjt = self._task_terms(q, goal)
        for it in range(max_iterations):
            pos_err, rot_err = _norm(err[:3]), _norm(err[3:])
            if pos_err <= tolerance_m and rot_err <= tolerance_rad:
                return IkResult(q, True, pos_err, rot_err, it)
            dq = jac.T @ solve(jjt, err)  # the DLS step at rate 1
            scale = np.abs(dq).max() / max_step_rad
            if scale > 1.0:
                dq /= scale
            dq = self._limit_position(q, dq, 1.0)
            q = pin.integrate(model, q, dq)
            err, jac, jjt = self._task_terms(q, goal)
        pos_err, rot_err = _norm(err[:3]), _norm(err[3:])
        ok = pos_err <= tolerance_m and rot_err <= tolerance_rad
        return IkResult(q, ok, pos_err, rot_err, max_iterations)

    def _task_terms(self, q: np.ndarray, goal: pin.SE3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pose error (tool frame), its Jacobian ``J`` and the damped ``J J^T`` at ``q``."""
        arm = self.arm
        model, data = arm.model, arm.data
        pin.forwardKinematics(model, data, q)
        current = pin.updateFramePlacement(model, data, arm.tool_frame_id)
        m_err = current.actInv(goal)
        err = pin.log6(m_err).vector
        jac_tool = pin.computeFrameJacobian(model, data, q, arm.tool_frame_id, pin.LOCAL)
        jac = pin.Jlog6(m_err) @ jac_tool
        return err, jac, jac @ jac.T + self._eye6

    def _dls_step(self, q: np.ndarray, goal: pin.SE3, rate: float) -> np.ndarray:
        """The damped-least-squares step removing ``rate`` times the pose error (no posture)."""
        err, jac, jjt = self._task_terms(q, goal)
        return jac.T @ solve(jjt, rate * err)

    def _limit_position(self, q: np.ndarray, dq: np.ndarray, dt_s: float) -> np.ndarray:
        clip_to_position_limits(dq, q, self._bounded, self._bounded_q, self._lo, self._hi, dt_s)
        return dq

    def _limit(self, q: np.ndarray, dq: np.ndarray, dt_s: float) -> np.ndarray:
        return scale_to_speed_limits(self._limit_position(q, dq, dt_s), self._vmax)


def _norm(v: np.ndarray) -> float:
    """``np.linalg.norm`` of a 1-D float vector (its own formula, without its dispatch)."""
    return math.sqrt(v.dot(v))


def _as_se3(target: ToolPose | pin.SE3) -> pin.SE3:
    return target if isinstance(target, pin.SE3) else tool_pose_to_se3(target)


@numba.njit(cache=True)
def _tracking_velocity(
    sol: np.ndarray, posture: np.ndarray, q: np.ndarray, bounded: np.ndarray, bounded_q: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray, dt_s: float,
) -> np.ndarray:
    """The step ``sol[:, 0] + posture - sol[:, 1]`` of :meth:`DlsIk.velocity_towards` within the
    position limits over ``dt_s`` (s) and the speed limits (rad/s), in one compiled call."""
    dq = np.empty(posture.size)
    for j in range(posture.size):
        dq[j] = sol[j, 0] + posture[j] - sol[j, 1]
    clip_to_position_limits(dq, q, bounded, bounded_q, lower, upper, dt_s)
    return scale_to_speed_limits(dq, vmax)


@numba.njit(cache=True)
def _tracking_step(
    sol: np.ndarray, posture: np.ndarray, q: np.ndarray, bounded: np.ndarray, bounded_q: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, vmax: np.ndarray, dt_s: float, pinned: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, bool]:
    """:func:`_tracking_velocity` (the same operations, to the bit), also giving the step after the
    position clip but before the speed scaling (rad/s) and whether the clip bound a joint, marked
    in ``pinned`` (:func:`_clip_marking`)."""
    dq = np.empty(posture.size)
    for j in range(posture.size):
        dq[j] = sol[j, 0] + posture[j] - sol[j, 1]
    binds = _clip_marking(dq, q, bounded, bounded_q, lower, upper, dt_s, pinned)
    return scale_to_speed_limits(dq, vmax), dq, binds


@numba.njit(cache=True)
def _clip_marking(
    dq: np.ndarray, q: np.ndarray, bounded: np.ndarray, bounded_q: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, dt_s: float, pinned: np.ndarray,
) -> bool:
    """``clip_to_position_limits`` on ``dq`` (rad/s, in place), marking in ``pinned`` (bool,
    ``nv``) the joints whose velocity it changed (a NaN stays NaN: not a change); whether any."""
    before = np.empty(bounded.size)
    for j in range(pinned.size):
        pinned[j] = False
    for k in range(bounded.size):
        before[k] = dq[bounded[k]]
    clip_to_position_limits(dq, q, bounded, bounded_q, lower, upper, dt_s)
    binds = False
    for k in range(bounded.size):
        j = bounded[k]
        if dq[j] != before[k] and not math.isnan(before[k]):
            pinned[j] = True
            binds = True
    return binds
