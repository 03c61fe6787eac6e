"""The depth camera's numpy implementation as it was before the numba kernels (issue 12, "the oracle").

Moved here unchanged in behaviour from ``skillgrade/sim/camera.py``: the vectorised ray march over
``cv2.remap`` samples, the occluders' ray tests and the stereo check. Tests run the package's
kernels against it; it is not part of the package.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np

from skillgrade.perception.camera_model import (
    RC_VISARD_160_BASELINE_M,
    CameraIntrinsics,
    CameraPose,
)
from skillgrade.sim.camera import Box, CameraNoise, Capsule, Occluder
from skillgrade.world_model.heightmap import HeightMap

_Z_REF_M = 1.0


def capsule_ray_hit(cap: Capsule, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Ray parameter of the first hit (inf if none) for rays ``origin + t dirs``."""
    a = np.asarray(cap.p0_m, float)
    b = np.asarray(cap.p1_m, float)
    r = cap.radius_m
    ab = b - a
    ab2 = float(ab @ ab)
    oa = origin - a
    best = np.full(dirs.shape[:-1], np.inf)
    if ab2 > 0:
        # Infinite cylinder, then keep hits between the end caps.
        d_ab = dirs @ ab
        o_ab = float(oa @ ab)
        dd = np.einsum("...i,...i->...", dirs, dirs)
        od = dirs @ oa
        qa = dd - d_ab**2 / ab2
        qb = od - d_ab * o_ab / ab2
        qc = float(oa @ oa) - o_ab**2 / ab2 - r * r
        disc = qb * qb - qa * qc
        ok = (disc >= 0) & (qa > 1e-15)
        t = np.where(ok, (-qb - np.sqrt(np.maximum(disc, 0))) / np.where(qa > 1e-15, qa, 1), np.inf)
        s = (o_ab + t * d_ab) / ab2
        best = np.where(ok & (t > 0) & (s >= 0) & (s <= 1), t, best)
    for c in (a, b):
        oc = origin - c
        dd = np.einsum("...i,...i->...", dirs, dirs)
        qb = dirs @ oc
        disc = qb * qb - dd * (float(oc @ oc) - r * r)
        t = np.where(disc >= 0, (-qb - np.sqrt(np.maximum(disc, 0))) / dd, np.inf)
        best = np.minimum(best, np.where(t > 0, t, np.inf))
    return best


