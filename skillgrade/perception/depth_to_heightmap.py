"""Depth image -> height map: the OpenCV processing shared by the real and the simulated camera.

The measured profile of the paper (Sec. III, "World Model") is read from a height map that this
pipeline builds from one depth frame, taken between iterations with the arm out of view
(DESIGN §4, "Processing"):

1. **mask** invalid pixels (0, negative or non-finite depth);
2. **inpaint** them with ``cv2.INPAINT_TELEA``, never on float metres (OpenCV 5.1's Telea adds an
   error of about +-1.4 in the image's own unit, garbage in metres, +-1.4 mm in millimetres), but
   on the median-removed depth in 10 um units (:data:`INPAINT_UNIT_M`);
3. **median blur** (3 or 5 px, the sizes OpenCV supports for float images) against speckle;
4. **deproject** every pixel with the intrinsics and the camera pose into the box frame, point by
   point (no floor homography, which would shift raised sand by parallax);
5. **bin** the points onto the grid (mean height per cell); steps 4-5 are one numba kernel;
6. **fill** cells that received no point by inpainting the height map (same units).

The grading profile is then ``HeightMap.profile_along_x(y, tool_width)``, averaged across the tool.
"""

from __future__ import annotations

import cv2
import numba
import numpy as np

from skillgrade.perception.camera_model import CameraIntrinsics, CameraPose
from skillgrade.world_model.heightmap import GridSpec, HeightMap


#: Working unit of the inpainting (m). Measured on OpenCV 5.1: ``INPAINT_TELEA`` on float32 adds an
#: error of about +-1.4 *in whatever unit the image is in* (a constant 0.95 m field comes back as
#: -0.45..2.31 m in metres and 948.6..951.4 in millimetres). Millimetres are therefore not enough;
#: with the median removed and 10 um units the error is about +-0.014 mm.
INPAINT_UNIT_M = 1e-5


def inpaint_mm(values_m: np.ndarray, invalid: np.ndarray, radius_px: float = 3.0) -> np.ndarray:
    """Fill ``invalid`` entries of a float image (m) by Telea inpainting; metres in and out.

    Named for DESIGN §4's rule (never inpaint float metres): the values are offset by their median
    and inpainted in units of ``INPAINT_UNIT_M`` (10 um, finer than mm, see above). Valid entries
    are returned unchanged.
    """
    invalid = np.asarray(invalid, dtype=bool)
    out = np.asarray(values_m, dtype=np.float64).copy()
    if not invalid.any():
        return out
    if invalid.all():
        raise ValueError("nothing valid to inpaint from")
    ref = float(np.median(out[~invalid]))
    work = np.where(invalid, 0.0, (out - ref) / INPAINT_UNIT_M).astype(np.float32)
    filled = cv2.inpaint(work, invalid.astype(np.uint8), float(radius_px), cv2.INPAINT_TELEA)
    out[invalid] = filled[invalid].astype(np.float64) * INPAINT_UNIT_M + ref
    return out


@numba.njit(cache=True)
def _deproject_and_bin(depth, rays_box, position, origin_x, origin_y, cell, nx, ny, total, count):
    """Add each pixel's box-frame point (``position + ray * depth``, m) to its grid cell: ``total``
    sums the heights (m) and ``count`` the points of each cell (flat, row-major), in pixel order
    (the sums of ``np.bincount``). Points off the grid or not finite are dropped."""
    h, w = depth.shape
    for v in range(h):
        for u in range(w):
            d = depth[v, u]
            x = position[0] + rays_box[v, u, 0] * d
            y = position[1] + rays_box[v, u, 1] * d
            z = position[2] + rays_box[v, u, 2] * d
            ix = np.floor((x - origin_x) / cell)
            iy = np.floor((y - origin_y) / cell)
            if 0 <= ix < nx and 0 <= iy < ny and np.isfinite(z):
                k = int(iy) * nx + int(ix)
                total[k] += z
                count[k] += 1


class DepthToHeightMap:
    """The depth-to-height-map pipeline for one camera.

    Args:
        intrinsics: the depth image's pinhole intrinsics.
        camera_pose: camera -> box frame transform.
        grid: the height map's grid (box frame).
        median_px: median filter aperture (3 or 5; 0 or 1 = none).
        inpaint_radius_px: Telea neighbourhood radius (px).
    """

    def __init__(
        self,
        intrinsics: CameraIntrinsics,
        camera_pose: CameraPose,
        grid: GridSpec,
        median_px: int = 5,
        inpaint_radius_px: float = 3.0,
    ) -> None:
        if median_px not in (0, 1, 3, 5):
            raise ValueError("median_px must be 0, 1, 3 or 5 (OpenCV float median)")
        self.intrinsics = intrinsics
        self.camera_pose = camera_pose
        self.grid = grid
        self.median_px = median_px
        self.inpaint_radius_px = inpaint_radius_px
        # Box-frame pixel rays, scaled to unit camera z.
        self._rays_box = np.ascontiguousarray(intrinsics.pixel_rays() @ camera_pose.rotation.T)

    def clean_depth(self, depth_m: np.ndarray) -> np.ndarray:
        """Steps 1-3: mask, inpaint, median blur; returns depth (m, float64)."""
        d = np.asarray(depth_m, dtype=np.float64)
        if d.shape != (self.intrinsics.height_px, self.intrinsics.width_px):
            raise ValueError(f"depth image has shape {d.shape}, intrinsics expect "
                             f"{(self.intrinsics.height_px, self.intrinsics.width_px)}")
        invalid = ~np.isfinite(d) | (d <= 0)
        d = inpaint_mm(np.where(invalid, 0.0, d), invalid, self.inpaint_radius_px)
        if self.median_px > 1:
            # float32 in mm keeps 0.1 um resolution at 1 m; the median itself is exact.
            mm = cv2.medianBlur((d * 1000.0).astype(np.float32), self.median_px)
            d = mm.astype(np.float64) / 1000.0
        return d

    def bin_depth(self, depth_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Steps 4-5: deproject a cleaned depth image (m) and bin its points; mean height (m) and
        point count per grid cell, nan where no point fell."""
        g = self.grid
        total = np.zeros(g.nx * g.ny)
        count = np.zeros(g.nx * g.ny, dtype=np.int64)
        _deproject_and_bin(np.ascontiguousarray(depth_m, dtype=float), self._rays_box,
                           self.camera_pose.position_m, g.origin_x_m, g.origin_y_m, g.cell_m, g.nx,
                           g.ny, total, count)
        total, count = total.reshape(g.shape), count.reshape(g.shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            z = np.where(count > 0, total / np.maximum(count, 1), np.nan)
        return z, count

    def process(self, depth_m: np.ndarray) -> HeightMap:
        """Depth frame (m, 0 = invalid) -> height map of the grid (m above the box floor)."""
        d = self.clean_depth(depth_m)
        z, count = self.bin_depth(d)
        empty = count == 0
        if empty.all():
            raise ValueError("no depth point fell on the grid")
        z = inpaint_mm(np.where(empty, 0.0, z), empty, self.inpaint_radius_px)
        return HeightMap(self.grid, z)
