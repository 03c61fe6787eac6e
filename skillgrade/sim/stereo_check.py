"""The stereo check of the depth camera, compiled (DESIGN §4, "Depth camera", step 2; issue 12).

A point the left camera sees is valid only if the right camera (the baseline along the image x
axis) sees it too: nothing in the right view may stand clearly in front of it (3 mm + 0.5 %).
The right view is marched to its coarse brackets only (:func:`skillgrade.sim.ray_march.march_rays`)
and a crossing is refined (:func:`~skillgrade.sim.ray_march.refine_ray`) only where its bracket
cannot decide the test, so the mask is exactly the numpy oracle's
(``tests/sim/reference/camera_ref.py``).
"""

from __future__ import annotations

import numba
import numpy as np

from skillgrade.sim.ray_march import dot3, refine_ray


@numba.njit(cache=True)
def seen_by_right(depth, rays_cam, rot, pos, rot_r, pos_r, fx, fy, cx, cy, t_surf_r, t_occ_r,
                  z_map, bracket_r, dirs_r, mx0_r, my0_r, cell_m, seen):
    """Mark pixels whose point (left ``depth``, m) is also visible from the right camera.

    Each point is taken to the box frame (``rot``, ``pos``), into the right camera (``rot_r``,
    ``pos_r``) and projected (pinhole ``fx, fy, cx, cy``, px) to the nearest right pixel; it is
    seen if the right depth there is valid and not clearly in front of it (3 mm + 0.5 %). The
    right depth is ``min(t_surf_r, t_occ_r)`` (flat, m; inf = nothing), where the surface's
    crossing is only refined (:func:`refine_ray`, in place) if its coarse bracket (``t_surf_r``
    -1) straddles the threshold: elsewhere the bracket decides, so the mask is exact.
    Writes ``seen`` (h, w) bool.
    """
    h, w = depth.shape
    for v in range(h):
        for u in range(w):
            z = depth[v, u]
            seen[v, u] = False
            if not z > 0:
                continue
            c0 = rays_cam[v, u, 0] * z
            c1 = rays_cam[v, u, 1] * z
            c2 = rays_cam[v, u, 2] * z
            b0 = dot3(c0, c1, c2, rot[0, 0], rot[0, 1], rot[0, 2]) + pos[0] - pos_r[0]
            b1 = dot3(c0, c1, c2, rot[1, 0], rot[1, 1], rot[1, 2]) + pos[1] - pos_r[1]
            b2 = dot3(c0, c1, c2, rot[2, 0], rot[2, 1], rot[2, 2]) + pos[2] - pos_r[2]
            r0 = dot3(b0, b1, b2, rot_r[0, 0], rot_r[1, 0], rot_r[2, 0])
            r1 = dot3(b0, b1, b2, rot_r[0, 1], rot_r[1, 1], rot_r[2, 1])
            r2 = dot3(b0, b1, b2, rot_r[0, 2], rot_r[1, 2], rot_r[2, 2])
            pu = fx * r0 / r2 + cx
            pv = fy * r1 / r2 + cy
            ui = int(np.rint(min(max(pu, -1.0), float(w))))
            vi = int(np.rint(min(max(pv, -1.0), float(h))))
            if not (0 <= ui < w and 0 <= vi < h):
                continue
            k = vi * w + ui
            limit = r2 * 0.995 - 3e-3
            t_occ = t_occ_r[k]
            if t_surf_r[k] == -1.0:
                lo, hi = bracket_r[k, 0], bracket_r[k, 1]
                slack = 1e-12 * hi  # the secant point lies in the bracket up to round-off
                if min(lo - slack, t_occ) >= limit:
                    seen[v, u] = True
                    continue
                if min(hi + slack, t_occ) < limit:
                    continue
                t_surf_r[k] = refine_ray(z_map, bracket_r, dirs_r, k, mx0_r, my0_r, pos_r[2], cell_m)
            dr = min(t_surf_r[k], t_occ)
            seen[v, u] = np.isfinite(dr) and dr > 0 and dr >= limit
