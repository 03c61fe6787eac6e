"""What the plate does to the cells under it in one physics sub-step (DESIGN §4 steps 1-2), as a
numba kernel: rasterise the underside, keep the footprint's books, set the sinkage reference,
take the sinkage and cut what stands above the plate.

What is cut and what is pressed (a modelling choice, argued from the geometry). The material the
plate passes through is CUT: it leaves the footprint ahead and its resistance is the cutting wedge
(Reece/McKyes, or the boundary wedge of :mod:`skillgrade.sim.boundary_wedge`) plus the pile's
surcharge and drag. Bekker pressure-sinkage acts only on material the underside PRESSES and cannot
cut away:

- below the repose line through the cutting edge. A plate steeper than the repose angle leaves the
  material under it free to slide off along its own repose face, so a normal 45 deg cut in S2
  (repose 40 deg) has no sinkage term; a flatter plate (a low fixed angle, an angle drop at a
  summit) confines the material between it and that line (paper Sec. V-A.2, Fig. 6). The bound
  shrinks to zero continuously as the angle rises to the repose angle;
- measured, per cell, from a reference set when the cell comes under the plate: its surface then
  (capped by the pre-pass surface: this pass's pile is pushed, not run over), or the plate itself
  where the surface stands above it (the front edge slices into a pile or bank: cut, not pressed);
- raised where the plate comes *down* (an angle drop or a descent, beyond what the advance alone
  does) onto the pile it carries, by the depth it enters that material: the compaction of the
  accumulated material at hill summits (paper Fig. 6).

Pressed material is COMPACTED, not cut: the column under the cell loses that volume (its mass stays,
``compacted_m``), up to the compaction strain of the loose layer and of the intact material down to
the pressure bulb (one plate length); beyond that the plate displaces what it meets, and it is
cut. What a cell was pressed to is its plastic sinkage: lifting the plate unloads it along Wong's
stiff line and coming back reloads it to the same sinkage (no on/off contact, no ratchet).

This module carries them out cell by cell. All heights in m, on the box arrays of :class:`~skillgrade.sim.sandbox.SandBox`
(``(ny, nx)``, C-contiguous), with absolute cell indices:

1. **Rasterise**: at each footprint cell the underside's height at the footprint point nearest
   the cell centre along the plate's normal, never below the box floor. The footprint is the block
   under a square plate, and row by row the rotated rectangle under a yawed one (issue 15,
   :func:`skillgrade.sim.footprint.plate_spans`); along a yawed plate's normal ``x`` reads as the
   distance from the cutting edge.
2. **Books**: cells the footprint leaves behind its trailing edge after being touched are graded
   (their origin tags are remembered, :mod:`skillgrade.sim.tracer`: what
   the edge left beneath it, told apart from what arrives later, paper Sec. V-B); cells entering
   it remember their surface (capped by the pre-pass surface: the pile is pushed, not run over) as
   the cut-depth reference ``peak`` and, capped by the plate, as the sinkage reference ``ref``.
3. **Compaction**: where the plate comes down (``descent``: an angle drop or a descent beyond
   what the advance does) onto material still under it, ``ref`` rises by that descent, never
   above the material.
4. **Sinkage**: below the repose line through the cutting edge (``conf_k`` per metre along x),
   ``ref - plate``, where the material touches the plate.
5. **Cut**: material above the underside goes, loose first, then intact; its volume per row (m
   over one cell) is what :func:`skillgrade.sim.plate_pass.deposit_ahead` puts down ahead. It is
   PUSHED material (:mod:`skillgrade.sim.tracer`): the cut takes its share of the cell's tags, and
   the row's first moment of origin x goes with the volume.
"""

from __future__ import annotations

import numba
import numpy as np

from skillgrade.sim.summation import pairwise_sum
from skillgrade.sim.tracer import MOMENT, N_FIELDS, PUSHED

#: Contact tolerance (m): material this close below the underside touches it.
TOUCH_TOL_M = 1e-9


