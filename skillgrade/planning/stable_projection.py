"""Stable projection: the profile nearest the desired one (least squares) that the material holds.

The law (the PE floor of issue 16, eq. 1 of the paper): on the desired profile's samples x_k,

    minimise sum_k (z_k - z_des,k)^2   subject to   |z_{k+1} - z_k| <= s (x_{k+1} - x_k),

with s the steepest slope (tangent) the declared material lets stand on any surface a run can
leave. The feasible set is convex (an intersection of slabs) and the objective strictly convex,
so the minimiser is unique; :func:`project_bounded_steps` finds it *exactly* (to round-off) by
dynamic programming over the samples: the cost-to-come f_k(z) is convex and piecewise quadratic,
so its derivative is kept as a piecewise-linear increasing function; the step constraint flattens
it at its zero (its left part shifts by -b, its right part by +b) and the next sample adds
2 (z - z_des,k+1); backtracking clips each minimiser to the window its successor allows. O(n^2)
numpy work for n samples, no iteration and no tolerance (round-off of about 1e-14 m; a profile
already in the set is returned as it is).

Since every surface a run can leave lies in the set, no run's PE (on the true surface) falls
below the projection's: it is a lower bound over every run, and 0 when the desired profile is in
the set (the material holds it). The slope s, from what the simulator lets stand (DESIGN §4 step 4,
:mod:`skillgrade.sim.loose_flow`, :mod:`skillgrade.sim.intact_failure`; measurements are taken after
relaxing the whole box to rest, :meth:`skillgrade.sim.sandbox.SandBox.end_pass`):

- *Dry material* (c = 0). Loose pairs steeper than the repose angle phi_r exchange until their
  excess is within the dead band (:data:`RELAX_DEAD_BAND_M` over a cell), and intact cells above
  the repose line by more than that band fail and turn loose. At rest every pair of neighbouring
  cells therefore differs by at most tan(phi_r) dx + band, so s = tan(max(phi_r, phi)) + band / dx
  (the friction angle phi: physically intact sand stands to phi; in S1 the two are equal, 33 deg).
  Averaging across the track and interpolating between cell centres keep that bound.
- *Cohesive material* (c > 0). Intact faces up to Culmann's stable height H_c(i) (Terzaghi 1943,
  :mod:`skillgrade.world_model.slope_stability`) stand steeper, and the set of profiles whose every
  face holds is not convex (a face is held or laid back as a whole). The convex superset used is
  one limit per cell interval: where a cell stands more than the repose drop above its neighbour,
  it has no loose layer at rest (the flow would have taken it) and its intact top did not fail:
  its face, down its steep descent, is at least that drop high, and the slope at which the
  simulator judges it is at least that interval's, so (H_c falling with slope) the drop h over
  one cell obeys h <= H_c(atan(h / dx)). The largest such h gives s = tan(i*) with
  H_c(i*) = dx tan(i*) (if steeper than the dry s). Every profile the criterion holds obeys it,
  also staircases of short faces with landings of two cells, which the face-by-face criterion
  lets stand (a tighter set over several intervals would exclude them), so the bound is loose for
  tall faces in weak material: it is a bound, not the laid-back envelope
  (:mod:`~skillgrade.planning.material_envelope`, which remains the best surface at or above).

What the bound leaves out: the camera's noise on the measured profile (it adds to the PE on
average, but one frame can read a little lower), a relaxation cut short at its sweep cap, and
the plate holding material while it rests in the sand (the run's last measurement lifts it).
"""

from __future__ import annotations

import math

import numpy as np

from skillgrade.planning.material_envelope import MaterialLimits
from skillgrade.world_model.slope_stability import culmann_stable_height_m

#: The simulator's relaxation dead band (m; :class:`skillgrade.sim.sandbox.SandBox` ``tol_m``): a pair
#: of cells whose excess over the repose drop is below it stays as it is.
RELAX_DEAD_BAND_M = 1e-5


