"""Intact-face failure on a height map (DESIGN §4 step 4).

Intact material turns loose where it stands above the repose line from a neighbour and its face is
higher than the stable height of a cohesive slope (Culmann's planar wedge, e.g. Terzaghi,
*Theoretical Soil Mechanics*, 1943):

    H_c(i) = 4 c sin(i) cos(phi) / (gamma (1 - cos(i - phi))),

which for a vertical face (i = 90 deg) is ``(4 c / gamma) tan(45 deg + phi/2)``. Dry sand (c = 0)
holds no face steeper than the repose angle (the formula lives in
:mod:`skillgrade.world_model.slope_stability`, shared with the feasibility plan). The face height is measured from the cell down its
steep descent to the toe; loose flow (:mod:`skillgrade.sim.loose_flow`) then carries the failed
material away. What fails is tagged FAILED with the failing cell's x (:mod:`skillgrade.sim.tracer`:
the collapses of paper Sec. V-B, Fig. 8c, are read from where it goes).

The kernels reproduce the NumPy code they replaced bit for bit (the oracle is
``tests/sim/reference/intact_failure_ref.py``).
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from numba import boolean, float32, float64, int64, void

from skillgrade.sim.loose_flow import F1 as _F1
from skillgrade.sim.loose_flow import F2 as _F2
from skillgrade.sim.loose_flow import F3 as _F3
from skillgrade.sim.loose_flow import SQRT2 as _SQRT2
from skillgrade.sim.tracer import FAILED, MOMENT, NO_TAGS, NO_X
from skillgrade.world_model.slope_stability import culmann_stable_height_m

_B2 = boolean[:, :]
_NO_MASK = np.zeros((0, 0), dtype=np.bool_)  # "every cell movable"

__all__ = ["culmann_stable_height_m", "fail_intact"]


@functools.lru_cache(maxsize=16)
def _vertical_face_height_m(cohesion_pa: float, phi_rad: float, unit_weight_n_m3: float) -> float:
    """Culmann's H_c (m) of a vertical face: the highest face any slope of the material holds."""
    return float(culmann_stable_height_m(np.array([math.pi / 2]), cohesion_pa, phi_rad, unit_weight_n_m3)[0])


@numba.njit(cache=True)
def _neighbour_distance(dy, dx, cell_m):
    """Distance (m) to the neighbour ``(dy, dx)`` of the 8-neighbourhood."""
    return (_SQRT2 if dy != 0 and dx != 0 else 1.0) * cell_m


@numba.njit(int64(_F2, _F2, _B2, float64, float64, float64, _F2, _F2, _B2), cache=True)
def _repose_candidates(intact, loose, movable, cell_m, tan_repose, tol_m, h, cap, candidate):
    """Fill ``h`` with the surface (m), ``cap`` with the lowest repose line over each cell from any
    neighbour's surface (m; inf without neighbours: cells outside the array are walls), and
    ``candidate`` with the cells whose intact top stands more than ``tol_m`` above it (and are
    ``movable``; empty mask: all are); returns how many."""
    ny, nx = intact.shape
    masked = movable.shape[0] > 0
    for r in range(ny):
        for c in range(nx):
            h[r, c] = intact[r, c] + loose[r, c]
    n = 0
    for r in range(ny):
        for c in range(nx):
            lowest = np.inf
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    rn, cn = r + dy, c + dx
                    if (dy == 0 and dx == 0) or rn < 0 or rn >= ny or cn < 0 or cn >= nx:
                        continue
                    lowest = min(lowest, h[rn, cn] + _neighbour_distance(dy, dx, cell_m) * tan_repose)
            cap[r, c] = lowest
            fails = intact[r, c] > lowest + tol_m and (not masked or movable[r, c])
            candidate[r, c] = fails
            n += fails
    return n


@numba.njit(float64[:](_F2, _F2, int64[:], int64[:], float64), cache=True)
def _steepest(intact, h, rows, cols, cell_m):
    """Steepest gradient (-) from the intact top of cells ``(rows, cols)`` down to a neighbour's
    surface ``h`` (m); -inf without neighbours."""
    ny, nx = h.shape
    steep = np.full(rows.size, -np.inf)
    for k in range(rows.size):
        r, c = rows[k], cols[k]
        for dy in range(-1, 2):
            for dx in range(-1, 2):
                rn, cn = r + dy, c + dx
                if (dy == 0 and dx == 0) or rn < 0 or rn >= ny or cn < 0 or cn >= nx:
                    continue
                steep[k] = max(steep[k], (intact[r, c] - h[rn, cn]) / _neighbour_distance(dy, dx, cell_m))
    return steep


