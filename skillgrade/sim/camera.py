"""A simulated stereo depth camera over the sandbox (DESIGN §4, "Depth camera"; paper Sec. V).

The paper measures the sand with a Roboception rc_visard 160 about 1 m above the box. The model:

1. **Render** the true depth of the height map (and of any occluders: the tool and arm as simple
   capsules and boxes) by marching each pixel's ray down through the height field (bilinear
   surface, sampled exactly as ``cv2.remap`` samples it) and refining the crossing by bisection.
   Each ray starts just above an upper bound of the surface along its own path (the map dilated
   by that ray's horizontal travel over the height range), so on a smooth bed it crosses within a
   step or two; occluders are only tested in the pixels of their projected bounding box. The
   loops are numba kernels (:mod:`skillgrade.sim.ray_march`).
2. **Stereo occlusion**: points the right camera (baseline 160 mm along the image x axis) cannot see
   are invalid, which leaves the occlusion bands beside steps and the tool's shadow.
3. **Matching-window blur**: block matching averages disparity over its window (5-7 px).
4. **Disparity noise** ``sigma_d`` (px), so depth noise grows as ``sigma_z = Z^2 sigma_d / (f B)``;
   defaults give 1.5 mm at 1 m (DESIGN §4: accuracy about 1.5 mm at 1 m).
5. **Quantisation** of disparity in steps of 1/16 px (the rc_visard's disparity images carry
   disparity x 16: GenICam ``Scan3dCoordinateScale`` = 0.0625 in its manual): depth resolution
   ``Z^2 q_d / (f B)``, 0.36 mm at 1 m at 1280 px (DESIGN's 0.4 mm), 0.72 mm at 640 px.
6. **Dropouts**: a random fraction of pixels is invalid.

Output: float32 metres along the optical axis, 0 where invalid (as the camera reports). The
processing back to a height map is :mod:`skillgrade.perception.depth_to_heightmap`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from skillgrade.perception.camera_model import (
    RC_VISARD_160_BASELINE_M,
    CameraIntrinsics,
    CameraPose,
)
from skillgrade.sim import occluders, ray_march, stereo_check
from skillgrade.world_model.heightmap import HeightMap

_Z_REF_M = 1.0  # datasheet figures are quoted at 1 m


@dataclass(frozen=True)
class CameraNoise:
    """Error model of the stereo depth.

    Attributes:
        depth_sigma_at_1m_m: depth noise at 1 m (m); sets the disparity noise sigma_d (px).
        disparity_step_px: disparity quantisation (px), 0 = none.
        window_px: matching window (px), 0 or 1 = no blur.
        dropout_fraction: fraction of pixels randomly invalid (-).
        stereo_occlusion: invalidate points the second camera cannot see.
    """

    depth_sigma_at_1m_m: float = 1.5e-3
    disparity_step_px: float = 1.0 / 16.0
    window_px: int = 5
    dropout_fraction: float = 0.005
    stereo_occlusion: bool = True

    @classmethod
    def ideal(cls) -> CameraNoise:
        """No noise, quantisation, blur or dropouts (geometry and occlusion only)."""
        return cls(0.0, 0.0, 0, 0.0, True)


@dataclass(frozen=True)
class Capsule:
    """A capsule occluder: segment ``p0_m``-``p1_m`` (m, box frame) swept by ``radius_m`` (m)."""

    p0_m: tuple[float, float, float]
    p1_m: tuple[float, float, float]
    radius_m: float

    def ray_hit(self, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
        """Ray parameter of the first hit (inf if none) for rays ``origin + t dirs`` (``(h, w, 3)``)."""
        t = np.full(dirs.shape[:-1], np.inf)
        self.lower_hits(t, origin, dirs, (0, t.shape[0], 0, t.shape[1]))
        return t

    def lower_hits(self, t: np.ndarray, origin: np.ndarray, dirs: np.ndarray,
                   pixels: tuple[int, int, int, int]) -> None:
        """Lower ``t`` (h, w) to this capsule's hits in the pixels ``(v0, v1, u0, u1)`` of ``dirs``."""
        a = np.asarray(self.p0_m, float)
        b = np.asarray(self.p1_m, float)
        r = self.radius_m
        # The per-capsule scalars as the numpy implementation formed them (bit-identical hits).
        ab = b - a
        ab2 = float(ab @ ab)
        oa = origin - a
        o_ab = float(oa @ ab)
        qc = float(oa @ oa) - o_ab**2 / ab2 - r * r if ab2 > 0 else 0.0
        oc2 = [float((origin - c) @ (origin - c)) - r * r for c in (a, b)]
        occluders.capsule_hits(t, dirs, *pixels, np.asarray(origin, float), a, b, ab, ab2, o_ab, oa, qc,
                               float(r), oc2[0], oc2[1])


@dataclass(frozen=True)
class Box:
    """An oriented box occluder: centre (m), half extents (m), rotation (box axes in the box frame)."""

    centre_m: tuple[float, float, float]
    half_extents_m: tuple[float, float, float]
    rotation: tuple = field(default=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))

    def ray_hit(self, origin: np.ndarray, dirs: np.ndarray) -> np.ndarray:
        """Ray parameter of the first hit (inf if none) for rays ``origin + t dirs`` (``(h, w, 3)``)."""
        t = np.full(dirs.shape[:-1], np.inf)
        self.lower_hits(t, origin, dirs, (0, t.shape[0], 0, t.shape[1]))
        return t

    def lower_hits(self, t: np.ndarray, origin: np.ndarray, dirs: np.ndarray,
                   pixels: tuple[int, int, int, int]) -> None:
        """Lower ``t`` (h, w) to this box's hits in the pixels ``(v0, v1, u0, u1)`` of ``dirs``
        (slab method in the box's own axes)."""
        r = np.asarray(self.rotation, float)
        o = (origin - np.asarray(self.centre_m, float)) @ r
        h = np.asarray(self.half_extents_m, float)
        occluders.box_hits(t, dirs, *pixels, np.ascontiguousarray(r), -h - o, h - o)


