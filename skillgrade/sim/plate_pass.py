"""Where material lands ahead of the plate: what it cuts in one physics sub-step (DESIGN §4
step 3) and what its tool releases (issue 7: plastering).

Used by :class:`skillgrade.sim.sandbox.SandBox`: each row's cut volume goes, as loose material,
into the free space just ahead of the plate's contact in that row, never beside or behind the
plate; released material falls just ahead of the front edge; relaxation then shapes the heap's
front and sides. Both are PUSHED material (:mod:`skillgrade.sim.tracer`): the deposit lays each
row's at the row's mean origin (the x its cut came from), released material with origin where it
landed.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.sim.summation import pairwise_sum
from skillgrade.sim.tracer import MOMENT, NO_TAGS, PUSHED
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose


def deposit_ahead(
    intact: np.ndarray,
    loose: np.ndarray,
    rows: slice,
    cols: slice,
    plate_z_m: np.ndarray,
    volume_m: np.ndarray,
    cell_m: float,
    tan_repose: float,
    ahead_m: float,
    tags: np.ndarray | None = None,
    moment_m2: np.ndarray | None = None,
) -> None:
    """:func:`deposit_rows` on a window: ``intact``, ``loose`` (m) are the window's layers, ``rows``,
    ``cols`` the footprint block in it (its last column is the front edge), ``ahead_m`` (m) how far
    past the front edge material may go, within the window. ``tags`` (optional, the window's
    ``(ny, nx, 6)``) gain the deposit as PUSHED of each row's first moment ``moment_m2`` (m^2 x cells)."""
    traced = tags is not None
    n = rows.stop - rows.start
    deposit_rows(
        intact, loose, tags if traced else NO_TAGS, rows.start, rows.stop,
        np.full(n, cols.start, dtype=np.int64), np.full(n, cols.stop - 1, dtype=np.int64), loose.shape[1],
        np.ascontiguousarray(np.broadcast_to(np.asarray(plate_z_m, dtype=float), (n, cols.stop - cols.start))),
        np.asarray(volume_m, dtype=float),
        np.asarray(moment_m2, dtype=float) if traced else np.zeros(len(volume_m)), cell_m, tan_repose,
        np.full(n, int(math.ceil(ahead_m / cell_m)), dtype=np.int64),
    )


@numba.njit(cache=True)
def deposit_rows(
    intact, loose, tags, r0, r1, first, last, window_end, plate_z_m, volume_m, moment_m2, cell_m, tan_repose,
    ahead_cells,
):
    """Put each row's cut volume in the free space ahead of its contact, in place on ``loose``;
    returns the furthest column it laid material in (-1: none).

    Args:
        intact, loose: ``(ny, nx)`` box layers (m), ``loose`` is written.
        tags: ``(ny, nx, 6)`` origin tags (empty: not traced): what is laid down is PUSHED, at the
            row's mean origin ``moment_m2 / volume_m``.
        r0, r1, first, last: the plate's footprint: rows ``r0:r1`` and per row its first and last
            column (inclusive; ``last`` is the front edge's,
            :func:`skillgrade.sim.footprint.plate_spans`).
        window_end: first column material may not reach (the box's wall, or a window's edge).
        plate_z_m: ``(r1 - r0, columns)`` plate underside height (m) per footprint cell, the row's
            ``j``-th being column ``first[i] + j``.
        volume_m: cut volume per footprint row, as a height over one cell (m).
        moment_m2: first moment of each row's cut's origin x (m^2 over one cell).
        cell_m: cell edge (m); tan_repose: tangent of the loose repose angle (-).
        ahead_cells: per row, how many cells past its front edge material may go (int array).

    First the gap under the plate ahead of the last touching cell, then the cells past the plate,
    nearest first, under the heap's envelope (issue 14: the pile at rest): its back face rises from
    the front edge at the repose angle (steeper, the heap would roll over the edge onto the plate)
    and its front falls at the repose angle from the apex that makes the heap hold the row's
    volume (:func:`heap_apex`), so the heap is built at rest and its front never stands steeper
    than the repose angle. What still does not fit (the box's wall) goes to the last cell.
    """
    most = max(int(ahead_cells.max()), 0) if ahead_cells.size else 0
    width = plate_z_m.shape[1] + most
    room = np.empty(width)
    fill = np.empty(width)
    lows = np.empty(max(most, 1))
    traced = tags.shape[0] > 0
    drop = cell_m * tan_repose
    furthest = -1
    for i in range(r1 - r0):
        r = r0 + i
        c0, c1 = first[i], last[i]
        ncol = c1 - c0 + 1
        n_ahead = max(min(window_end - (c1 + 1), ahead_cells[i]), 0)
        total = ncol + n_ahead
        origin = moment_m2[i] / volume_m[i] if volume_m[i] > 0.0 else 0.0
        # The gap under the plate, only ahead of the last column the plate touches in the row.
        touched = -1
        for j in range(ncol):
            if intact[r, c0 + j] + loose[r, c0 + j] >= plate_z_m[i, j] - 1e-9:
                touched = j
        gaps = 0.0
        for j in range(ncol):
            gap = max(plate_z_m[i, j] - (intact[r, c0 + j] + loose[r, c0 + j]), 0.0)
            room[j] = gap if j > touched else 0.0
            gaps += room[j]
        for k in range(n_ahead):
            envelope = plate_z_m[i, ncol - 1] + ((k + 1) - 0.5) * drop
            c = c1 + 1 + k
            h = intact[r, c] + loose[r, c]
            room[ncol + k] = max(envelope - h, 0.0)
            lows[k] = h + k * drop  # where the front line from an apex A reaches this cell's surface
        rest_ahead = volume_m[i] - gaps
        if rest_ahead > 0.0 and n_ahead > 0:
            apex = heap_apex(room[ncol:total], lows[:n_ahead], rest_ahead, drop)
            for k in range(n_ahead):
                room[ncol + k] = min(room[ncol + k], max(apex - lows[k], 0.0))
        # Nearest first: each cell takes what is left of the row's volume after the cells before.
        before = 0.0
        for k in range(total):
            fill[k] = min(max(volume_m[i] - before, 0.0), room[k])
            before += room[k]
            loose[r, c0 + k] += fill[k]
            if fill[k] > 0.0:
                furthest = max(furthest, c0 + k)
            if traced and fill[k] > 0.0:  # PUSHED, at the row's mean origin
                tags[r, c0 + k, PUSHED] += fill[k]
                tags[r, c0 + k, MOMENT + PUSHED] += fill[k] * origin
        rest = max(volume_m[i] - pairwise_sum(fill, 0, total, 1), 0.0)
        loose[r, c0 + total - 1] += rest
        if rest > 0.0:
            furthest = max(furthest, c0 + total - 1)
        if traced and rest > 0.0:
            tags[r, c0 + total - 1, PUSHED] += rest
            tags[r, c0 + total - 1, MOMENT + PUSHED] += rest * origin
    return furthest