@numba.njit(void(float32[:], int64, float32[:]), cache=True)
def _running_min(src, k, dst):
    """``dst[i] = min(src[i-k : i+k+1])`` with the ends replicated (exact: van Herk / Gil-Werman,
    block prefix and suffix minima over the padded line)."""
    n = src.size
    w = 2 * k + 1
    m = (n + 2 * k + w - 1) // w * w
    pad = np.empty(m, np.float32)
    for j in range(m):
        pad[j] = src[min(max(j - k, 0), n - 1)]
    prefix = np.empty(m, np.float32)
    suffix = np.empty(m, np.float32)
    for b in range(0, m, w):
        prefix[b] = pad[b]
        for j in range(b + 1, b + w):
            prefix[j] = min(prefix[j - 1], pad[j])
        suffix[b + w - 1] = pad[b + w - 1]
        for j in range(b + w - 2, b - 1, -1):
            suffix[j] = min(suffix[j + 1], pad[j])
    for i in range(n):
        dst[i] = min(suffix[i], prefix[i + w - 1])


@numba.njit(float32[:, :](_F2, int64), cache=True)
def _lowest_within(h, k):
    """Lowest surface (m, float32) within ``k`` cells (Chebyshev) of each cell: the float32 erosion
    with a ``(2k+1)^2`` window and replicated borders that the cohesive check used (a minimum is
    separable and exact, so rows then columns give the same)."""
    ny, nx = h.shape
    rows = np.empty((ny, nx), np.float32)
    line, out = np.empty(nx, np.float32), np.empty(nx, np.float32)
    for r in range(ny):
        for c in range(nx):
            line[c] = np.float32(h[r, c])
        _running_min(line, k, out)
        for c in range(nx):
            rows[r, c] = out[c]
    lowest = np.empty((ny, nx), np.float32)
    line, out = np.empty(ny, np.float32), np.empty(ny, np.float32)
    for c in range(nx):
        for r in range(ny):
            line[r] = rows[r, c]
        _running_min(line, k, out)
        for r in range(ny):
            lowest[r, c] = out[r]
    return lowest


@numba.njit(float64[:, :](_F2, float64, float64, int64), cache=True)
def _toe_heights_m(h, cell_m, tan_repose, iters):
    """Surface (m) at the toe of each cell's steep descent: the lowest surface reachable by at most
    ``iters`` steps to neighbours lower than the repose drop (Jacobi iteration, stopped early when
    nothing changes; cells outside the array are walls)."""
    ny, nx = h.shape
    down = np.zeros((ny, nx), np.uint8)  # bit per neighbour: steep descent towards it
    for r in range(ny):
        for c in range(nx):
            bit = 0
            for dy in range(-1, 2):
                for dx in range(-1, 2):
                    if dy == 0 and dx == 0:
                        continue
                    rn, cn = r + dy, c + dx
                    if 0 <= rn < ny and 0 <= cn < nx:
                        if h[r, c] - h[rn, cn] > _neighbour_distance(dy, dx, cell_m) * tan_repose:
                            down[r, c] |= np.uint8(1 << bit)
                    bit += 1
    toe = h.copy()
    new = np.empty((ny, nx))
    for _ in range(iters):
        changed = False
        for r in range(ny):
            for c in range(nx):
                low = toe[r, c]
                bits = down[r, c]
                if bits:
                    bit = 0
                    for dy in range(-1, 2):
                        for dx in range(-1, 2):
                            if dy == 0 and dx == 0:
                                continue
                            if bits & (1 << bit):
                                low = min(low, toe[r + dy, c + dx])
                            bit += 1
                new[r, c] = low
                changed |= low != toe[r, c]
        if not changed:
            break
        toe, new = new, toe
    return toe


