"""Bounds of the grading angle, theta_min and theta_max (paper Sec. IV-A.2, Alg. 1 line 1, Fig. 4).

Algorithm 1 clamps the chosen angle to ``[theta_min, theta_max]`` computed at ``p_control``:

- **theta_min** (Fig. 4a): the smallest angle at which the plate, rising forward from
  ``p_control`` over its footprint, stays above the *desired* profile ahead of it, so that its front
  part never undercuts. Pure tool geometry: :func:`theta_min`.
- **theta_max** (Fig. 4b): the largest angle at which no robot link touches the *measured* material
  behind ``p_control``. At steep angles the mount and the wrist lean back over that material
  (``world_model.tool``). It needs the arm in its IK configuration at each candidate angle and a
  collision test of the link capsules (:mod:`skillgrade.robot.models`) against the height map:
  :func:`theta_max`, capped at the paper's arbitrary 60 deg.

A yawed plate (``ToolPose.psi_rad``, issue 15) keeps both definitions in its own vertical plane
through ``p_control``, along ``(cos psi, sin psi, 0)`` (``world_model.tool``): :func:`theta_min`
reads the desired profile along that direction (``psi_rad``), and :func:`theta_max` solves the IK
at the yawed pose (the arm's links where they are for that yaw) and tests the material behind the
yawed edge. At ``psi = 0`` both are the paper's bounds, to the bit.

The collision test is :class:`~skillgrade.robot.link_clearance.LinkClearance`. One :func:`theta_max` costs an IK solve and a collision test per bisection step (a few ms);
within a pass the measured map is fixed (the paper updates it between iterations), so
:class:`ThetaMaxTable` evaluates it once per pass at samples along the line and a control cycle
reads it with :meth:`ThetaMaxTable.at` (a few us).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numba
import numpy as np

from skillgrade.robot.ik import DlsIk
from skillgrade.robot.interpolation import interp, search_right
from skillgrade.robot.link_clearance import LinkClearance
from skillgrade.robot.models import ArmModel
from skillgrade.world_model.heightmap import HeightMap
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry, ToolPose

THETA_CAP_RAD = math.radians(60.0)
"""The paper's imposed maximum grading angle (Sec. V-B, Fig. 8f), rad."""


def theta_min(
    desired: Profile,
    x_m: float,
    tool: ToolGeometry,
    z_m: float | None = None,
    clearance_m: float = 0.0,
    psi_rad: float = 0.0,
) -> float:
    """Smallest grading angle (rad, in [0, pi/2]) at which the plate does not cut ``desired`` ahead.

    Args:
        desired: the desired profile (box frame, m), piecewise linear between its samples.
        x_m: x of ``p_control`` (m).
        tool: plate geometry; its ``length_m`` L sets the footprint ``L cos(theta)``.
        z_m: height of ``p_control`` (m); the desired height at ``x_m`` if None (tool on target).
        clearance_m: extra height the plate must keep above the desired profile (m).
        psi_rad: the plate's yaw (rad, |psi| < pi/2). The plate rises in its own vertical plane,
            along ``(cos psi, sin psi, 0)``, over which the profile (a function of x) is stretched:
            its vertex at x lies ``(x - x_m) / cos(psi)`` ahead of ``p_control``. This is the
            centre line of the plate; the ends of a yawed edge, ``(width/2) sin psi`` ahead of and
            behind ``p_control``, stand level at its height whatever the angle, which no theta
            changes and this bound does not count.

    Closed form, exact for a straight plate: a profile point p seen from p_control at polar angle
    phi_p and horizontal distance u_p lies above the plate line and over its footprint exactly when
    theta < phi_p and L cos(theta) >= u_p, so it demands theta >= min(phi_p, acos(u_p / L)).
    Along a straight profile segment phi and acos(u / L) are monotonic, so the largest demand is at
    a vertex or where the segment crosses the circle of radius L (where both terms are equal).

    Run every control cycle: a compiled kernel finds the vertices and the crossings; the vertices'
    demand stays with numpy's arctan2 and arccos, whose vectorised (SVML) results differ from the
    C library's in the last bit, so that the bound is the same to the bit as before (issue 12).
    """
    length = tool.length_m
    xs = desired.x_m
    if psi_rad != 0.0:  # the profile along the yawed plate's plane (an array per call, yawed only)
        if not abs(psi_rad) < math.pi / 2:
            raise ValueError(f"the yaw must be within +-pi/2, got {psi_rad} rad")
        xs = x_m + (xs - x_m) / math.cos(psi_rad)
    u, h, reach, crossing = _demand_points(
        xs, desired.z_m, x_m, 0.0 if z_m is None else z_m, z_m is None, clearance_m, length
    )
    best = _largest_demand(np.arctan2(h, u), np.arccos(reach)) if u.size else 0.0
    return float(min(max(best, crossing, 0.0), math.pi / 2))


