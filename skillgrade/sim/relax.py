"""Granular relaxation on a height map: loose avalanching and intact-face failure (DESIGN §4 step 4).

The material is two layers per cell: ``intact`` (the top of undisturbed material, m above the box
floor) and ``loose`` (thickness of disturbed material on it, m). Only loose material flows.

Loose flow: a neighbouring pair (8-neighbourhood, distance ``dx`` or ``sqrt(2) dx``) whose surface
difference exceeds ``distance * tan(repose)`` exchanges half the excess, which puts the pair exactly
at the repose angle; the flow is limited to the loose material of the higher cell. The pairs are
coloured so that each cell is in at most one pair per sub-sweep (4 directions x 2 parities), which
makes every exchange exact (no overshoot) and conserves mass to round-off; the sub-sweep order is
shuffled each sweep from a seeded generator so no direction is favoured (no drift). A pair whose
excess is below ``tol_m`` does not exchange, so a converged state is a fixed point: relaxing it again
changes nothing.

Intact failure: intact material turns loose where it stands above the repose line from a neighbour
and its face is higher than the stable height of a cohesive slope (Culmann's planar wedge, e.g.
Terzaghi, *Theoretical Soil Mechanics*, 1943):

    H_c(i) = 4 c sin(i) cos(phi) / (gamma (1 - cos(i - phi))),

which for a vertical face (i = 90 deg) is ``(4 c / gamma) tan(45 deg + phi/2)``. Dry sand (c = 0)
holds no face steeper than the repose angle. The face height is measured from the cell down its
steep descent to the toe.

The hot loops are numba kernels in plain loops (issue 12); they do the same floating-point
operations in the same order as the numpy code they replaced (kept as the test oracle in
``tests/sim/reference/relax_ref.py``), so their results are bit for bit the same.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from numba import boolean, float32, float64, int64, uint8, void

_SQRT2 = math.sqrt(2.0)

_F2 = float64[:, :]  # 2-D float64, any layout (the tool window is a strided view of the box)
_B2 = boolean[:, :]
_NO_MASK = np.zeros((0, 0), dtype=np.bool_)  # "every cell movable"


# ---------------------------------------------------------------------------------- loose flow
@numba.njit(numba.types.UniTuple(int64, 8)(int64, int64, int64), cache=True)
def _sub_sweep_geometry(code, ny, nx):
    """Pairs (r, c) & (r + dr, c + dc) of sub-sweep ``code`` = direction*2 + parity, as
    ``[r_start, r_stop, r_step, c_start, c_stop, c_step, dr, dc]``: +x pairs with c of the parity,
    +y pairs with r of the parity, +x+y pairs with c of the parity, -x+y pairs with c of the other
    parity (odd c for parity 0, even c >= 2 for parity 1)."""
    k, p = code // 2, code % 2
    if k == 0:
        return 0, ny, 1, p, nx - 1, 2, 0, 1
    if k == 1:
        return p, ny - 1, 2, 0, nx, 1, 1, 0
    if k == 2:
        return 0, ny - 1, 1, p, nx - 1, 2, 1, 1
    return 0, ny - 1, 1, 1 + p, nx, 2, 1, -1


@numba.njit(float64(int64, float64, float64), cache=True)
def _repose_drop_m(code, cell_m, tan_repose):
    """Surface difference (m) of a pair of sub-sweep ``code`` at the repose angle: ``(dist * dx) * tan``."""
    dist = _SQRT2 if code // 2 >= 2 else 1.0
    return dist * cell_m * tan_repose


@numba.njit(cache=True)
def _pair_flow_m(ha, hb, la, lb, drop, tol_m):
    """Loose thickness (m) moving from b to a (negative: a to b) of a pair with surfaces ``ha``,
    ``hb`` and loose layers ``la``, ``lb``: half the excess over the repose drop, within the loose
    layer of the giving cell; 0 inside the dead band ``tol_m``."""
    diff = ha - hb
    e = abs(diff) - drop
    if not e > tol_m:  # dead band: a converged state is a fixed point
        return 0.0
    t = min(math.copysign(e * 0.5, diff), la)  # a -> b within a's loose layer
    return min(-t, lb)  # b -> a within b's


@numba.njit(cache=True)
def _row_span(loose, h, fixed, masked, ra, rb, dc, c_from, c_to, step, drop, tol_m):
    """The pairs ``(ra, c) & (rb, c + dc)`` for ``c`` in ``range(c_from, c_to, step)`` (``c_from``
    of the sub-sweep's parity), but those with a ``fixed`` cell; whether any exchanged."""
    moved = False
    ca = c_from
    while ca < c_to:
        cb = ca + dc
        if not (masked and (fixed[ra, ca] or fixed[rb, cb])):
            t = _pair_flow_m(h[ra, ca], h[rb, cb], loose[ra, ca], loose[rb, cb], drop, tol_m)
            if t != 0.0:
                moved = True
                loose[ra, ca] += t
                loose[rb, cb] -= t
                h[ra, ca] += t
                h[rb, cb] -= t
        ca += step
    return moved


@numba.njit(cache=True)
def _aligned(c, first, step):
    """The first column >= ``c`` of the parity of ``first`` (step 2), or ``c`` (step 1)."""
    return c + ((first - c) & 1) if step == 2 else c


@numba.njit(
    boolean(_F2, _F2, _F2, _B2, int64[:], float64, float64, float64, int64, int64, int64, int64), cache=True
)
def _sweep(intact, loose, h, fixed, order, cell_m, tan_repose, tol_m, held_r0, held_r1, held_c0, held_c1):
    """One sweep of loose flow over the whole array, in place on ``loose``; whether anything moved.
    ``fixed`` (empty: none) marks cells that do not exchange, as does the held block."""
    ny, nx = intact.shape
    masked = fixed.shape[0] > 0
    for r in range(ny):
        for c in range(nx):
            h[r, c] = intact[r, c] + loose[r, c]  # kept in step with the loose layer below
    moved = False
    for code in order:
        g = _sub_sweep_geometry(code, ny, nx)
        step, dr, dc = g[5], g[6], g[7]
        drop = _repose_drop_m(code, cell_m, tan_repose)
        for ra in range(g[0], g[1], g[2]):
            rb = ra + dr
            # Pairs with a held cell (first cell held, or its partner) are one span of columns
            # (|dc| <= 1): cut it out of the row.
            a_held = held_r0 <= ra < held_r1 and held_c0 < held_c1
            b_held = held_r0 <= rb < held_r1 and held_c0 < held_c1
            skip0 = min(held_c0 if a_held else nx, held_c0 - dc if b_held else nx)
            skip1 = max(held_c1 if a_held else 0, held_c1 - dc if b_held else 0)
            if skip0 >= skip1:
                skip0 = skip1 = g[4]
            moved |= _row_span(loose, h, fixed, masked, ra, rb, dc, g[3], min(skip0, g[4]), step, drop, tol_m)
            if skip1 < g[4]:
                start = _aligned(max(skip1, g[3]), g[3], step)
                moved |= _row_span(loose, h, fixed, masked, ra, rb, dc, start, g[4], step, drop, tol_m)
    return moved


@numba.njit(_B2(), cache=True)
def _no_mask():
    """An empty mask: every cell movable."""
    return np.zeros((0, 0), dtype=np.bool_)


@numba.njit(
    boolean(_F2, _F2, _F2, int64[:], float64, float64, float64, int64, int64, int64, int64), cache=True
)
def sweep_window(intact, loose, h, order, cell_m, tan_repose, tol_m, held_r0, held_r1, held_c0, held_c1):
    """One sweep of loose flow over a window, in place on ``loose``; whether anything moved.

    An njit kernel for the sandbox's own kernels. ``intact``, ``loose``: ``(ny, nx)`` layers (m),
    may be strided views; ``h``: scratch of at least ``(ny, nx)`` for the surface; ``order``: the 8
    sub-sweep codes; the held block ``[held_r0, held_r1) x [held_c0, held_c1)`` (window indices,
    empty if either range is) does not exchange (the plate's footprint).
    """
    ny, nx = intact.shape
    return _sweep(
        intact, loose, h[:ny, :nx], _no_mask(), order, cell_m, tan_repose, tol_m,
        held_r0, held_r1, held_c0, held_c1,
    )


def relax_loose_sweep(
    intact: np.ndarray,
    loose: np.ndarray,
    cell_m: float,
    tan_repose: float,
    order: np.ndarray,
    movable: np.ndarray | None = None,
    tol_m: float = 1e-6,
    held: tuple[slice, slice] | None = None,
) -> None:
    """One sweep of loose flow, in place on ``loose``.

    Args:
        intact, loose: ``(ny, nx)`` layer arrays (m), may be views into bigger arrays.
        cell_m: cell edge (m); tan_repose: tangent of the loose repose angle (-).
        order: permutation of ``range(8)`` giving the sub-sweep order (direction*2 + parity).
        movable: optional bool mask; pairs touching a False cell do not exchange (e.g. under the tool).
        tol_m: dead band (m): excesses below it are left alone.
        held: optional block ``(rows, cols)`` of cells that do not exchange, as ``movable`` False
            there (the plate's footprint; a block is cheaper than a mask). Slices with steps of 1.
    """
    ny, nx = intact.shape
    if ny < 1 or nx < 1:
        return
    r0, r1, c0, c1 = _block_bounds(held, ny, nx)
    fixed = _NO_MASK if movable is None else ~np.asarray(movable, dtype=bool)
    _sweep(
        intact, loose, np.empty((ny, nx)), fixed, np.asarray(order, dtype=np.int64),
        float(cell_m), float(tan_repose), float(tol_m), r0, r1, c0, c1,
    )


def _block_bounds(block: tuple[slice, slice] | None, ny: int, nx: int) -> tuple[int, int, int, int]:
    """``(r0, r1, c0, c1)`` of a block of slices (steps of 1) of an ``(ny, nx)`` array; empty if None."""
    if block is None:
        return 0, 0, 0, 0
    r0, r1, _ = block[0].indices(ny)
    c0, c1, _ = block[1].indices(nx)
    return r0, r1, c0, c1


# ------------------------------------------------------------------------------ intact failure
def culmann_stable_height_m(
    slope_rad: np.ndarray, cohesion_pa: float, phi_rad: float, unit_weight_n_m3: float
) -> np.ndarray:
    """Culmann's critical height (m) of a planar slope at ``slope_rad`` (rad); inf at or below phi."""
    i = np.asarray(slope_rad, dtype=float)
    denom = unit_weight_n_m3 * (1.0 - np.cos(i - phi_rad))
    with np.errstate(divide="ignore", invalid="ignore"):
        h = 4.0 * cohesion_pa * np.sin(i) * math.cos(phi_rad) / denom
    return np.where(i > phi_rad + 1e-9, h, np.inf)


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


@numba.njit(void(_F2, _F2, _F2, _B2, _F2), cache=True)
def _convert(intact, loose, cap, candidate, converted):
    """Turn the intact material of the candidates above their repose line ``cap`` loose (m)."""
    ny, nx = intact.shape
    for r in range(ny):
        for c in range(nx):
            if candidate[r, c]:
                t = min(max(intact[r, c] - max(cap[r, c], 0.0), 0.0), intact[r, c])
                converted[r, c] = t
                intact[r, c] -= t
                loose[r, c] += t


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
) -> np.ndarray:
    """Turn unstable intact material into loose, in place; returns the converted thickness per cell (m).

    A cell fails where its intact top stands more than ``tol_m`` above the repose line from some
    neighbour's surface AND (cohesive material) its face, measured down the steep descent to the
    toe, is higher than Culmann's ``H_c`` at the cell's steepest slope. The intact material above
    that repose line becomes loose in the same cell; loose flow then carries it away. Cells outside
    the array count as walls (never lower).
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
    _convert(intact, loose, cap, candidate, converted)
    return converted


# ------------------------------------------------------------------------- relaxation to rest
#: Tiles of 16 x 16 cells: the relaxation to rest skips the pairs of a tile known at rest (8x8 and
#: 8x32 tiles ran as fast on the bench pass: the exchanges, not the evaluations, take the time).
_ROW_SHIFT = _COL_SHIFT = 4
_TILE_ROWS, _TILE_COLS = 1 << _ROW_SHIFT, 1 << _COL_SHIFT
_COL_MASK = _TILE_COLS - 1
_ALL_CODES = 0xFF  # every sub-sweep's bit


@numba.njit(cache=True, inline="always")
def _disturb(dirty, r, c, nx):
    """Cell ``(r, c)`` changed: every pair it is in may exchange again. A pair belongs to the tile
    of its first cell, which is the cell itself or its neighbour left (same row), above, or
    diagonally above."""
    tr, tc = r >> _ROW_SHIFT, c >> _COL_SHIFT
    left = c > 0 and c & _COL_MASK == 0
    dirty[tr, tc] = _ALL_CODES
    if left:
        dirty[tr, tc - 1] = _ALL_CODES
    if r > 0:
        tu = (r - 1) >> _ROW_SHIFT
        dirty[tu, tc] = _ALL_CODES
        if left:
            dirty[tu, tc - 1] = _ALL_CODES
        if c + 1 < nx and c & _COL_MASK == _COL_MASK:
            dirty[tu, tc + 1] = _ALL_CODES


@numba.njit(
    int64(
        float64[:, ::1], float64[:, ::1], float64[:, ::1], uint8[:, ::1], int64[:, ::1], int64[:, ::1],
        float64[::1], int64[::1], int64, int64[::1], float64, float64, float64, int64[::1],
    ),
    cache=True,
)
def _rest_sweep(intact, loose, h, dirty, stamp, touched, before, order, sweep, win, cell_m, tan_repose, tol_m, changed):
    """One sweep of loose flow on the window ``win = [r0, r1, c0, c1]`` of the whole arrays, exactly
    as :func:`relax_loose_sweep` on that window, skipping the tiles known at rest.

    Invariants between sweeps: ``h`` is ``intact + loose`` (m); a tile's bit ``direction*2 + parity``
    in ``dirty`` (parity of the whole arrays) is clear only if every pair of that sub-sweep in the
    tile was evaluated on the current values and did not exchange (so evaluating it again is a
    no-op). ``stamp``, ``touched``, ``before``:
    the cells this sweep changed (first change: its number), as (row, column), and their loose
    layer before (m).
    Writes the bounding box of the cells whose loose layer changed to ``changed``; returns how many.
    """
    ny, nx = loose.shape
    wr0, wr1, wc0, wc1 = win[0], win[1], win[2], win[3]
    n_touched = 0
    run_start, run_stop = np.empty(dirty.shape[1], np.int64), np.empty(dirty.shape[1], np.int64)
    for code in order:
        # The parities are the window's: as pairs of the whole arrays, the sub-sweep is the one
        # whose first cells have the parity shifted by the window's origin.
        k = code // 2
        shift = wr0 if k == 1 else wc0
        pairs = 2 * k + (code + shift) % 2
        g = _sub_sweep_geometry(pairs, ny, nx)
        dr, dc = g[6], g[7]
        bit = np.uint8(1 << pairs)
        drop = _repose_drop_m(code, cell_m, tan_repose)
        # Pair starts inside the window with their partner inside it too.
        lo_r, hi_r = wr0, wr1 - dr
        lo_c, hi_c = max(wc0, wc0 - dc), min(wc1, wc1 - dc)
        for tr in range(wr0 >> _ROW_SHIFT, ((wr1 - 1) >> _ROW_SHIFT) + 1):
            # The tile row's pair starts (with a partner in the arrays) and those the window holds.
            ra0, ra1 = max(tr * _TILE_ROWS, g[0]), min(tr * _TILE_ROWS + _TILE_ROWS, g[1])
            ea0, ea1 = max(ra0, lo_r), min(ra1, hi_r)
            rows_held = ea0 <= ra0 and ea1 >= ra1
            # Columns of the dirty tiles of the row, merged into runs; a tile whose pairs the window
            # holds all is clean once they are evaluated (an exchange dirties it again).
            n_runs = 0
            for tc in range(wc0 >> _COL_SHIFT, ((wc1 - 1) >> _COL_SHIFT) + 1):
                if not dirty[tr, tc] & bit:
                    continue
                ca0, ca1 = max(tc * _TILE_COLS, g[3]), min(tc * _TILE_COLS + _TILE_COLS, g[4])
                eb0, eb1 = max(ca0, lo_c), min(ca1, hi_c)
                if ra0 >= ra1 or ca0 >= ca1 or (rows_held and eb0 <= ca0 and eb1 >= ca1):
                    dirty[tr, tc] &= ~bit
                if eb0 >= eb1:
                    continue
                if n_runs > 0 and run_stop[n_runs - 1] == eb0:
                    run_stop[n_runs - 1] = eb1
                else:
                    run_start[n_runs], run_stop[n_runs] = eb0, eb1
                    n_runs += 1
            if n_runs == 0:
                continue
            ra = _aligned(ea0, g[0], g[2])
            while ra < ea1:
                rb = ra + dr
                for j in range(n_runs):
                    ca = _aligned(run_start[j], g[3], g[5])
                    while ca < run_stop[j]:
                        cb = ca + dc
                        t = _pair_flow_m(h[ra, ca], h[rb, cb], loose[ra, ca], loose[rb, cb], drop, tol_m)
                        if t != 0.0:
                            # Written out rather than a helper: a call taking these arrays costs
                            # reference counting, which tripled the sweep's time.
                            if stamp[ra, ca] != sweep:
                                stamp[ra, ca] = sweep
                                touched[n_touched, 0], touched[n_touched, 1] = ra, ca
                                before[n_touched] = loose[ra, ca]
                                n_touched += 1
                            if stamp[rb, cb] != sweep:
                                stamp[rb, cb] = sweep
                                touched[n_touched, 0], touched[n_touched, 1] = rb, cb
                                before[n_touched] = loose[rb, cb]
                                n_touched += 1
                            _disturb(dirty, ra, ca, nx)
                            _disturb(dirty, rb, cb, nx)
                            loose[ra, ca] += t
                            loose[rb, cb] -= t
                            h[ra, ca] += t
                            h[rb, cb] -= t
                        ca += g[5]
                ra += g[2]
    # The next sweep starts from intact + loose, which may differ in the last bit from the surface
    # kept in step above: where it does, the pairs were evaluated on other values.
    changed[0], changed[1], changed[2], changed[3] = ny, -1, nx, -1
    n_changed = 0
    for k in range(n_touched):
        r, c = touched[k, 0], touched[k, 1]
        fresh = intact[r, c] + loose[r, c]
        if fresh != h[r, c]:
            h[r, c] = fresh
            _disturb(dirty, r, c, nx)
        if loose[r, c] != before[k]:
            n_changed += 1
            changed[0], changed[1] = min(changed[0], r), max(changed[1], r + 1)
            changed[2], changed[3] = min(changed[2], c), max(changed[3], c + 1)
    return n_changed


@numba.njit(void(float64[:, ::1], float64[:, ::1], float64[:, ::1], uint8[:, ::1], _F2, int64, int64), cache=True)
def _refresh_failed(intact, loose, h, dirty, converted, r0, c0):
    """Intact material turned loose in the window at ``(r0, c0)`` (``converted``, m): refresh the
    surface there and mark its pairs as possibly unstable."""
    for r in range(converted.shape[0]):
        for c in range(converted.shape[1]):
            if converted[r, c] > 0:
                h[r0 + r, c0 + c] = intact[r0 + r, c0 + c] + loose[r0 + r, c0 + c]
                _disturb(dirty, r0 + r, c0 + c, intact.shape[1])


def _changed_box(mask: np.ndarray, at: tuple[int, int, int, int]) -> tuple[int, int, int, int] | None:
    """Bounding box (r0, r1, c0, c1) in box indices of the True cells of ``mask`` placed at ``at``."""
    rows = np.flatnonzero(mask.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(mask.any(axis=0))
    return (at[0] + int(rows[0]), at[0] + int(rows[-1]) + 1, at[2] + int(cols[0]), at[2] + int(cols[-1]) + 1)


def _union(a: tuple, b: tuple) -> tuple:
    return (min(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), max(a[3], b[3]))


def _grow(b: tuple, k: int, limit: tuple) -> tuple:
    return (max(b[0] - k, limit[0]), min(b[1] + k, limit[1]), max(b[2] - k, limit[2]), min(b[3] + k, limit[3]))


def relax_to_rest(
    intact: np.ndarray,
    loose: np.ndarray,
    failed: np.ndarray,
    cell_m: float,
    tan_repose: float,
    cohesion_pa: float,
    phi_rad: float,
    unit_weight_n_m3: float,
    order,
    tol_m: float,
    region: tuple[slice, slice] | None = None,
    max_sweeps: int = 20000,
) -> int:
    """Loose flow and intact failure, in place, until nothing moves (or ``max_sweeps``); sweeps used.

    ``failed`` accumulates the intact thickness turned loose (m); ``order()`` gives each sweep's
    shuffled sub-sweep order. The first sweep covers ``region`` (default: everything); later sweeps
    cover only the bounding box of the cells that changed in the previous one, plus one cell: a
    pair neither of whose cells changed cannot have become unstable, so the fixed point is the same.
    Within that box, tiles of pairs evaluated since their cells last changed are skipped (evaluating
    them again would move nothing), which leaves the result bit for bit that of full sweeps.
    ``intact`` and ``loose`` must be C-contiguous (the sandbox's arrays are).
    """
    ny, nx = intact.shape
    r_sl, c_sl = region or (slice(None), slice(None))
    r0, r1, _ = r_sl.indices(ny)
    c0, c1, _ = c_sl.indices(nx)
    box = (r0, r1, c0, c1)
    cell_m, tan_repose, tol_m = float(cell_m), float(tan_repose), float(tol_m)

    def fail(b) -> tuple | None:
        win = (slice(b[0], b[1]), slice(b[2], b[3]))
        conv = fail_intact(
            intact[win], loose[win], cell_m, tan_repose, cohesion_pa, phi_rad, unit_weight_n_m3, tol_m=tol_m
        )
        if not conv.any():
            return None
        failed[win] += conv
        _refresh_failed(intact, loose, h, dirty, conv, b[0], b[2])
        return _changed_box(conv > 0, b)

    if r0 >= r1 or c0 >= c1:
        order()  # one sweep of nothing, as the generator's callers expect
        return 1
    h = intact + loose
    dirty = np.full((-(-ny // _TILE_ROWS), -(-nx // _TILE_COLS)), _ALL_CODES, dtype=np.uint8)
    stamp = np.zeros((ny, nx), dtype=np.int64)
    touched, before = np.empty((ny * nx, 2), dtype=np.int64), np.empty(ny * nx)
    win, changed_at = np.empty(4, dtype=np.int64), np.empty(4, dtype=np.int64)
    fail(box)
    active = box
    for sweep in range(1, max_sweeps + 1):
        win[:] = active
        n_changed = _rest_sweep(
            intact, loose, h, dirty, stamp, touched, before, np.asarray(order(), dtype=np.int64), sweep,
            win, cell_m, tan_repose, tol_m, changed_at,
        )
        changed = tuple(int(v) for v in changed_at) if n_changed else None
        # Failure checks are costly (cohesive faces): every 32 sweeps and at the end.
        if sweep % 32 == 0 or changed is None:
            conv = fail(active if changed is not None else box)
            if conv is not None:
                changed = conv if changed is None else _union(changed, conv)
        if changed is None:
            return sweep
        active = _grow(changed, 1, box)
    return max_sweeps