@numba.njit(cache=True)
def cut_under_plate(
    intact, loose, tags, peak, ref, plastic, dense, contact, touched, graded, graded_tags, pre_pass, xc, yc,
    wr0, wr1, wc0, wc1, pr0, pr1, pc0, pc1, r0, r1, first, last,
    x, y, x_end, z, tan_theta, cos_psi, sin_psi, has_last, dz_last, dtan_last, conf_k, strain, depth_m,
    zp, pen, sink, vol_rows, moment_rows,
):
    """One sub-step's cut, in place on the box arrays; returns ``(cut depth at the edge (m), touching)``.

    Args:
        intact, loose, peak, ref, pre_pass: ``(ny, nx)`` float64 layers (m).
        plastic: ``(ny, nx)`` plastic sinkage each cell has reached in this contact (m).
        dense: ``(ny, nx)`` volume compaction has taken out of each column, as a thickness (m):
            the mass stays in the box, at intact density.
        tags, graded_tags: ``(ny, nx, 6)`` origin tags of the loose layer now and as the trailing
            edge left each graded cell (:mod:`skillgrade.sim.tracer`; ``tags`` empty: not traced).
        contact, touched, graded: ``(ny, nx)`` bool books (under the plate now; touched in this
            contact; graded this pass).
        xc, yc: cell centres along x and y (m).
        wr0, wr1, wc0, wc1: the tool window (rows, columns, end exclusive).
        pr0, pr1, pc0, pc1: the block bounding the previous footprint, where ``contact`` holds (ends
            exclusive; empty after a lift).
        r0, r1, first, last: the footprint: rows ``r0:r1`` and per row its first and last column,
            inclusive (:func:`skillgrade.sim.footprint.plate_spans`; ``last`` is the front edge's).
        x, y, x_end, z: the cutting edge's centre (x, y), the front's distance along the normal
            plus ``x`` and the edge's height (m).
        tan_theta: tangent of the plate angle (-); cos_psi, sin_psi: of its yaw (-).
        has_last, dz_last, dtan_last: whether a previous sub-step exists, the rise of the edge
            since it (m) and the change of ``tan_theta`` since it (-).
        conf_k: slope of the confinement bound along the normal (-): tan(repose) - tan(theta), at least 0.
        strain: the volumetric strain loose material compacts by (-), bounding the compaction.
        depth_m: how deep under a cell its material compacts (m): the pressure bulb.
        zp: out, ``(r1 - r0, max columns)`` underside height per footprint cell (m), the row's
            ``j``-th cell being column ``first[i] + j``.
        pen: out, like ``zp``: confined penetration of the plate below the reference (m, negative
            above it, -1 past the row's last cell).
        sink: out, the plastic sinkage of each footprint cell (m, 0 past the row's last cell).
        vol_rows: out, cut volume per footprint row (m x cells).
        moment_rows: out, first moment of the origin x of each row's cut (m^2 x cells).

    The underside at a cell is the plate's height at the footprint point nearest the cell centre
    along the plate's normal: its distance along the normal, ``(xc - x) cos psi + (yc - y) sin psi``,
    clipped to the footprint. For a square plate (``sin_psi == 0``) that is ``xc`` clipped to
    ``[x, x_end]``, computed as such, so that the square plate's arithmetic is the block's.
    """
    nrow = r1 - r0
    traced = tags.shape[0] > 0
    square = sin_psi == 0.0
    xs = np.empty(zp.shape)  # the footprint point's distance along the normal, plus x (m)
    for i in range(nrow):
        if square and i > 0:  # a square plate's rows are its first row's
            xs[i, :] = xs[0, :]
            zp[i, :] = zp[0, :]
            continue
        for j in range(last[i] - first[i] + 1):
            c = first[i] + j
            xn = xc[c] if square else x + (xc[c] - x) * cos_psi + (yc[r0 + i] - y) * sin_psi
            xj = min(max(xn, x), x_end)
            xs[i, j] = xj
            zp[i, j] = max(z + (xj - x) * tan_theta, 0.0)

    # Cells leaving the footprint: graded behind the trailing edge if the underside touched them
    # (a lifted plate leaves its pile beneath it dropped, not graded). The cells under the plate are
    # those of the previous footprint (a sub-step moves the plate by half a cell, well inside the
    # window); no other cell of the window is.
    for r in range(max(wr0, pr0), min(wr1, pr1)):
        for c in range(max(wc0, pc0), min(wc1, pc1)):
            if contact[r, c] and not (r0 <= r < r1 and first[r - r0] <= c <= last[r - r0]):
                behind = xc[c] < x if square else (xc[c] - x) * cos_psi + (yc[r] - y) * sin_psi < 0.0
                if touched[r, c] and behind:
                    graded[r, c] = True
                    if traced:
                        for k in range(N_FIELDS):
                            graded_tags[r, c, k] = tags[r, c, k]
                touched[r, c] = False
                contact[r, c] = False

    descending = False
    if has_last:
        for i in range(1 if square else nrow):  # a square plate's rows are alike
            for j in range(last[i] - first[i] + 1):
                if -(dz_last + (xs[i, j] - x) * dtan_last) > 0:
                    descending = True
                    break
            if descending:
                break
    touching_any = False
    cut = np.empty(zp.shape[1])
    for i in range(nrow):
        r = r0 + i
        moment_rows[i] = 0.0
        ncol = last[i] - first[i] + 1
        for j in range(ncol, zp.shape[1]):  # past the row's footprint: no contact
            pen[i, j] = -1.0
            sink[i, j] = 0.0
        for j in range(ncol):
            c = first[i] + j
            zpj = zp[i, j]
            h = intact[r, c] + loose[r, c]
            entering = not contact[r, c]
            contact[r, c] = True
            if entering:
                # The surface a cell had when it came under the plate, without this pass's pile
                # (pushed, not run over); what the plate deposits into its gap later travels with
                # it. Where the surface stands above the plate (the front edge slicing into a pile
                # or a bank) the part above is cut, not pressed: the reference starts at the plate.
                # A cell the trailing edge graded and meets again (the plate backing off) keeps the
                # surface it had when it first came under it: the layer ahead is still there.
                if not graded[r, c]:
                    peak[r, c] = min(h, pre_pass[r, c])
                ref[r, c] = min(peak[r, c], zpj)
            touching = h >= zpj - TOUCH_TOL_M
            # Coming down onto material still under it compacts it: the reference rises by the
            # descent, never above the material (so a lift and a return reload the same sinkage).
            if descending and touching and not entering and h > ref[r, c]:
                press = min(max(-(dz_last + (xs[i, j] - x) * dtan_last), 0.0), h - zpj)
                ref[r, c] = min(ref[r, c] + press, h)
            if entering:
                plastic[r, c] = 0.0
            # Pressed only below the repose line through the cutting edge: the confined penetration.
            reach = min(ref[r, c] - zpj, (xs[i, j] - x) * conf_k)
            over = max(h - zpj, 0.0)
            # The plate going deeper than the plastic sinkage compacts what it finds, up to what the
            # column can lose (the loose layer by ``strain``, the intact material down to the
            # pressure bulb by the same strain); the rest of what stands above the plate is cut.
            compact = 0.0
            if over > 0.0 and reach > plastic[r, c]:
                room = strain * (loose[r, c] + min(intact[r, c], depth_m)) - plastic[r, c]
                compact = min(over, reach - plastic[r, c], max(room, 0.0))
                plastic[r, c] += compact
            if touching:
                touched[r, c] = True
                touching_any = True
            pen[i, j] = reach
            sink[i, j] = plastic[r, c]
            if compact > 0.0:
                from_loose = min(compact, loose[r, c])
                if traced and from_loose > 0.0:  # the compacted loose material leaves the loose layer
                    f = from_loose / loose[r, c]
                    for k in range(N_FIELDS):
                        tags[r, c, k] -= tags[r, c, k] * f
                from_intact = min(compact - from_loose, intact[r, c])
                loose[r, c] -= from_loose
                intact[r, c] -= from_intact
                dense[r, c] += from_loose + from_intact
                over -= from_loose + from_intact
            from_loose = min(over, loose[r, c])
            from_intact = min(over - from_loose, intact[r, c])  # round-off must not dig below zero
            if traced and over > 0.0:
                # The cut takes its share of the cell's tags; all of it is PUSHED, what was PUSHED
                # with its moment, the rest from this cell (written out: a helper taking the arrays
                # costs reference counting per cell).
                moment = from_intact * xc[c]
                if from_loose > 0.0:
                    f = from_loose / loose[r, c]
                    pushed = tags[r, c, PUSHED] * f
                    moment += tags[r, c, MOMENT + PUSHED] * f
                    moment += max(from_loose - pushed, 0.0) * xc[c]
                    for k in range(N_FIELDS):
                        tags[r, c, k] -= tags[r, c, k] * f
                moment_rows[i] += moment
            loose[r, c] -= from_loose
            intact[r, c] -= from_intact
            cut[j] = from_loose + from_intact
        vol_rows[i] = pairwise_sum(cut, 0, ncol, 1)

    # The depth the plate meets at each row's first cell: the cutting edge's, or for a yawed plate
    # in the rows its trailing side crosses (past the edge's end), the side's underside there.
    edge = np.empty(nrow)
    for i in range(nrow):
        edge[i] = max(peak[r0 + i, first[i]] - (z if square else zp[i, 0]), 0.0)
    return pairwise_sum(edge, 0, nrow, 1) / nrow, touching_any