@numba.njit(int64(_F2, _F2, int64[:], int64[:], float64[:], float64, float64, int64, _B2), cache=True)
def _cohesive_fails(intact, h, rows, cols, h_c, cell_m, tan_repose, iters, candidate):
    """Keep as ``candidate`` only the cells ``(rows, cols)`` whose face, down the steep descent to the
    toe (at most ``iters`` cells), exceeds their Culmann height ``h_c`` (m); returns how many.

    A cheap necessary condition first: the toe is no lower than the lowest surface within ``iters``
    cells (float32, with a 1 um allowance for the rounding); the toes are then traced on the
    bounding box of the survivors grown by ``iters``, where they can reach."""
    ny, nx = h.shape
    lowest = _lowest_within(h, iters)
    r0, r1, c0, c1 = ny, -1, nx, -1
    for k in range(rows.size):
        r, c = rows[k], cols[k]
        keep = intact[r, c] - np.float64(lowest[r, c]) + 1e-6 > h_c[k]
        candidate[r, c] = keep
        if keep:
            r0, r1, c0, c1 = min(r0, r), max(r1, r), min(c0, c), max(c1, c)
    if r1 < 0:
        return 0
    sr, sc = max(r0 - iters, 0), max(c0 - iters, 0)
    toe = _toe_heights_m(h[sr : r1 + iters + 1, sc : c1 + iters + 1], cell_m, tan_repose, iters)
    n = 0
    for k in range(rows.size):
        r, c = rows[k], cols[k]
        if candidate[r, c]:
            keep = intact[r, c] - toe[r - sr, c - sc] > h_c[k]
            candidate[r, c] = keep
            n += keep
    return n


@numba.njit(void(_F2, _F2, _F2, _B2, _F2, _F3, _F1), cache=True)
def _convert(intact, loose, cap, candidate, converted, tags, x):
    """Turn the intact material of the candidates above their repose line ``cap`` loose (m), tagged
    FAILED at the column's ``x`` (m) in ``tags`` (empty: not traced)."""
    ny, nx = intact.shape
    traced = tags.shape[0] > 0
    for r in range(ny):
        for c in range(nx):
            if candidate[r, c]:
                t = min(max(intact[r, c] - max(cap[r, c], 0.0), 0.0), intact[r, c])
                converted[r, c] = t
                intact[r, c] -= t
                loose[r, c] += t
                if traced:
                    tags[r, c, FAILED] += t
                    tags[r, c, MOMENT + FAILED] += t * x[c]


def fail_intact(
    intact: np.ndarray,
    loose: np.ndarray,
    cell_m: float,
    tan_repose: float,
    cohesion_pa: float,
    phi_rad: float,
    unit_weight_n_m3: float,
    movable: np.ndarray | None = None,
    tol_m: float = 1e-6,
    tags: np.ndarray | None = None,
    x_m: np.ndarray | None = None,
) -> np.ndarray:
    """Turn unstable intact material into loose, in place; returns the converted thickness per cell (m).

    A cell fails where its intact top stands more than ``tol_m`` above the repose line from some
    neighbour's surface AND (cohesive material) its face, measured down the steep descent to the
    toe, is higher than Culmann's ``H_c`` at the cell's steepest slope. The intact material above
    that repose line becomes loose in the same cell; loose flow then carries it away. Cells outside
    the array count as walls (never lower). ``tags`` (optional ``(ny, nx, 6)``, may be a view,
    :mod:`skillgrade.sim.tracer`) gain the converted thickness as FAILED at ``x_m`` (m, per column).
    """
    ny, nx = intact.shape
    converted = np.zeros((ny, nx))
    if ny < 1 or nx < 1:
        return converted
    h, cap, candidate = np.empty((ny, nx)), np.empty((ny, nx)), np.empty((ny, nx), dtype=bool)
    mask = _NO_MASK if movable is None else np.asarray(movable, dtype=bool)
    cell_m, tan_repose = float(cell_m), float(tan_repose)
    if not _repose_candidates(intact, loose, mask, cell_m, tan_repose, float(tol_m), h, cap, candidate):
        return converted
    if cohesion_pa > 0:
        h_max_face = _vertical_face_height_m(cohesion_pa, phi_rad, unit_weight_n_m3)
        iters = int(min(200, math.ceil(h_max_face / (cell_m * tan_repose)) + 2))
        rows, cols = np.nonzero(candidate)
        rows, cols = rows.astype(np.int64), cols.astype(np.int64)
        # numpy's arctan (SIMD) differs from libm's in the last bit now and then: H_c is computed
        # by numpy as before, between the kernels.
        steep = _steepest(intact, h, rows, cols, cell_m)
        h_c = culmann_stable_height_m(np.arctan(steep), cohesion_pa, phi_rad, unit_weight_n_m3)
        if not _cohesive_fails(intact, h, rows, cols, h_c, cell_m, tan_repose, iters, candidate):
            return converted
    tags, x_m = (NO_TAGS, NO_X) if tags is None else (tags, np.asarray(x_m, dtype=float))
    _convert(intact, loose, cap, candidate, converted, tags, x_m)
    return converted

