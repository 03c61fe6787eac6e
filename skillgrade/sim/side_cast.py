"""Side-casting: the material a yawed plate carries slides along it and off its trailing end
(issue 15; a motor grader's blade angle, an angledozer).

**The law.** A plate yawed by ``psi`` from square to the travel direction pushes the material in
front of it along its horizontal normal ``n`` (at ``psi`` from the travel) with a velocity
``v cos psi`` and drags it along its face by Coulomb friction ``tan delta`` (delta: the soil-tool
friction angle). The force the plate can put on the material lies within the friction cone about
``n``; a quasi-static body on the ground moves along the force that drives it. While ``psi <=
delta`` the cone holds the travel direction and the material sticks to the plate: it is pushed
straight ahead, as by a square plate. Past it, the material slides along the face towards the
trailing end, and its velocity lies on the cone's edge, at ``psi - delta`` from the travel, with
the normal component ``v cos psi``. Per metre the plate advances, it moves sideways by

    k(psi, delta) = cos psi sin(psi - delta) / cos delta      (psi > delta; 0 otherwise)

This is the free-body of a soil element on a plane tool face (the sliding condition ``psi >
delta`` of soil on moldboards and angled blades: Gill & Vanden Berg, *Soil Dynamics in Tillage and
Traction*, USDA Handbook 316, 1968, ch. 7; McKyes, *Soil Cutting and Tillage*, 1985, ch. 5), applied
to the pile as one body. It grows with ``psi`` up to ``45 deg + delta / 2`` (55 deg at delta = 20 deg) and falls with
the friction: a rougher plate holds the material and pushes it ahead. (The issue asked for a share
growing with friction; Coulomb's law says the opposite, and this follows Coulomb.) The pile's own
flow adds to it: what has left the trailing end is no longer pushed, so the pile falls towards it
and the relaxation (:mod:`skillgrade.sim.loose_flow`) moves material that way too.

**On the grid.** Each sub-step moves, in every row of the footprint, the share ``k a / cell`` (a:
the sub-step's advance along x, m) of the pile ahead of the plate's front, the material above the
pre-pass surface within the deposit's reach, into the next row towards the trailing end, rows
taken from the trailing end inwards so that nothing moves by more than a row per sub-step (an
upwind step, stable for shares up to 1). What leaves the last row lies beside the track, where the
plate no longer pushes it, and relaxes into a windrow at the repose angle. The origin tags
(:mod:`skillgrade.sim.tracer`) travel with it; only loose material moves, so the mass is
conserved to round-off.

**Forces.** The plate's resultant on the material lies on the same cone: the horizontal force of
the wedge and the pile's drag (computed for the width the plate sweeps, ``width cos psi``) turns by
``psi - delta`` (0 while sticking) from the travel direction, towards the side away from the cast
(:func:`turned`); the underside's pressure acts along its own normal (:mod:`skillgrade.sim.forces`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.sim.forces import ContactForce
from skillgrade.sim.tracer import N_FIELDS


def side_flow_per_advance(psi_rad: float, delta_rad: float) -> float:
    """How far (m) the carried material moves sideways per metre the plate advances (module law);
    its sign is the cast side's (+y for positive ``psi_rad``), 0 while ``|psi_rad| <= delta_rad``."""
    slide = abs(psi_rad) - delta_rad
    if slide <= 0.0:
        return 0.0
    return math.copysign(math.cos(psi_rad) * math.sin(slide) / math.cos(delta_rad), psi_rad)


def level_cut_cast_share(psi_rad: float, delta_rad: float, cut_length_m: float, width_m: float, reach_m: float) -> float:
    """The share (-) of a level cut ``cut_length_m`` (m) long that the law sends off the trailing end
    by the cut's end: a parcel cut at distance ``u`` (m, across the track) from the trailing corner
    leaves once the plate has advanced ``u / k`` past it, the parcels cut evenly along the cut and
    across the edge (``width_m`` (m) wide, at ``reach_m sin psi`` to ``reach_m sin psi + width_m cos
    psi`` from the corner; ``reach_m``: the plate's length times cos theta). What the kernel's
    row-to-row transfer, with the relaxation around it, should come near (the tests, and
    ``benchmarks/side_cast_task.py --cut``)."""
    k = abs(side_flow_per_advance(psi_rad, delta_rad))
    if k == 0.0:
        return 0.0
    psi = abs(psi_rad)
    x = np.linspace(0.0, cut_length_m, 2001)
    u0, w = reach_m * math.sin(psi), width_m * math.cos(psi)
    u = np.linspace(u0, u0 + w, 2001)
    return float(np.mean((cut_length_m - x)[:, None] * k >= u[None, :]))


def force_turn_rad(psi_rad: float, delta_rad: float) -> float:
    """The angle (rad) by which the plate's horizontal resistance turns from the travel direction:
    ``psi - delta`` past the sliding condition, with ``psi``'s sign, else 0."""
    return math.copysign(max(abs(psi_rad) - delta_rad, 0.0), psi_rad)


def turned(force: ContactForce, turn_rad: float) -> ContactForce:
    """``force`` (N, a resistance along -x) with its x part turned by ``turn_rad`` (rad) in the
    horizontal plane: the material cast to +y pushes the plate towards -y."""
    if turn_rad == 0.0:
        return force
    return ContactForce(
        force.fx_n * math.cos(turn_rad), force.fy_n + force.fx_n * math.sin(turn_rad), force.fz_n
    )


@numba.njit(cache=True)
def cast_along_plate(intact, loose, tags, pre_pass, r0, r1, first, last, ahead_cells, share, step):
    """Move ``share`` (0..1) of the pile ahead of each footprint row into the next row towards the
    trailing end, in place on ``loose`` and ``tags``; returns the volume moved out of the last row
    beside the track (m x cells).

    Args:
        intact, loose, pre_pass: ``(ny, nx)`` box layers (m).
        tags: ``(ny, nx, 6)`` origin tags (empty: not traced), moved in proportion.
        r0, r1, first, last: the footprint (:func:`skillgrade.sim.footprint.plate_spans`).
        ahead_cells: per row, how far past its front the pile is taken (cells, int array).
        share: the fraction of the pile a sub-step moves by one row (-).
        step: +1 casts towards increasing rows (+y), -1 towards decreasing rows.
    """
    ny, nx = loose.shape
    traced = tags.shape[0] > 0
    nrow = r1 - r0
    beside = 0.0
    for n in range(nrow):
        i = nrow - 1 - n if step > 0 else n  # the trailing end first: one row per sub-step
        r = r0 + i
        rt = r + step
        if rt < 0 or rt >= ny:
            continue  # against the wall: the spill takes what rises over the rim
        for c in range(last[i] + 1, min(last[i] + 1 + ahead_cells[i], nx)):
            rise = intact[r, c] + loose[r, c] - pre_pass[r, c]
            if rise <= 0.0 or loose[r, c] <= 0.0:
                continue
            moved = share * min(rise, loose[r, c])
            if traced:
                f = moved / loose[r, c]
                for k in range(N_FIELDS):
                    part = tags[r, c, k] * f
                    tags[r, c, k] -= part
                    tags[rt, c, k] += part
            loose[r, c] -= moved
            loose[rt, c] += moved
            if (step > 0 and i == nrow - 1) or (step < 0 and i == 0):
                beside += moved
    return beside