def box_ray_hit(box: Box, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Ray parameter of the first hit (inf if none), slab method in the box's own axes."""
    r = np.asarray(box.rotation, float)
    o = (origin - np.asarray(box.centre_m, float)) @ r
    d = dirs @ r
    h = np.asarray(box.half_extents_m, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1 = (-h - o) * inv
        t2 = (h - o) * inv
    t_near = np.nanmax(np.minimum(t1, t2), axis=-1)
    t_far = np.nanmin(np.maximum(t1, t2), axis=-1)
    hit = (t_near <= t_far) & (t_far > 0)
    return np.where(hit, np.where(t_near > 0, t_near, t_far), np.inf)


def ray_hit(occ: Occluder, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Ray parameter of the first hit on ``occ`` (inf if none)."""
    return capsule_ray_hit(occ, origin, dirs) if isinstance(occ, Capsule) else box_ray_hit(occ, origin, dirs)


class ReferenceDepthCamera:
    """Simulated rc_visard 160 looking down at the sandbox (the numpy implementation, as it was).

    Args:
        intrinsics: pinhole intrinsics (default: rc_visard 160 at 640 x 480).
        pose: camera pose in the box frame (default: 1 m above the floor, over the box centre).
        baseline_m: stereo baseline (m), 0.160 for the rc_visard 160.
        noise: the error model (``CameraNoise.ideal()`` for a perfect depth sensor).
        seed: seed of the noise and dropout generator.
        march_step_m: coarse ray-marching step (m); the crossing is then refined by bisection.
    """

    def __init__(
        self,
        intrinsics: CameraIntrinsics | None = None,
        pose: CameraPose | None = None,
        baseline_m: float = RC_VISARD_160_BASELINE_M,
        noise: CameraNoise | None = None,
        seed: int = 0,
        march_step_m: float = 0.004,
    ) -> None:
        self.intrinsics = intrinsics or CameraIntrinsics.rc_visard_160()
        self.pose = pose or CameraPose.looking_down()
        self.baseline_m = float(baseline_m)
        self.noise = noise or CameraNoise()
        self.march_step_m = float(march_step_m)
        self._rng = np.random.default_rng(seed)
        self._rays_cam = self.intrinsics.pixel_rays()
        self._fb = self.intrinsics.fx_px * self.baseline_m  # f B (px m)

    @property
    def disparity_sigma_px(self) -> float:
        """sigma_d (px) such that sigma_z(1 m) is the configured depth noise."""
        return self.noise.depth_sigma_at_1m_m * self._fb / _Z_REF_M**2

    @property
    def disparity_step_px(self) -> float:
        """Disparity quantisation step (px)."""
        return self.noise.disparity_step_px

    def depth_resolution_m(self, z_m: float | np.ndarray) -> float | np.ndarray:
        """Depth quantisation step Z^2 q_d / (f B) (m) at depth ``z_m`` (m)."""
        return np.asarray(z_m) ** 2 * self.disparity_step_px / self._fb

    def depth_sigma_m(self, z_m: float | np.ndarray) -> float | np.ndarray:
        """Depth noise sigma_z = Z^2 sigma_d / (f B) (m) at depth ``z_m`` (m)."""
        return np.asarray(z_m) ** 2 * self.disparity_sigma_px / self._fb

    # -------------------------------------------------------------- rendering
    def render(
        self,
        height_map: HeightMap,
        occluders: Sequence[Occluder] = (),
        pose: CameraPose | None = None,
    ) -> np.ndarray:
        """True depth (m along the optical axis, float64) seen from ``pose``; 0 where nothing is hit."""
        pose = pose or self.pose
        dirs = self._rays_cam @ pose.rotation.T  # box frame, camera-z component = 1
        origin = pose.position_m
        t = self._surface_hit(height_map, origin, dirs)
        for occ in occluders:
            # Only the pixels inside the occluder's projected bounding box can see it.
            v0, v1, u0, u1 = self._pixel_bounds(occ, pose)
            if v1 > v0 and u1 > u0:
                sub = t[v0:v1, u0:u1]
                np.minimum(sub, ray_hit(occ, origin, dirs[v0:v1, u0:u1]), out=sub)
        # Camera-frame z of origin + t dirs is t itself (rays are scaled to unit camera z).
        return np.where(np.isfinite(t), t, 0.0)

    def _pixel_bounds(self, occ: Occluder, pose: CameraPose) -> tuple[int, int, int, int]:
        """Pixel rows/columns ``(v0, v1, u0, u1)`` that contain the occluder's projection."""
        intr = self.intrinsics
        full = (0, intr.height_px, 0, intr.width_px)
        if isinstance(occ, Capsule):
            ends = np.array([occ.p0_m, occ.p1_m], float)
            lo, hi = ends.min(axis=0) - occ.radius_m, ends.max(axis=0) + occ.radius_m
        elif isinstance(occ, Box):
            r = np.asarray(occ.rotation, float)
            ext = np.abs(r) @ np.asarray(occ.half_extents_m, float)
            c = np.asarray(occ.centre_m, float)
            lo, hi = c - ext, c + ext
        else:
            return full
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        pc = pose.to_camera(corners)
        if np.any(pc[:, 2] <= 1e-6):
            return full  # reaches behind the camera: test every pixel
        u, v = intr.project(pc)
        u0 = max(int(math.floor(u.min())) - 1, 0)
        u1 = min(int(math.ceil(u.max())) + 2, intr.width_px)
        v0 = max(int(math.floor(v.min())) - 1, 0)
        v1 = min(int(math.ceil(v.max())) + 2, intr.height_px)
        return v0, v1, u0, u1

    def _surface_hit(self, hm: HeightMap, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
        """Ray parameter (= camera depth, m) of each pixel's first surface crossing; inf if none.

        Each ray starts just above an upper bound of the surface along its own path (the height map
        dilated by the largest horizontal travel of any ray over the height range), so over the
        mostly smooth bed it brackets the crossing within a step or two; rays that have crossed
        leave the march. The bracket is then refined by bisection and a final secant step.
        """
        g = hm.grid
        z_map = np.ascontiguousarray(hm.z_m, dtype=np.float32)
        shape = dirs.shape[:-1]
        d = dirs.reshape(-1, 3)
        dz = d[:, 2]
        z_top = float(z_map.max()) + 1e-3
        z_bot = float(z_map.min()) - 1e-3
        # Map coordinates are affine in the ray parameter t: m = m0 + t * dm.
        mx0 = (origin[0] - g.origin_x_m) / g.cell_m - 0.5
        my0 = (origin[1] - g.origin_y_m) / g.cell_m - 0.5
        dmx = d[:, 0] / g.cell_m
        dmy = d[:, 1] / g.cell_m
        t_hit = np.full(dz.shape, np.inf)
        down = dz < -1e-9
        idx = np.flatnonzero(down)
        if idx.size == 0:
            return t_hit.reshape(shape)
        inv = 1.0 / dz[idx]
        t_a = (z_top - origin[2]) * inv  # ray parameter at z_top and at z_bot
        t_b = (z_bot - origin[2]) * inv
        # Rays whose path over the height range stays off the grid see nothing.
        xa, xb = mx0 + t_a * dmx[idx], mx0 + t_b * dmx[idx]
        ya, yb = my0 + t_a * dmy[idx], my0 + t_b * dmy[idx]
        on = ~(
            (np.maximum(xa, xb) < -0.5) | (np.minimum(xa, xb) > g.nx - 0.5)
            | (np.maximum(ya, yb) < -0.5) | (np.minimum(ya, yb) > g.ny - 0.5)
        )
        on = np.flatnonzero(on)  # integer gathers are about three times faster than masks
        idx, t_a, t_b, inv = idx[on], t_a[on], t_b[on], inv[on]
        if idx.size == 0:
            return t_hit.reshape(shape)
        # Upper bound of the surface along each ray: the map dilated by the ray's horizontal travel,
        # sampled at the ray's mid-height point clamped onto the grid (still within the travel).
        # Near-vertical rays (the image centre) travel little, so rays are grouped by their own
        # travel and each group uses the tightest dilation that still covers it.
        travel = np.hypot(xa - xb, ya - yb)[on] + 2.0  # cells
        ox, oy, oz = mx0, my0, float(origin[2])
        ax, ay, az = dmx[idx], dmy[idx], dz[idx]  # per-ray slopes of the live rays
        t_mid = 0.5 * (t_a + t_b)
        sx = np.clip(ox + t_mid * ax, 0, g.nx - 1)
        sy = np.clip(oy + t_mid * ay, 0, g.ny - 1)
        z_up = np.empty(idx.size)
        radius = 4
        todo = np.ones(idx.size, dtype=bool)
        while todo.any():
            grp = todo & (travel <= radius)
            if grp.any():
                k = 2 * radius + 1
                bound = cv2.dilate(z_map, np.ones((k, k), np.uint8), borderType=cv2.BORDER_REPLICATE)
                todo &= ~grp
                grp = np.flatnonzero(grp)
                z_up[grp] = self._sample(bound, sx[grp], sy[grp], -1e3)
            radius *= 2
        z_start = np.minimum(np.maximum(z_up, z_bot) + 1e-3, z_top)
        t0 = (z_start - oz) * inv
        dt = -self.march_step_m * inv  # t per vertical march step (> 0)
        n_max = int(math.ceil((z_top - z_bot) / self.march_step_m)) + 1

        def gap(t, bx, by, bz):
            return oz + t * bz - self._sample(z_map, ox + t * bx, oy + t * by, -1e3)

        n = idx.size
        lo_out, hi_out = t0.copy(), t0.copy()
        glo_out, ghi_out = np.zeros(n), np.zeros(n)
        found = np.zeros(n, dtype=bool)
        g0 = gap(t0, ax, ay, az)
        # A start already below the surface (round-off at the bound) is a hit at the start.
        found[g0 <= 0] = True
        act = np.flatnonzero(g0 > 0)
        lo, g_lo = t0[act], g0[act]
        bx, by, bz, bdt, bend = ax[act], ay[act], az[act], dt[act], t_b[act]
        for _ in range(n_max):
            if act.size == 0:
                break
            t = lo + bdt
            gk = gap(t, bx, by, bz)
            hit = gk <= 0
            h = np.flatnonzero(hit)
            if h.size:
                a = act[h]
                lo_out[a], hi_out[a] = lo[h], t[h]
                glo_out[a], ghi_out[a] = g_lo[h], gk[h]
                found[a] = True
            keep = np.flatnonzero(~hit & (t < bend))
            act, lo, g_lo = act[keep], t[keep], gk[keep]
            bx, by, bz, bdt, bend = bx[keep], by[keep], bz[keep], bdt[keep], bend[keep]
        f = np.flatnonzero(found)
        lo, hi, g_lo, g_hi = lo_out[f], hi_out[f], glo_out[f], ghi_out[f]
        bx, by, bz = ax[f], ay[f], az[f]
        for _ in range(6):  # bisection, then one secant step in the final bracket
            mid = 0.5 * (lo + hi)
            gm = gap(mid, bx, by, bz)
            under = gm <= 0
            hi = np.where(under, mid, hi)
            g_hi = np.where(under, gm, g_hi)
            lo = np.where(under, lo, mid)
            g_lo = np.where(under, g_lo, gm)
        denom = g_lo - g_hi
        frac = np.where(denom > 0, g_lo / np.where(denom > 0, denom, 1.0), 0.5)
        t_hit[idx[f]] = lo + np.clip(frac, 0.0, 1.0) * (hi - lo)
        return t_hit.reshape(shape)

    @staticmethod
    def _sample(img: np.ndarray, mx: np.ndarray, my: np.ndarray, outside: float) -> np.ndarray:
        """Bilinear samples (float32, as ``img``) of ``img`` at map coordinates (cell units) ``mx``,
        ``my``; ``outside`` off it."""
        n = mx.size
        w = 4096  # cv2.remap wants maps below 32767 px a side
        rows = max(1, -(-n // w))
        maps = np.empty((2, rows * w), dtype=np.float32)
        maps[:, n:] = 0.0  # the tail of the last map row samples anything on the map
        maps[0, :n] = mx  # rounded to float32 on assignment
        maps[1, :n] = my
        out = cv2.remap(img, maps[0].reshape(rows, w), maps[1].reshape(rows, w), cv2.INTER_LINEAR,
                        borderMode=cv2.BORDER_CONSTANT, borderValue=outside)
        return out.reshape(-1)[:n]

    # -------------------------------------------------------------- capture
    def capture(self, height_map: HeightMap, occluders: Sequence[Occluder] = ()) -> np.ndarray:
        """One depth frame: float32 metres along the optical axis, 0 = invalid."""
        nz = self.noise
        depth = self.render(height_map, occluders)
        valid = depth > 0
        if nz.stereo_occlusion and self.baseline_m > 0:
            valid &= self._seen_by_right(depth, height_map, occluders)
        disp = np.where(valid, self._fb / np.where(valid, depth, 1.0), 0.0)
        if nz.window_px > 1:
            k = (int(nz.window_px), int(nz.window_px))
            w = cv2.blur(valid.astype(np.float32), k)
            s = cv2.blur(disp.astype(np.float32), k)
            disp = np.where(valid, s / np.maximum(w, 1e-6), 0.0)
        if self.disparity_sigma_px > 0:
            disp = disp + self._rng.normal(0.0, self.disparity_sigma_px, disp.shape)
        if self.disparity_step_px > 0:
            disp = np.round(disp / self.disparity_step_px) * self.disparity_step_px
        if nz.dropout_fraction > 0:
            valid &= self._rng.random(disp.shape) >= nz.dropout_fraction
        valid &= disp > 0
        out = np.where(valid, self._fb / np.where(valid, disp, 1.0), 0.0)
        return out.astype(np.float32)

    def _seen_by_right(
        self, depth: np.ndarray, hm: HeightMap, occluders: Sequence[Occluder]
    ) -> np.ndarray:
        """True where the point seen in the (left) image is also visible from the right camera."""
        right = self.pose.shifted(np.array([self.baseline_m, 0.0, 0.0]))
        depth_r = self.render(hm, occluders, right)
        p_box = self.pose.to_box(self._rays_cam * depth[..., None])
        p_r = right.to_camera(p_box)
        p_r[..., 2] = np.where(depth > 0, p_r[..., 2], 1.0)  # keep the projection finite
        u, v = self.intrinsics.project(p_r)
        ui = np.rint(np.clip(u, -1, depth.shape[1])).astype(int)
        vi = np.rint(np.clip(v, -1, depth.shape[0])).astype(int)
        inside = (ui >= 0) & (ui < depth.shape[1]) & (vi >= 0) & (vi < depth.shape[0]) & (depth > 0)
        seen = np.zeros(depth.shape, dtype=bool)
        dr = depth_r[np.clip(vi, 0, depth.shape[0] - 1), np.clip(ui, 0, depth.shape[1] - 1)]
        # Visible if nothing in the right view is clearly in front of the point (3 mm + 0.5 %).
        seen[inside] = (dr[inside] > 0) & (dr[inside] >= p_r[..., 2][inside] * 0.995 - 3e-3)
        return seen
