"""Depth -> height map pipeline: inpainting in mm, and the camera round trip."""

import numpy as np
import pytest

from skillgrade.perception.depth_to_heightmap import DepthToHeightMap, inpaint_mm
from skillgrade.sim.camera import CameraNoise, DepthCamera
from skillgrade.world_model.heightmap import GridSpec, HeightMap


def test_inpainted_values_stay_within_their_neighbours_range():
    rng = np.random.default_rng(0)
    depth = 0.9 + 0.01 * rng.random((60, 80))
    holes = np.zeros_like(depth, dtype=bool)
    holes[20:26, 30:37] = True
    holes[rng.random(depth.shape) < 0.02] = True
    out = inpaint_mm(np.where(holes, 0.0, depth), holes)
    ring = np.zeros_like(holes)
    ring[16:30, 26:41] = True
    ring &= ~holes
    block = out[20:26, 30:37]
    assert depth[ring].min() - 2e-5 <= block.min() and block.max() <= depth[ring].max() + 2e-5
    np.testing.assert_array_equal(out[~holes], depth[~holes])


def test_inpainting_a_constant_field_returns_the_constant():
    # Raw TELEA on this field errs by ~1.4 mm in mm units and ~1.4 m in metres (OpenCV 5.1).
    depth = np.full((40, 40), 0.95)
    holes = np.zeros_like(depth, dtype=bool)
    holes[15:20, 15:20] = True
    out = inpaint_mm(np.where(holes, 0.0, depth), holes)
    np.testing.assert_allclose(out[holes], 0.95, atol=2e-5)


GRID = GridSpec.covering(0.85, 0.66, 0.0025)
X, Y = np.meshgrid(GRID.x_centres_m, GRID.y_centres_m)
SURFACE = HeightMap(GRID, 0.10 + 0.02 * np.sin(2 * np.pi * X / 0.4) * np.cos(2 * np.pi * Y / 0.5))


def round_trip_rms_mm(noise: CameraNoise) -> float:
    cam = DepthCamera(noise=noise, seed=1)
    out = DepthToHeightMap(cam.intrinsics, cam.pose, GRID).process(cam.capture(SURFACE))
    m = int(0.05 / GRID.cell_m)  # away from the walls
    e = (out.z_m - SURFACE.z_m)[m:-m, m:-m]
    return float(np.sqrt(np.mean(e**2)) * 1e3)


def test_round_trip_noise_free():
    assert round_trip_rms_mm(CameraNoise.ideal()) <= 0.5


def test_round_trip_default_noise():
    assert round_trip_rms_mm(CameraNoise()) <= 1.5


def test_profile_over_tool_width():
    cam = DepthCamera(noise=CameraNoise(), seed=3)
    hm = DepthToHeightMap(cam.intrinsics, cam.pose, GRID).process(cam.capture(SURFACE))
    p = hm.profile_along_x(0.33, 0.15, (0.1, 0.75))
    truth = SURFACE.profile_along_x(0.33, 0.15, (0.1, 0.75))
    assert np.sqrt(np.mean((p.z_m - truth.z_m) ** 2)) < 1e-3


def test_rejects_wrong_image_size():
    cam = DepthCamera()
    with pytest.raises(ValueError):
        DepthToHeightMap(cam.intrinsics, cam.pose, GRID).process(np.zeros((10, 10)))


# ---------------------------------------------------------------- the kernel against the oracle
from pathlib import Path  # noqa: E402

from skillgrade.sim.camera import Capsule  # noqa: E402
from tests.perception.reference.depth_ref import ReferenceDepthToHeightMap  # noqa: E402

RECORDED = Path(__file__).parents[1] / "sim" / "data" / "camera" / "mid_pass_height_map.npz"
ARM = [Capsule((0.30, 0.33, 0.14), (0.36, 0.33, 0.30), 0.035),
       Capsule((0.36, 0.33, 0.30), (0.55, 0.40, 0.55), 0.045)]


@pytest.mark.parametrize("occluders", [(), ARM], ids=["clear", "arm"])
@pytest.mark.parametrize("noise", [CameraNoise(), CameraNoise.ideal()], ids=["noisy", "ideal"])
def test_processing_equals_the_numpy_pipeline(noise, occluders):
    # A frame of the recorded mid-pass surface (tests/sim/data/camera), and of the sine bed.
    recorded = HeightMap(GRID, np.load(RECORDED)["z_m"].astype(float))
    cam = DepthCamera(noise=noise, seed=4)
    for surface in (recorded, SURFACE):
        depth = cam.capture(surface, occluders)
        new = DepthToHeightMap(cam.intrinsics, cam.pose, GRID)
        ref = ReferenceDepthToHeightMap(cam.intrinsics, cam.pose, GRID)
        cleaned = new.clean_depth(depth)
        z, count = new.bin_depth(cleaned)
        z_ref, count_ref = ref.bin_points(ref.points_box(cleaned))
        np.testing.assert_array_equal(count, count_ref)
        np.testing.assert_array_equal(z, z_ref)  # bit-identical: same sums in the same order
        np.testing.assert_array_equal(new.process(depth).z_m, ref.process(depth).z_m)


def test_the_binning_comparison_can_fail():
    # Half a cell's shift of the grid moves points between cells: the equality above is sharp.
    cam = DepthCamera(noise=CameraNoise.ideal())
    cleaned = DepthToHeightMap(cam.intrinsics, cam.pose, GRID).clean_depth(cam.capture(SURFACE))
    shifted = GridSpec(GRID.nx, GRID.ny, GRID.cell_m, GRID.origin_x_m + GRID.cell_m / 2, GRID.origin_y_m)
    z, _ = DepthToHeightMap(cam.intrinsics, cam.pose, shifted).bin_depth(cleaned)
    ref = ReferenceDepthToHeightMap(cam.intrinsics, cam.pose, GRID)
    z_ref, _ = ref.bin_points(ref.points_box(cleaned))
    assert not np.array_equal(z, z_ref)
