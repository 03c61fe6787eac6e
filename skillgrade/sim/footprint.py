"""Where the plate is on the grid: the scalar index arithmetic of the sub-step (DESIGN §4 step 1).

``GridSpec``'s own lookups take arrays; these take one position and run several times per physics
sub-step, so they stay plain ``math``. Each clips to the grid: a plate over the wall reads its edge
cells.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose


def column(grid: GridSpec, x_m: float) -> int:
    """The column whose cell holds ``x_m`` (m), clipped to the grid."""
    return min(max(math.floor((x_m - grid.origin_x_m) / grid.cell_m), 0), grid.nx - 1)


def row(grid: GridSpec, y_m: float) -> int:
    """The row whose cell holds ``y_m`` (m), clipped to the grid."""
    return min(max(math.floor((y_m - grid.origin_y_m) / grid.cell_m), 0), grid.ny - 1)


def band(grid: GridSpec, y_m: float, width_m: float) -> slice:
    """``GridSpec.rows_in_band`` for one position: rows whose centres lie within ``width_m`` (m)
    centred on ``y_m`` (m); at least the row of ``y_m`` itself."""
    lo = math.ceil((y_m - width_m / 2 - 1e-12 - grid.origin_y_m) / grid.cell_m - 0.5)
    hi = math.floor((y_m + width_m / 2 + 1e-12 - grid.origin_y_m) / grid.cell_m - 0.5)
    lo, hi = max(lo, 0), min(hi, grid.ny - 1)
    if hi < lo:
        r = row(grid, y_m)
        return slice(r, r + 1)
    return slice(lo, hi + 1)


def tool_window(
    grid: GridSpec, pose: ToolPose, tool: ToolGeometry, ahead_m: float, margin_m: float
) -> tuple[slice, slice]:
    """The block of cells around the plate that its sub-step may change: ``margin_m`` (m) beside
    and behind its footprint, ``ahead_m`` (m) ahead of its front edge (for a yawed plate, of the
    box bounding its rotated footprint)."""
    reach = tool.length_m * max(math.cos(pose.theta_rad), 0.0)
    if pose.psi_rad == 0.0:
        half = tool.width_m / 2 + margin_m
        rows = slice(row(grid, pose.y_m - half), row(grid, pose.y_m + half) + 1)
        cols = slice(column(grid, pose.x_m - margin_m), column(grid, pose.x_m + reach + ahead_m) + 1)
        return rows, cols
    (x_lo, x_hi), (y_lo, y_hi) = footprint_extent(pose, tool.width_m, reach)
    rows = slice(row(grid, y_lo - margin_m), row(grid, y_hi + margin_m) + 1)
    cols = slice(column(grid, x_lo - margin_m), column(grid, x_hi + ahead_m) + 1)
    return rows, cols


def footprint_extent(pose: ToolPose, width_m: float, reach_m: float) -> tuple[tuple[float, float], ...]:
    """``((x_min, x_max), (y_min, y_max))`` (m) of the plate's horizontal footprint, the rectangle
    ``p_control + u (-sin psi, cos psi) + s (cos psi, sin psi)``, ``|u| <= width_m / 2``,
    ``0 <= s <= reach_m`` (m, the plate's length times cos theta)."""
    c, s = math.cos(pose.psi_rad), math.sin(pose.psi_rad)
    half = width_m / 2
    xs = [pose.x_m + u * -s + t * c for u in (-half, half) for t in (0.0, reach_m)]
    ys = [pose.y_m + u * c + t * s for u in (-half, half) for t in (0.0, reach_m)]
    return (min(xs), max(xs)), (min(ys), max(ys))


def swept_half_width_m(width_m: float, reach_m: float, psi_rad: float) -> float:
    """How far (m) the plate's footprint reaches across the track from ``p_control``, on its farther
    side: ``width / 2`` square, ``width / 2 cos psi + reach sin |psi|`` yawed (its trailing corner,
    :func:`footprint_extent`). Outside this band, on either side, lies what the plate never swept."""
    return width_m / 2 * math.cos(psi_rad) + reach_m * math.sin(abs(psi_rad))


def plate_spans(grid: GridSpec, pose: ToolPose, width_m: float, reach_m: float) -> tuple[int, int, np.ndarray, np.ndarray]:
    """The cells under the plate: rows ``r0:r1`` and, per row, its first and last column
    (inclusive), ``(r0, r1, first, last)``.

    Square (``psi_rad == 0``): the rows of :func:`band` and, in each, the columns holding the
    cutting edge (``x_m``) to the front edge (``x_m + reach_m``), the block the sub-step always used.
    Yawed: the rows whose centre line crosses the rotated rectangle of :func:`footprint_extent`
    and, in each, the columns holding the ends of that crossing: the same rule, row by row.
    """
    if pose.psi_rad == 0.0:
        rows = band(grid, pose.y_m, width_m)
        n = rows.stop - rows.start
        first = np.full(n, column(grid, pose.x_m), dtype=np.int64)
        last = np.full(n, column(grid, pose.x_m + reach_m), dtype=np.int64)
        return rows.start, rows.stop, first, last
    return _yawed_spans(
        grid.origin_x_m, grid.origin_y_m, grid.cell_m, grid.nx, grid.ny, pose.x_m, pose.y_m,
        math.cos(pose.psi_rad), math.sin(pose.psi_rad), width_m / 2, max(reach_m, 0.0),
    )


@numba.njit(cache=True)
def _yawed_spans(ox, oy, cell, nx, ny, x0, y0, cos_psi, sin_psi, half_w, reach):
    """:func:`plate_spans` of a yawed plate: each row's crossing of the rectangle is the
    intersection of the band ``0 <= s <= reach`` along the normal and the band ``|u| <= half_w``
    along the edge, both linear in x on the row's centre line."""
    y_lo = min(y0 - half_w * cos_psi, y0 - half_w * cos_psi + reach * sin_psi,
               y0 + half_w * cos_psi, y0 + half_w * cos_psi + reach * sin_psi)
    y_hi = max(y0 - half_w * cos_psi, y0 - half_w * cos_psi + reach * sin_psi,
               y0 + half_w * cos_psi, y0 + half_w * cos_psi + reach * sin_psi)
    r0 = max(int(math.ceil((y_lo - oy) / cell - 0.5)), 0)
    r1 = min(int(math.floor((y_hi - oy) / cell - 0.5)), ny - 1) + 1
    if r1 <= r0:  # narrower than a cell: the row of p_control
        r0 = min(max(int(math.floor((y0 - oy) / cell)), 0), ny - 1)
        r1 = r0 + 1
    first = np.empty(r1 - r0, dtype=np.int64)
    last = np.empty(r1 - r0, dtype=np.int64)
    for i in range(r1 - r0):
        dy = min(max(oy + (r0 + i + 0.5) * cell, y_lo), y_hi) - y0
        # s = (x - x0) cos + dy sin in [0, reach]
        a = x0 - dy * sin_psi / cos_psi
        b = x0 + (reach - dy * sin_psi) / cos_psi
        # u = -(x - x0) sin + dy cos in [-half_w, half_w]
        u_a = x0 + (dy * cos_psi - half_w) / sin_psi
        u_b = x0 + (dy * cos_psi + half_w) / sin_psi
        lo = max(a, min(u_a, u_b))
        hi = min(b, max(u_a, u_b))
        if hi < lo:  # a corner between cell centres: the crossing shrinks to a point
            lo = hi = 0.5 * (lo + hi)
        first[i] = min(max(int(math.floor((lo - ox) / cell)), 0), nx - 1)
        last[i] = min(max(int(math.floor((hi - ox) / cell)), 0), nx - 1)
    return r0, r1, first, last