@numba.njit(cache=True)
def _demand_points(
    xs: np.ndarray, zs: np.ndarray, x_m: float, z_m: float, on_target: bool, clearance_m: float, length: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """For :func:`theta_min` with p_control at (``x_m``, ``z_m``) (m; at the desired height if
    ``on_target``): the vertices ahead that demand an angle, as (u, h) relative to p_control (m)
    and u / L (each demands min(phi, acos(u / L))), and the largest polar angle of the crossings of
    the profile with the circle of radius ``length`` (rad; -inf if none)."""
    z_desired = interp(x_m, xs, zs)
    z0 = z_desired if on_target else z_m
    # the vertices ahead within reach, and the first one beyond (for the last segment)
    first = search_right(xs, x_m + _ON_P_CONTROL_M)
    stop = min(search_right(xs, x_m + length) + 1, xs.size)
    lift = clearance_m - z0
    n = max(stop - first, 0)
    u = np.empty(n)
    h = np.empty(n)
    reach = np.empty(n)
    relevant = 0
    crossing = -math.inf
    # the segments from p_control's own point through the vertices: where one crosses the circle
    # |p| = L, the demand there is the polar angle
    ua, ha = 0.0, z_desired + clearance_m - z0
    outside_a = ua * ua + ha * ha > length * length
    for k in range(n):
        ub = xs[first + k] - x_m
        hb = zs[first + k] + lift
        if ub > _ON_P_CONTROL_M and ub <= length and hb > 0:
            u[relevant] = ub
            h[relevant] = hb
            reach[relevant] = ub / length  # at most 1: ub <= length
            relevant += 1
        outside_b = ub * ub + hb * hb > length * length
        if outside_b != outside_a:
            found, pu, ph = _circle_crossing(ua, ha, ub, hb, length)
            if found and ph > 0 and pu > _ON_P_CONTROL_M:
                crossing = max(crossing, math.atan2(ph, pu))
        ua, ha, outside_a = ub, hb, outside_b
    return u[:relevant], h[:relevant], reach[:relevant], crossing


@numba.njit(cache=True)
def _largest_demand(phi: np.ndarray, acos: np.ndarray) -> float:
    """``np.max(np.minimum(phi, acos))`` (rad), NaN propagating as numpy's."""
    best = -math.inf
    for i in range(phi.size):
        demand = phi[i] if phi[i] < acos[i] or math.isnan(phi[i]) else acos[i]
        if demand > best or math.isnan(demand):
            best = demand
            if math.isnan(best):
                return best
    return best


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def _circle_crossing(ua: float, ha: float, ub: float, hb: float, radius: float) -> tuple[bool, float, float]:
    """Whether segment a-b crosses the circle of ``radius`` around the origin, and where."""
    du, dh = ub - ua, hb - ha
    qa = du * du + dh * dh
    if qa == 0.0:
        return False, 0.0, 0.0
    qb = 2.0 * (ua * du + ha * dh)
    qc = ua * ua + ha * ha - radius * radius
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        return False, 0.0, 0.0
    for t in ((-qb - math.sqrt(disc)) / (2 * qa), (-qb + math.sqrt(disc)) / (2 * qa)):
        if 0.0 <= t <= 1.0:
            return True, ua + t * du, ha + t * dh
    return False, 0.0, 0.0


#: A profile vertex closer than this (m) ahead of p_control is p_control's own point: its polar
#: angle is round-off.
_ON_P_CONTROL_M = 1e-9


@dataclass(frozen=True)
class ThetaMaxResult:
    """Outcome of :func:`theta_max`.

    Attributes:
        theta_max_rad: the largest admissible grading angle (rad).
        limited_by: ``"cap"`` (the cap is free), ``"links"`` (a link would touch the material
            above it), ``"reach"`` (IK fails above it) or ``"floor"`` (even the floor collides or
            is unreachable; the floor is returned).
        q: IK configuration at ``theta_max_rad`` (None if the floor was unreachable).
    """

    theta_max_rad: float
    limited_by: str
    q: np.ndarray | None


def theta_max(
    arm: ArmModel,
    pose: ToolPose,
    height_map: HeightMap,
    cap_rad: float = THETA_CAP_RAD,
    floor_rad: float = 0.0,
    ik: DlsIk | None = None,
    q_seed: np.ndarray | None = None,
    resolution_rad: float = math.radians(0.5),
    margin_m: float = 0.0,
    clearance: LinkClearance | None = None,
) -> ThetaMaxResult:
    """Largest angle in ``[floor_rad, cap_rad]`` (rad) at ``pose``'s position and yaw with no link
    touching the measured material behind ``p_control`` (paper Fig. 4b).

    The angle of ``pose`` is ignored; each candidate angle is solved by IK at ``pose``'s yaw
    ``psi_rad`` (warm-started from ``q_seed``) and its capsules tested with :class:`LinkClearance`
    against the material behind the (yawed) edge; bisection to
    ``resolution_rad``. Assumes that admissibility is monotonic in the angle (the wrist leans
    further back as the angle grows).
    """
    ik = ik or DlsIk(arm)
    clearance = clearance or LinkClearance(arm, height_map, margin_m)
    seed = ik.home_q if q_seed is None else q_seed

    def admissible(theta: float) -> tuple[bool, str, np.ndarray | None]:
        target = ToolPose(pose.x_m, pose.y_m, pose.z_m, theta, pose.psi_rad)
        result = ik.solve(target, q0=seed)
        if not result.converged:
            return False, "reach", None
        if clearance.touches(result.q, pose.x_m, pose.psi_rad, pose.y_m):
            return False, "links", result.q
        return True, "", result.q

    ok, why, q = admissible(cap_rad)
    if ok:
        return ThetaMaxResult(cap_rad, "cap", q)
    ok_floor, _, q_floor = admissible(floor_rad)
    if not ok_floor:
        return ThetaMaxResult(floor_rad, "floor", q_floor)
    lo, hi, q_lo, reason = floor_rad, cap_rad, q_floor, why
    while hi - lo > resolution_rad:
        mid = 0.5 * (lo + hi)
        ok, why, q = admissible(mid)
        if ok:
            lo, q_lo = mid, q
        else:
            hi, reason = mid, why
    return ThetaMaxResult(lo, reason, q_lo)


class ThetaMaxTable:
    """theta_max sampled along the grading line once per pass, read per control cycle.

    Args:
        x_m: sample positions of ``p_control`` along the line (m, increasing).
        theta_max_rad: theta_max at each sample (rad).
    """

    def __init__(self, x_m: np.ndarray, theta_max_rad: np.ndarray) -> None:
        self.x_m = np.asarray(x_m, dtype=float)
        self.theta_max_rad = np.asarray(theta_max_rad, dtype=float)
        # read every control cycle: as Python floats, bisect finds numpy's searchsorted index faster
        self._x_list = self.x_m.tolist()
        self._theta_list = self.theta_max_rad.tolist()

    @classmethod
    def build(
        cls,
        arm: ArmModel,
        height_map: HeightMap,
        path: Profile,
        y_m: float,
        cap_rad: float = THETA_CAP_RAD,
        ik: DlsIk | None = None,
        margin_m: float = 0.0,
        psi_rad: float = 0.0,
    ) -> ThetaMaxTable:
        """Evaluate :func:`theta_max` with ``p_control`` at ``(x, y_m, path.height_at(x))`` and the
        pass's yaw ``psi_rad`` (rad) for every sample of ``path`` (m), e.g. the planned tool
        heights every 1-2 cm.

        Behind the tool the material has just been cut to the tool's height, so a map measured
        before the pass overstates it there; pass the map that is expected behind the tool
        (e.g. the measured one lowered to the planned path) if that matters.
        """
        ik = ik or DlsIk(arm)
        clearance = LinkClearance(arm, height_map, margin_m)
        values, seed = [], ik.home_q
        for x, z in zip(path.x_m, path.z_m):
            result = theta_max(
                arm, ToolPose(float(x), y_m, float(z), 0.0, psi_rad), height_map, cap_rad,
                ik=ik, q_seed=seed, clearance=clearance,
            )
            values.append(result.theta_max_rad)
            if result.q is not None:
                seed = result.q
        return cls(path.x_m, np.array(values))

    def at(self, x_m: float) -> float:
        """theta_max (rad) at ``x_m`` (m): the smaller of the two neighbouring samples."""
        i = bisect.bisect_left(self._x_list, x_m)
        theta = self._theta_list
        if i <= 0:
            return theta[0]
        if i >= len(theta):
            return theta[-1]
        return min(theta[i - 1], theta[i])