#: Bisection steps of :func:`heap_apex`: its bracket shrinks by 2^-40, far below round-off of a
#: heap's height.
APEX_STEPS = 40


@numba.njit(cache=True)
def heap_apex(caps, lows, volume_m, drop_m):
    """The lowest apex ``A`` (m) whose front line ``A - k drop_m`` holds ``volume_m`` (m x cells)
    over the cells ahead: each cell ``k`` takes ``min(caps[k], max(A - lows[k], 0))``; ``inf`` if
    even the back envelope (``caps``) cannot hold it. ``lows[k]`` is the cell's surface plus
    ``k drop_m``. Bisection between the lowest line that touches a free cell and one high enough,
    over the cells the high line reaches."""
    n = caps.size
    full = 0.0
    lo = np.inf
    for k in range(n):
        if caps[k] > 0.0:
            full += caps[k]
            lo = min(lo, lows[k])
    if not full > volume_m:
        return np.inf
    # A heap on flat ground holding the volume under a line falling drop_m per cell rises
    # sqrt(2 V drop); the back envelope only makes it need more: double until it holds.
    step = math.sqrt(2.0 * volume_m * drop_m) + drop_m
    hi = lo + step
    while _held(caps, lows, hi) < volume_m:
        step *= 2.0
        hi = lo + step
    # Only the free cells the high line reaches can hold anything below it: bisect over those.
    n_near = 0
    near_caps, near_lows = np.empty(n), np.empty(n)
    for k in range(n):
        if caps[k] > 0.0 and lows[k] < hi:
            near_caps[n_near], near_lows[n_near] = caps[k], lows[k]
            n_near += 1
    near_caps, near_lows = near_caps[:n_near], near_lows[:n_near]
    for _ in range(APEX_STEPS):
        mid = 0.5 * (lo + hi)
        if _held(near_caps, near_lows, mid) < volume_m:
            lo = mid
        else:
            hi = mid
    return hi


@numba.njit(cache=True)
def _held(caps, lows, apex):
    """What the cells hold (m x cells) under the front line from ``apex`` (m)."""
    total = 0.0
    for k in range(caps.size):
        if lows[k] >= apex:
            continue
        total += min(caps[k], apex - lows[k])
    return total


def release_ahead(
    loose: np.ndarray, grid: GridSpec, pose: ToolPose, tool: ToolGeometry, volume_m3: float,
    tags: np.ndarray | None = None,
) -> None:
    """Add ``volume_m3`` (m^3) of loose material (``(ny, nx)`` thickness, m, in place) evenly over
    the plate's width in the column just ahead of its front edge, where the plate will spread it.
    ``tags`` (optional ``(ny, nx, 6)``) gain it as PUSHED with origin where it landed (the
    dispenser's material has no earlier place in the box)."""
    front = pose.x_m + tool.length_m * math.cos(min(max(pose.theta_rad, 0.0), math.pi / 2))
    col = min(max(math.floor((front - grid.origin_x_m) / grid.cell_m) + 1, 0), grid.nx - 1)
    rows = grid.rows_in_band(pose.y_m, tool.width_m)
    dz = volume_m3 / (loose[rows, col].size * grid.cell_area_m2)
    loose[rows, col] += dz
    if tags is not None:
        tags[rows, col, PUSHED] += dz
        tags[rows, col, MOMENT + PUSHED] += dz * float(grid.x_centres_m[col])
