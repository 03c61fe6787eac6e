"""Compiled ray tests of the camera's occluders (DESIGN §4, "Depth camera"; issue 12): the tool
and the arm as capsules and boxes, in front of the sand.

Each kernel lowers ``t`` (ray parameter = camera depth, m) to the first hit over the pixels
``[v0, v1) x [u0, u1)`` of the occluder's projected bounding box. They are ports of the numpy ray
tests of ``tests/sim/reference/camera_ref.py``; their products go through :func:`dot3`, as numpy's
do, so the hits agree with the oracle to about 1e-13 m.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.sim.ray_march import dot3


@numba.njit(cache=True)
def capsule_hits(t, dirs, v0, v1, u0, u1, origin, a, b, ab, ab2, o_ab, oa, qc, r, oc_a2, oc_b2):
    """Lower ``t`` (h, w) to the capsule's first hit in pixels ``[v0:v1, u0:u1]`` of ``dirs``.

    The capsule is segment ``a``-``b`` swept by radius ``r`` (m); the per-capsule scalars are
    formed by the caller as numpy forms them: ``ab = b - a``, ``ab2 = ab.ab``, ``oa = o - a``,
    ``o_ab = oa.ab``, ``qc = oa.oa - o_ab^2/ab2 - r^2`` and ``oc_{a,b}2 = |o - c|^2 - r^2`` for
    the end caps. Infinite cylinder between the caps, then the two end spheres.
    """
    for v in range(v0, v1):
        for u in range(u0, u1):
            d0, d1, d2 = dirs[v, u, 0], dirs[v, u, 1], dirs[v, u, 2]
            dd = d0 * d0 + d1 * d1 + d2 * d2
            best = np.inf
            if ab2 > 0:
                d_ab = dot3(d0, d1, d2, ab[0], ab[1], ab[2])
                od = dot3(d0, d1, d2, oa[0], oa[1], oa[2])
                qa = dd - d_ab * d_ab / ab2
                qb = od - d_ab * o_ab / ab2
                disc = qb * qb - qa * qc
                if disc >= 0 and qa > 1e-15:
                    tc = (-qb - math.sqrt(disc)) / qa
                    s = (o_ab + tc * d_ab) / ab2
                    if tc > 0 and s >= 0 and s <= 1:
                        best = tc
            for k in range(2):
                c = a if k == 0 else b
                occ2 = oc_a2 if k == 0 else oc_b2
                qb = dot3(d0, d1, d2, origin[0] - c[0], origin[1] - c[1], origin[2] - c[2])
                disc = qb * qb - dd * occ2
                if disc >= 0:
                    ts = (-qb - math.sqrt(disc)) / dd
                    if ts > 0:
                        best = min(best, ts)
            if best < t[v, u]:
                t[v, u] = best


@numba.njit(cache=True)
def box_hits(t, dirs, v0, v1, u0, u1, rot, lo_o, hi_o):
    """Lower ``t`` (h, w) to an oriented box's first hit in pixels ``[v0:v1, u0:u1]`` of ``dirs``.

    Slab method in the box's axes (the columns of ``rot``): ``lo_o = -h - o`` and ``hi_o = h - o``
    with ``h`` the half extents and ``o`` the ray origin in box axes (m). NaN slabs (a ray in a
    slab's plane) are ignored, as numpy's ``nanmax``/``nanmin`` ignore them.
    """
    for v in range(v0, v1):
        for u in range(u0, u1):
            t_near = np.nan
            t_far = np.nan
            for k in range(3):
                dk = dot3(dirs[v, u, 0], dirs[v, u, 1], dirs[v, u, 2], rot[0, k], rot[1, k], rot[2, k])
                inv = 1.0 / dk if dk != 0 else math.copysign(np.inf, dk)
                t1 = lo_o[k] * inv
                t2 = hi_o[k] * inv
                if np.isnan(t1) or np.isnan(t2):
                    continue
                near = min(t1, t2)
                far = max(t1, t2)
                if np.isnan(t_near) or near > t_near:
                    t_near = near
                if np.isnan(t_far) or far < t_far:
                    t_far = far
            if t_near <= t_far and t_far > 0:
                hit = t_near if t_near > 0 else t_far
                if hit < t[v, u]:
                    t[v, u] = hit