def _one_cell_face_slope_rad(material: MaterialLimits, cell_m: float, floor_rad: float) -> float:
    """The steepest slope i (rad) at which a face one cell wide, dx tan(i) high, is within H_c(i)."""
    def holds(i: float) -> bool:
        h_c = culmann_stable_height_m(np.array([i]), material.cohesion_pa, material.friction_angle_rad,
                                      material.unit_weight_n_m3)[0]
        return bool(h_c >= cell_m * math.tan(i))

    if not holds(floor_rad):
        return floor_rad
    low, high = floor_rad, math.pi / 2
    for _ in range(60):  # H_c falls and dx tan(i) rises with i: one crossing
        mid = 0.5 * (low + high)
        low, high = (mid, high) if holds(mid) else (low, mid)
    return low


def steepest_held_tan(material: MaterialLimits, cell_m: float, dead_band_m: float = RELAX_DEAD_BAND_M) -> float:
    """The tangent s of the steepest slope the material lets stand on a grid of ``cell_m`` (m)."""
    base_rad = max(material.repose_angle_rad, material.friction_angle_rad)
    if material.cohesion_pa > 0:
        base_rad = _one_cell_face_slope_rad(material, cell_m, base_rad)
    return math.tan(base_rad) + dead_band_m / cell_m


def _derivative_root(t: np.ndarray, v: np.ndarray, left: float, right: float) -> float:
    """The zero of the increasing piecewise-linear function with knots ``(t, v)`` and end slopes."""
    j = int(np.searchsorted(v, 0.0, side="left"))
    if j == 0:
        return float(t[0] - v[0] / left)
    if j == t.size:
        return float(t[-1] - v[-1] / right)
    if v[j] == 0.0:
        return float(t[j])
    return float(t[j - 1] - v[j - 1] * (t[j] - t[j - 1]) / (v[j] - v[j - 1]))


def project_bounded_steps(z_des_m: np.ndarray, bound_m: np.ndarray) -> np.ndarray:
    """argmin sum (z - z_des)^2 subject to |z[k+1] - z[k]| <= bound_m[k] (m; inf: free), exactly."""
    d = np.asarray(z_des_m, dtype=float)
    b = np.asarray(bound_m, dtype=float)
    if d.size == 0:
        return d.copy()
    if b.shape != (d.size - 1,) or np.any(b < 0):
        raise ValueError("bound_m needs one non-negative bound per interval")
    if np.all(np.abs(np.diff(d)) <= b):
        return d.copy()  # its own projection, without the passes' round-off (1e-14 m)
    minima = np.empty(d.size)
    t, v, left, right = np.array([d[0]]), np.array([0.0]), 2.0, 2.0  # f_0' = 2 (z - d_0)
    for k in range(d.size):
        if k:  # the sample's own term
            v, left, right = v + 2.0 * (t - d[k]), left + 2.0, right + 2.0
        m = minima[k] = _derivative_root(t, v, left, right)
        if k == d.size - 1:
            break
        if math.isinf(b[k]):  # a free interval: what came before costs its minimum, whatever z is
            t, v, left, right = np.array([m]), np.array([0.0]), 0.0, 0.0
            continue
        below, above = t < m, t > m  # min over |y - z| <= b: split at the zero, shift apart
        t = np.concatenate((t[below] - b[k], [m - b[k], m + b[k]], t[above] + b[k]))
        v = np.concatenate((v[below], [0.0, 0.0], v[above]))
    z = np.empty(d.size)
    z[-1] = minima[-1]
    for k in range(d.size - 2, -1, -1):
        z[k] = min(max(minima[k], z[k + 1] - b[k]), z[k + 1] + b[k])
    return z


def stable_projection(
    x_m: np.ndarray, z_des_m: np.ndarray, material: MaterialLimits, cell_m: float,
    dead_band_m: float = RELAX_DEAD_BAND_M,
) -> np.ndarray:
    """The stable projection (m) of the desired profile ``z_des_m`` on the samples ``x_m`` (m)."""
    x = np.asarray(x_m, dtype=float)
    s = steepest_held_tan(material, cell_m, dead_band_m)
    return project_bounded_steps(z_des_m, s * np.diff(x))
