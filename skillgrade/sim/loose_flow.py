"""Loose flow on a height map: avalanching of disturbed material to its repose angle (DESIGN §4
step 4).

The material is two layers per cell: ``intact`` (the top of undisturbed material, m above the box
floor) and ``loose`` (thickness of disturbed material on it, m). Only loose material flows.

A neighbouring pair (8-neighbourhood, distance ``dx`` or ``sqrt(2) dx``) whose surface difference
exceeds ``distance * tan(repose)`` exchanges half the excess, which puts the pair exactly at the
repose angle; the flow is limited to the loose material of the higher cell. The pairs are coloured
so that each cell is in at most one pair per sub-sweep (4 directions x 2 parities), which makes
every exchange exact (no overshoot) and conserves mass to round-off; the sub-sweep order is
shuffled each sweep from a seeded generator so no direction is favoured (no drift). A pair whose
excess is below ``tol_m`` does not exchange, so a converged state is a fixed point: relaxing it
again changes nothing.

Every exchange carries the origin tags of the loose material it moves (:mod:`skillgrade.sim.tracer`:
the giver is well mixed, so the flow takes its share of each tag; untagged material that moves
becomes SLID from the giver's x): a sub-sweep logs its exchanges and carries their tags after it
(its pairs are disjoint, so that is exact). The tags are bookkeeping only: they never change the flow.

The sweep is a numba kernel in plain loops (issue 12) doing the same floating-point operations in
the same order as the NumPy code it replaced (kept as the test oracle in
``tests/sim/reference/loose_flow_ref.py``), so its results are bit for bit the same.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import boolean, float64, int64

from skillgrade.sim.tracer import N_FIELDS, NO_TAGS, NO_X, carry_flows, flow_log, giver_first

SQRT2 = math.sqrt(2.0)

F2 = float64[:, :]  # 2-D float64, any layout (the tool window is a strided view of the box)
F3 = float64[:, :, :]  # the tracer's (ny, nx, 6) tags, any layout
C3 = float64[:, :, ::1]  # the box's tags, whole (the sweeps index them with the window's offset)
F1 = float64[:]
C1 = float64[::1]
_B2 = boolean[:, :]
I1 = int64[::1]
_NO_MASK = np.zeros((0, 0), dtype=np.bool_)  # "every cell movable"
_NO_BOUNDS = np.zeros(0, dtype=np.int64)  # "whole rows"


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
    dist = SQRT2 if code // 2 >= 2 else 1.0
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
def _aligned(c, first, step):
    """The first column >= ``c`` of the parity of ``first`` (step 2), or ``c`` (step 1)."""
    return c + ((first - c) & 1) if step == 2 else c


@numba.njit(
    boolean(
        F2, F2, C3, C1, int64, int64, F2, _B2, int64[:], float64, float64, float64, int64, int64, int64, int64,
        I1, I1, I1, I1,
    ),
    cache=True,
)
def _sweep(
    intact, loose, tags, x, r_off, c_off, h, fixed, order, cell_m, tan_repose, tol_m,
    held_r0, held_r1, held_c0, held_c1, row_lo, row_hi, hold_lo, hold_hi,
):
    """One sweep of loose flow over the whole array, in place on ``loose`` and on ``tags`` (empty:
    not traced), the arrays' cell ``(r, c)`` being the tags' ``(r_off + r, c_off + c)`` (``x``: the
    tags' columns' x, m); whether anything moved. ``fixed`` (empty: none) marks cells that do not
    exchange, as does the held block. ``row_lo``, ``row_hi`` (empty: whole rows) bound each row's
    columns, ``[row_lo[r], row_hi[r])``: a pair exchanges only with both cells inside (a window
    skewed along a yawed plate, :func:`sweep_window_traced_held`); with them, ``hold_lo``,
    ``hold_hi`` give each row's held span (the footprint's, in ``fixed`` too) in place of the block."""
    ny, nx = intact.shape
    masked = fixed.shape[0] > 0
    bounded = row_lo.shape[0] > 0
    traced = tags.shape[0] > 0
    cells, flows = flow_log(ny, nx) if traced else flow_log(0, 0)
    for r in range(ny):
        for c in range(nx):
            h[r, c] = intact[r, c] + loose[r, c]  # kept in step with the loose layer below
    moved = False
    for code in order:
        g = _sub_sweep_geometry(code, ny, nx)
        step, dr, dc = g[5], g[6], g[7]
        drop = _repose_drop_m(code, cell_m, tan_repose)
        n = 0  # exchanges logged in this sub-sweep
        for ra in range(g[0], g[1], g[2]):
            rb = ra + dr
            # Pairs with a held cell (first cell held, or its partner) are one span of columns
            # (|dc| <= 1): cut it out of the row, leaving the spans before and after it.
            c_first, c_end = g[3], g[4]
            row_masked = masked
            if bounded:
                # The row's own bounds and held span; two held spans that do not meet (a yawed
                # footprint's corner) leave the cells between them to the mask.
                c_first = _aligned(max(g[3], row_lo[ra], row_lo[rb] - dc), g[3], step)
                c_end = min(g[4], row_hi[ra], row_hi[rb] - dc)
                la, ha, lb, hb = hold_lo[ra], hold_hi[ra], hold_lo[rb] - dc, hold_hi[rb] - dc
                a_held, b_held = la < ha, lb < hb
                if a_held and b_held and max(la, lb) > min(ha, hb):
                    a_held = b_held = False
                else:
                    row_masked = False
                skip0 = min(la if a_held else nx, lb if b_held else nx)
                skip1 = max(ha if a_held else 0, hb if b_held else 0)
            else:
                a_held = held_r0 <= ra < held_r1 and held_c0 < held_c1
                b_held = held_r0 <= rb < held_r1 and held_c0 < held_c1
                skip0 = min(held_c0 if a_held else nx, held_c0 - dc if b_held else nx)
                skip1 = max(held_c1 if a_held else 0, held_c1 - dc if b_held else 0)
            if skip0 >= skip1:
                skip0 = skip1 = c_end
            spans = ((c_first, min(skip0, c_end)), (_aligned(max(skip1, c_first), g[3], step), c_end))
            for ca, c_to in spans:
                while ca < c_to:
                    cb = ca + dc
                    if not (row_masked and (fixed[ra, ca] or fixed[rb, cb])):
                        t = _pair_flow_m(h[ra, ca], h[rb, cb], loose[ra, ca], loose[rb, cb], drop, tol_m)
                        if t != 0.0:
                            if traced:  # for the tags (tracer.carry_flows)
                                gr, gc, rr, rc, q, lg = giver_first(ra, ca, rb, cb, t, loose[ra, ca], loose[rb, cb])
                                cells[n, 0], cells[n, 1], cells[n, 2], cells[n, 3] = gr, gc, rr, rc
                                flows[n, 0], flows[n, 1] = q, lg
                            n += 1
                            loose[ra, ca] += t
                            loose[rb, cb] -= t
                            h[ra, ca] += t
                            h[rb, cb] -= t
                    ca += step
        if n > 0:
            moved = True
            if traced:
                carry_flows(tags, x, cells, flows, n, r_off, c_off)
    return moved


@numba.njit(_B2(), cache=True)
def _no_mask():
    """An empty mask: every cell movable."""
    return np.zeros((0, 0), dtype=np.bool_)


@numba.njit(I1(), cache=True)
def _no_bounds():
    """No row bounds: whole rows."""
    return np.zeros(0, dtype=np.int64)


@numba.njit(C3(), cache=True)
def _no_tags():
    """Empty tags: not traced."""
    return np.zeros((0, 0, N_FIELDS))


@numba.njit(
    boolean(F2, F2, F2, int64[:], float64, float64, float64, int64, int64, int64, int64), cache=True
)
def sweep_window(intact, loose, h, order, cell_m, tan_repose, tol_m, held_r0, held_r1, held_c0, held_c1):
    """One sweep of loose flow over a window, in place on ``loose``; whether anything moved.

    An njit kernel for the sandbox's own kernels. ``intact``, ``loose``: ``(ny, nx)`` layers (m),
    may be strided views; ``h``: scratch of at least ``(ny, nx)`` for the surface; ``order``: the 8
    sub-sweep codes; the held block ``[held_r0, held_r1) x [held_c0, held_c1)`` (window indices,
    empty if either range is) does not exchange (the plate's footprint). Not traced: the sandbox's
    sub-step runs :func:`sweep_window_traced`; this is the sweep alone (``benchmarks/bench_sim.py``).
    """
    ny, nx = intact.shape
    return _sweep(
        intact, loose, _no_tags(), np.zeros(0), 0, 0, h[:ny, :nx], _no_mask(), order, cell_m, tan_repose,
        tol_m, held_r0, held_r1, held_c0, held_c1, _no_bounds(), _no_bounds(), _no_bounds(), _no_bounds(),
    )


@numba.njit(
    boolean(F2, F2, C3, C1, int64, int64, F2, int64[:], float64, float64, float64, int64, int64, int64, int64),
    cache=True,
)
def sweep_window_traced(
    intact, loose, tags, x, wr0, wc0, h, order, cell_m, tan_repose, tol_m, held_r0, held_r1, held_c0, held_c1
):
    """:func:`sweep_window` carrying the origin tags (:mod:`skillgrade.sim.tracer`) with the flow:
    ``tags`` are the box's whole ``(ny, nx, 6)`` tags, ``x`` its column x (m), and the window starts
    at their cell ``(wr0, wc0)``."""
    ny, nx = intact.shape
    return _sweep(
        intact, loose, tags, x, wr0, wc0, h[:ny, :nx], _no_mask(), order, cell_m, tan_repose, tol_m,
        held_r0, held_r1, held_c0, held_c1, _no_bounds(), _no_bounds(), _no_bounds(), _no_bounds(),
    )


@numba.njit(
    boolean(F2, F2, C3, C1, int64, int64, F2, _B2, I1, I1, I1, I1, int64[:], float64, float64, float64),
    cache=True,
)
def sweep_window_traced_held(
    intact, loose, tags, x, wr0, wc0, h, held, row_lo, row_hi, hold_lo, hold_hi, order, cell_m, tan_repose, tol_m
):
    """:func:`sweep_window_traced` for a yawed plate (issue 15): the cells of the mask ``held`` (the
    window's shape) are held instead of a block, which would hold the cells beside the rotated
    footprint too, and each window row ``r`` sweeps only its columns ``[row_lo[r], row_hi[r])``, a
    window skewed along the plate as the square plate's is along its edge. ``hold_lo``, ``hold_hi``:
    each window row's span of held cells (window columns, empty span where none), skipped as the
    square plate's block is; the mask decides only where two rows' spans do not meet."""
    ny, nx = intact.shape
    return _sweep(
        intact, loose, tags, x, wr0, wc0, h[:ny, :nx], held, order, cell_m, tan_repose, tol_m, 0, 0, 0, 0,
        row_lo, row_hi, hold_lo, hold_hi,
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
    tags: np.ndarray | None = None,
    x_m: np.ndarray | None = None,
) -> None:
    """One sweep of loose flow, in place on ``loose`` (and ``tags``).

    Args:
        intact, loose: ``(ny, nx)`` layer arrays (m), may be views into bigger arrays.
        cell_m: cell edge (m); tan_repose: tangent of the loose repose angle (-).
        order: permutation of ``range(8)`` giving the sub-sweep order (direction*2 + parity).
        movable: optional bool mask; pairs touching a False cell do not exchange (e.g. under the tool).
        tol_m: dead band (m): excesses below it are left alone.
        held: optional block ``(rows, cols)`` of cells that do not exchange, as ``movable`` False
            there (the plate's footprint; a block is cheaper than a mask). Slices with steps of 1.
        tags: optional ``(ny, nx, 6)`` origin tags carried with the flow (:mod:`skillgrade.sim.tracer`),
            may be a view; then ``x_m`` gives the x (m) of each column.
    """
    ny, nx = intact.shape
    if ny < 1 or nx < 1:
        return
    r0, r1, c0, c1 = _block_bounds(held, ny, nx)
    fixed = _NO_MASK if movable is None else ~np.asarray(movable, dtype=bool)
    whole = NO_TAGS if tags is None else np.ascontiguousarray(tags)
    x_m = NO_X if tags is None else np.ascontiguousarray(x_m, dtype=float)
    _sweep(
        intact, loose, whole, x_m, 0, 0, np.empty((ny, nx)), fixed, np.asarray(order, dtype=np.int64),
        float(cell_m), float(tan_repose), float(tol_m), r0, r1, c0, c1, _NO_BOUNDS, _NO_BOUNDS, _NO_BOUNDS, _NO_BOUNDS,
    )
    if tags is not None and whole is not tags:
        tags[...] = whole


def _block_bounds(block: tuple[slice, slice] | None, ny: int, nx: int) -> tuple[int, int, int, int]:
    """``(r0, r1, c0, c1)`` of a block of slices (steps of 1) of an ``(ny, nx)`` array; empty if None."""
    if block is None:
        return 0, 0, 0, 0
    r0, r1, _ = block[0].indices(ny)
    c0, c1, _ = block[1].indices(nx)
    return r0, r1, c0, c1