Occluder = Capsule | Box


class DepthCamera:
    """Simulated rc_visard 160 looking down at the sandbox.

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
        self._dirs_cache: dict[bytes, np.ndarray] = {}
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
        dirs = self._box_rays(pose)
        origin = pose.position_m
        t = self._surface_hit(height_map, origin, dirs)
        for occ in occluders:
            # Only the pixels inside the occluder's projected bounding box can see it.
            v0, v1, u0, u1 = self._pixel_bounds(occ, pose)
            if v1 > v0 and u1 > u0:
                occ.lower_hits(t, origin, dirs, (v0, v1, u0, u1))
        # Camera-frame z of origin + t dirs is t itself (rays are scaled to unit camera z).
        t[~np.isfinite(t)] = 0.0
        return t

    def _box_rays(self, pose: CameraPose) -> np.ndarray:
        """``(h, w, 3)`` pixel rays in the box frame (camera-z component 1), cached per rotation
        (the stereo pair shares one)."""
        key = pose.rotation.tobytes()
        if key not in self._dirs_cache:
            if len(self._dirs_cache) > 4:
                self._dirs_cache.clear()
            self._dirs_cache[key] = np.ascontiguousarray(self._rays_cam @ pose.rotation.T)
        return self._dirs_cache[key]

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

    def _surface_hit(self, hm: HeightMap, origin: np.ndarray, dirs: np.ndarray,
                     bracket: np.ndarray | None = None) -> np.ndarray:
        """Ray parameter (= camera depth, m) of each pixel's first surface crossing; inf if none.

        Each ray starts just above an upper bound of the surface along its own path (the height map
        dilated by the ray's horizontal travel over the height range, in radii of 4, 8, 16, ...
        cells, the tightest that covers it), so over the mostly smooth bed it brackets the crossing
        within a step or two. The bracket is then refined by bisection and a final secant step
        (:func:`skillgrade.sim.ray_march.march_rays`), unless ``bracket`` (``(h * w, 4)``) is given
        to receive the coarse brackets instead (the crossing is then -1 where one is bracketed).
        """
        g = hm.grid
        z_map = np.ascontiguousarray(hm.z_m, dtype=np.float32)
        d = dirs.reshape(-1, 3)
        z_top = float(z_map.max()) + 1e-3
        z_bot = float(z_map.min()) - 1e-3
        # Map coordinates are affine in the ray parameter t: m = m0 + t * dm.
        mx0 = (origin[0] - g.origin_x_m) / g.cell_m - 0.5
        my0 = (origin[1] - g.origin_y_m) / g.cell_m - 0.5
        oz = float(origin[2])
        levels = np.empty(d.shape[0], dtype=np.int8)
        top = ray_march.ray_levels(d, oz, mx0, my0, g.cell_m, g.nx, g.ny, z_top, z_bot, levels)
        t_hit = np.empty(d.shape[0])
        if top < 0:
            t_hit[:] = np.inf
            return t_hit.reshape(dirs.shape[:-1])
        bounds = np.empty((top + 1, *z_map.shape), dtype=np.float32)
        for level in range(top + 1):
            k = 2 * (4 << level) + 1
            cv2.dilate(z_map, np.ones((k, k), np.uint8), dst=bounds[level], borderType=cv2.BORDER_REPLICATE)
        n_max = int(math.ceil((z_top - z_bot) / self.march_step_m)) + 1
        refine = bracket is None
        ray_march.march_rays(z_map, bounds, levels, d, np.asarray(origin, float), mx0, my0, g.cell_m,
                             z_top, z_bot, self.march_step_m, n_max, t_hit, refine,
                             np.empty((0, 4)) if refine else bracket)
        return t_hit.reshape(dirs.shape[:-1])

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
        """True where the point seen in the (left) image is also visible from the right camera.

        The right view is marched to coarse brackets only; a crossing is refined where its bracket
        cannot decide the visibility test (:func:`skillgrade.sim.stereo_check.seen_by_right`).
        """
        right = self.pose.shifted(np.array([self.baseline_m, 0.0, 0.0]))
        dirs = self._box_rays(right)
        bracket = np.empty((depth.size, 4))
        t_surf = self._surface_hit(hm, right.position_m, dirs, bracket).reshape(-1)
        t_occ = np.full(depth.shape, np.inf)
        for occ in occluders:
            v0, v1, u0, u1 = self._pixel_bounds(occ, right)
            if v1 > v0 and u1 > u0:
                occ.lower_hits(t_occ, right.position_m, dirs, (v0, v1, u0, u1))
        g = hm.grid
        intr = self.intrinsics
        seen = np.empty(depth.shape, dtype=bool)
        stereo_check.seen_by_right(
            depth, self._rays_cam, self.pose.rotation, self.pose.position_m, right.rotation,
            right.position_m, intr.fx_px, intr.fy_px, intr.cx_px, intr.cy_px, t_surf, t_occ.reshape(-1),
            np.ascontiguousarray(hm.z_m, dtype=np.float32), bracket, dirs.reshape(-1, 3),
            (right.position_m[0] - g.origin_x_m) / g.cell_m - 0.5,
            (right.position_m[1] - g.origin_y_m) / g.cell_m - 0.5, g.cell_m, seen)
        return seen
