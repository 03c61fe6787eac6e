"""The depth-to-height-map pipeline's numpy implementation before the numba kernel (issue 12, "the oracle").

Moved here unchanged in behaviour from ``skillgrade/perception/depth_to_heightmap.py``: the
deprojection of every pixel and the binning by ``np.bincount``. Tests run the package's pipeline
against it; it is not part of the package.
"""

from __future__ import annotations

import cv2
import numpy as np

from skillgrade.perception.camera_model import CameraIntrinsics, CameraPose
from skillgrade.perception.depth_to_heightmap import inpaint_mm
from skillgrade.world_model.heightmap import GridSpec, HeightMap


class ReferenceDepthToHeightMap:
    """The depth-to-height-map pipeline for one camera (the numpy implementation, as it was).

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
        self._rays_box = intrinsics.pixel_rays() @ camera_pose.rotation.T  # camera-z scaled rays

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

    def points_box(self, depth_m: np.ndarray) -> np.ndarray:
        """Step 4: box-frame points ``(h, w, 3)`` (m) of a cleaned depth image (m)."""
        return self.camera_pose.position_m + self._rays_box * np.asarray(depth_m, float)[..., None]

    def bin_points(self, points_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Step 5: mean height (m) and point count per grid cell; cells without points hold nan."""
        g = self.grid
        p = points_m.reshape(-1, 3)
        ix = np.floor((p[:, 0] - g.origin_x_m) / g.cell_m).astype(np.int64)
        iy = np.floor((p[:, 1] - g.origin_y_m) / g.cell_m).astype(np.int64)
        ok = (ix >= 0) & (ix < g.nx) & (iy >= 0) & (iy < g.ny) & np.isfinite(p[:, 2])
        flat = iy[ok] * g.nx + ix[ok]
        count = np.bincount(flat, minlength=g.nx * g.ny).reshape(g.shape)
        total = np.bincount(flat, weights=p[ok, 2], minlength=g.nx * g.ny).reshape(g.shape)
        with np.errstate(invalid="ignore", divide="ignore"):
            z = np.where(count > 0, total / np.maximum(count, 1), np.nan)
        return z, count

    def process(self, depth_m: np.ndarray) -> HeightMap:
        """Depth frame (m, 0 = invalid) -> height map of the grid (m above the box floor)."""
        d = self.clean_depth(depth_m)
        z, count = self.bin_points(self.points_box(d))
        empty = count == 0
        if empty.all():
            raise ValueError("no depth point fell on the grid")
        z = inpaint_mm(np.where(empty, 0.0, z), empty, self.inpaint_radius_px)
        return HeightMap(self.grid, z)
