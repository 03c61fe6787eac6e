"""The compiled part of one physics sub-step of the plate (DESIGN §4 steps 1-5), as one numba call.

:meth:`skillgrade.sim.sandbox.SandBox.step` moves the plate in sub-steps of at most half a cell,
about one per control cycle; each used to cost some sixty NumPy calls, and each compiled piece
called from Python still costs a dispatch. :func:`plate_substep` runs the pieces back to back in
one call: the cut under the plate (:mod:`skillgrade.sim.plate_cut`), the deposit ahead of it
(:mod:`skillgrade.sim.plate_pass`), the loose-flow sweeps of the tool window with the footprint
held (:mod:`skillgrade.sim.loose_flow`), the pile ahead of the edge and the plate's Bekker load
(:mod:`skillgrade.sim.forces`), and, for a yawed plate, the side-cast along it
(:mod:`skillgrade.sim.side_cast`). What it returns are the inputs of the force laws, which the
sandbox evaluates in Python (they are a handful of scalars). The loose layer's origin tags
(:mod:`skillgrade.sim.tracer`) go through the cut, the deposit and the sweeps with it.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.sim.forces import bekker_normal_load, pile_rise, pile_rise_rows, split_pile
from skillgrade.sim.plate_cut import cut_under_plate
from skillgrade.sim.plate_pass import deposit_rows
from skillgrade.sim.loose_flow import sweep_window_traced, sweep_window_traced_held
from skillgrade.sim.side_cast import cast_along_plate


@numba.njit(cache=True)
def plate_substep(
    intact, loose, tags, peak, ref, plastic, dense, contact, touched, graded, graded_tags, pre_pass, scratch, xc, yc,
    wr0, wr1, wc0, wc1, pr0, pr1, pc0, pc1, r0, r1, first, last,
    x, y, x_end, z, tan_theta, cos_psi, sin_psi, has_last, dz_last, dtan_last, conf_k, strain, bulb_m,
    orders, cell_m, tan_repose, tol_m, heap_end_col, slack_cells, cast_share, cast_step, margin_cells,
    window_ahead_cells,
    cos_theta, width_m, bekker_n, k_c, k_phi, k_0, a_u, cohesion_pa, unit_weight, n_c, n_q, n_gamma, tan_delta,
    wedge_k,
):
    """One sub-step in place on the box arrays (see :func:`~skillgrade.sim.plate_cut.cut_under_plate`
    for the layers and the tags, the window ``wr0:wr1, wc0:wc1``, the block bounding the previous
    footprint ``pr0:pr1, pc0:pc1`` and this footprint, rows ``r0:r1`` from ``first`` to ``last``).

    ``plastic``, ``dense``: the cells' plastic sinkage and compacted volume (m); ``strain``, ``bulb_m``:
    the compaction's bound (:func:`~skillgrade.sim.plate_cut.cut_under_plate`).
    ``orders``: ``(sweeps, 8)`` sub-sweep orders of the window's loose-flow sweeps; ``scratch``: a
    box-sized float64 plane for their surface. ``heap_end_col``, ``slack_cells``: the furthest column
    this pass's heap reached (-1: none) and how far past it, or past a row's front edge, that row's
    deposit may reach (at most the box's wall); the pile is summed as far. ``cast_share``,
    ``cast_step``: the share of the pile a yawed plate moves by a row towards its trailing end, and
    that direction (:func:`~skillgrade.sim.side_cast.cast_along_plate`; share 0: none).
    ``margin_cells``, ``window_ahead_cells``: how far behind each footprint row's first cell and
    ahead of its last a yawed plate's sweeps reach (:func:`skewed_window`). ``cos_theta`` ...
    ``n_gamma``: the plate's Bekker load (:func:`~skillgrade.sim.forces.bekker_normal_load`);
    ``wedge_k``: the wedge's length per metre of cut depth.

    Returns ``(cut depth m, touching, pile m x cells, plate normal load N, plate cells in contact,
    mean pile height over the wedge m, pile beyond the wedge m x cells, the furthest column the
    deposit reached (-1: none), the volume cast beside the track m x cells)``.
    """
    nrow = r1 - r0
    width = 0
    for i in range(nrow):
        width = max(width, last[i] - first[i] + 1)
    zp = np.empty((nrow, width))
    pen = np.empty((nrow, width))
    sink = np.empty((nrow, width))
    vol_rows = np.empty(nrow)
    moment_rows = np.empty(nrow)
    ahead_cells = np.empty(nrow, dtype=np.int64)
    for i in range(nrow):
        ahead_cells[i] = max(heap_end_col, last[i]) - last[i] + slack_cells
    depth, touching = cut_under_plate(
        intact, loose, tags, peak, ref, plastic, dense, contact, touched, graded, graded_tags, pre_pass, xc, yc,
        wr0, wr1, wc0, wc1, pr0, pr1, pc0, pc1, r0, r1, first, last,
        x, y, x_end, z, tan_theta, cos_psi, sin_psi, has_last, dz_last, dtan_last, conf_k, strain, bulb_m,
        zp, pen, sink, vol_rows, moment_rows,
    )
    heap_end = -1
    if np.any(vol_rows != 0.0):
        # The heap is built at rest as far as the box's wall (plate_pass.deposit_rows).
        heap_end = deposit_rows(
            intact, loose, tags, r0, r1, first, last, intact.shape[1], zp, vol_rows, moment_rows, cell_m,
            tan_repose, ahead_cells,
        )
    cast = 0.0
    if cast_share > 0.0:
        cast = cast_along_plate(intact, loose, tags, pre_pass, r0, r1, first, last, ahead_cells, cast_share, cast_step)
    square = sin_psi == 0.0
    intact_w, loose_w = intact[wr0:wr1, wc0:wc1], loose[wr0:wr1, wc0:wc1]
    held = contact[wr0:wr1, wc0:wc1]
    c0, c1 = first[0], last[0]  # a square plate's footprint is one block
    if not square:
        row_lo, row_hi, hold_lo, hold_hi = skewed_window(
            wr0, wr1, wc0, wc1, r0, r1, first, last, margin_cells, window_ahead_cells
        )
    for k in range(orders.shape[0]):
        if square:
            sweep_window_traced(
                intact_w, loose_w, tags, xc, wr0, wc0, scratch, orders[k], cell_m, tan_repose, tol_m,
                r0 - wr0, r1 - wr0, c0 - wc0, c1 + 1 - wc0,
            )
        else:
            sweep_window_traced_held(
                intact_w, loose_w, tags, xc, wr0, wc0, scratch, held, row_lo, row_hi, hold_lo, hold_hi, orders[k],
                cell_m, tan_repose, tol_m,
            )
    # The pile: from the cutting edge to the heap's furthest column (``ahead_cells`` past the front
    # edge covers it) or the window's edge.
    nx = intact.shape[1]
    if square:
        pile_end = min(max(wc1, c1 + 1 + ahead_cells[0]), nx)
        rise = np.empty((nrow, pile_end - c0))
        pile = pile_rise(intact, loose, pre_pass, r0, r1, c0, pile_end, rise)
    else:
        ends = np.empty(nrow, dtype=np.int64)
        span = 0
        for i in range(nrow):  # to the row's end of the skewed window, or the deposit's reach
            ends[i] = min(last[i] + 1 + max(window_ahead_cells, ahead_cells[i]), nx)
            span = max(span, ends[i] - first[i])
        rise = np.zeros((nrow, span))
        pile = pile_rise_rows(intact, loose, pre_pass, r0, first, ends, rise)
    normal, n_cells = bekker_normal_load(
        pen, sink, cell_m, cos_theta, width_m, bekker_n, k_c, k_phi, k_0, a_u, cohesion_pa, unit_weight,
        n_c, n_q, n_gamma, tan_delta,
    )
    over_wedge, beyond = split_pile(rise, max(1, int(math.ceil(depth * wedge_k / cell_m))))
    return depth, touching, pile, normal, n_cells, over_wedge, beyond, heap_end, cast


@numba.njit(cache=True)
def skewed_window(wr0, wr1, wc0, wc1, r0, r1, first, last, margin_cells, ahead_cells):
    """A yawed plate's window, skewed along it, for
    :func:`~skillgrade.sim.loose_flow.sweep_window_traced_held`: per window row its columns
    ``[row_lo, row_hi)`` and held span ``[hold_lo, hold_hi)`` (window columns; empty outside the
    footprint). Each row reaches ``margin_cells`` behind, and ``ahead_cells`` past, the footprint's
    nearest row: as much of the box around the plate as a square plate's window holds."""
    n = wr1 - wr0
    row_lo = np.empty(n, dtype=np.int64)
    row_hi = np.empty(n, dtype=np.int64)
    hold_lo = np.zeros(n, dtype=np.int64)
    hold_hi = np.zeros(n, dtype=np.int64)
    for rr in range(n):
        i = min(max(wr0 + rr - r0, 0), r1 - r0 - 1)
        row_lo[rr] = max(first[i] - margin_cells - wc0, 0)
        row_hi[rr] = min(last[i] + 1 + ahead_cells - wc0, wc1 - wc0)
        if r0 <= wr0 + rr < r1:
            hold_lo[rr], hold_hi[rr] = first[i] - wc0, last[i] + 1 - wc0
    return row_lo, row_hi, hold_lo, hold_hi
