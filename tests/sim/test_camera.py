"""Simulated depth camera: geometry, occlusion, noise growing as Z^2, determinism."""

import numpy as np
import pytest

from skillgrade.perception.camera_model import CameraIntrinsics, CameraPose
from skillgrade.sim.camera import Box, CameraNoise, Capsule, DepthCamera
from skillgrade.world_model.heightmap import GridSpec, HeightMap

GRID = GridSpec.covering(0.85, 0.66, 0.005)
SMALL = CameraIntrinsics.rc_visard_160(320)


def flat(z=0.1):
    return HeightMap(GRID, np.full(GRID.shape, z))


def test_ideal_camera_sees_a_flat_bed_at_its_distance():
    cam = DepthCamera(SMALL, noise=CameraNoise.ideal())
    d = cam.capture(flat(0.1))
    centre = d[SMALL.height_px // 2 - 5 : SMALL.height_px // 2 + 5, SMALL.width_px // 2 - 5 : SMALL.width_px // 2 + 5]
    assert d.dtype == np.float32
    np.testing.assert_allclose(centre, 0.9, atol=2e-5)
    assert (d == 0).any()  # rays beyond the box see nothing


def test_noise_grows_as_depth_squared():
    stds = []
    for z_cam in (0.7, 1.4):
        noise = CameraNoise(disparity_step_px=0.0, window_px=0, dropout_fraction=0.0)
        cam = DepthCamera(SMALL, CameraPose.looking_down(z_m=z_cam), noise=noise, seed=2)
        d = cam.capture(flat(0.0)).astype(float)
        c = d[SMALL.height_px // 2 - 20 : SMALL.height_px // 2 + 20, SMALL.width_px // 2 - 20 : SMALL.width_px // 2 + 20]
        stds.append(c.std())
        assert c.std() == pytest.approx(cam.depth_sigma_m(z_cam), rel=0.1)
    assert stds[1] / stds[0] == pytest.approx(4.0, rel=0.15)


def test_quantisation_step_is_the_depth_resolution():
    # 1/16 px at 1280 px is DESIGN's 0.4 mm at 1 m (0.36 mm).
    full = CameraIntrinsics.rc_visard_160(1280)
    noise = CameraNoise(depth_sigma_at_1m_m=0.0, window_px=0, dropout_fraction=0.0)
    cam = DepthCamera(full, CameraPose.looking_down(z_m=1.0), noise=noise)
    assert cam.depth_resolution_m(1.0) == pytest.approx(0.36e-3, abs=0.02e-3)
    z = np.linspace(0.0, 0.01, GRID.nx)
    d = cam.capture(HeightMap(GRID, np.broadcast_to(z, GRID.shape))).astype(float)
    levels = np.unique(np.round(d[d > 0], 6))
    assert np.median(np.diff(levels)) == pytest.approx(cam.depth_resolution_m(0.995), rel=0.1)


def test_occluders_are_seen_in_front_of_the_sand():
    cam = DepthCamera(SMALL, noise=CameraNoise.ideal())
    cap = Capsule((0.40, 0.33, 0.5), (0.45, 0.33, 0.5), 0.02)
    box = Box((0.2, 0.2, 0.3), (0.02, 0.02, 0.02))
    d = cam.capture(flat(0.1), [cap, box])
    assert d.min(initial=1) < 0.55 and (d[(d > 0)] < 0.75).sum() > 10


def test_step_leaves_a_stereo_occlusion_band():
    z = np.where(GRID.x_centres_m < 0.425, 0.15, 0.05)
    hm = HeightMap(GRID, np.broadcast_to(z, GRID.shape))
    with_occ = DepthCamera(SMALL, noise=CameraNoise.ideal()).capture(hm)
    without = DepthCamera(SMALL, noise=CameraNoise(0.0, 0.0, 0, 0.0, stereo_occlusion=False)).capture(hm)
    assert (with_occ == 0).sum() > (without == 0).sum()


def test_same_seed_same_frame():
    a = DepthCamera(SMALL, seed=5).capture(flat())
    b = DepthCamera(SMALL, seed=5).capture(flat())
    c = DepthCamera(SMALL, seed=6).capture(flat())
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_render_finds_the_first_crossing_behind_steps_and_heaps():
    # Against a brute-force march (0.2 mm steps along the ray, same bilinear surface) on a bed with
    # a vertical-walled trench and a tall heap: the per-ray start bound must never skip the first
    # crossing (without the dilation, hundreds of rays near the heap land tens of mm behind it).
    import cv2

    x, y = np.meshgrid(GRID.x_centres_m, GRID.y_centres_m)
    z = 0.10 + 0.01 * np.sin(2 * np.pi * x / 0.3)
    z[(x > 0.30) & (x < 0.50) & (np.abs(y - 0.33) < 0.075)] -= 0.05
    z += 0.10 * np.maximum(0.0, 1.0 - np.hypot(x - 0.65, y - 0.33) / 0.08)
    cam = DepthCamera(SMALL, noise=CameraNoise.ideal())
    depth = cam.render(HeightMap(GRID, z))
    v, u = np.mgrid[0 : SMALL.height_px : 3, 0 : SMALL.width_px : 3]
    v, u = v.ravel(), u.ravel()
    dirs = (SMALL.pixel_rays() @ cam.pose.rotation.T)[v, u]
    o = cam.pose.position_m
    t = np.arange(0.70, 1.0, 2e-4)
    px, py, pz = (o[i] + t[None, :] * dirs[:, i : i + 1] for i in range(3))
    mx = ((px - GRID.origin_x_m) / GRID.cell_m - 0.5).astype(np.float32)
    my = ((py - GRID.origin_y_m) / GRID.cell_m - 0.5).astype(np.float32)
    surf = np.concatenate([
        cv2.remap(z.astype(np.float32), mx[k : k + 4000], my[k : k + 4000], cv2.INTER_LINEAR)
        for k in range(0, len(v), 4000)
    ])
    inside = (px > 0.01) & (px < 0.84) & (py > 0.01) & (py < 0.65)
    below = (pz <= surf) & inside
    has = below.any(axis=1) & inside.all(axis=1)
    first = t[below.argmax(axis=1)]
    err = np.abs(depth[v, u] - first)[has]
    assert has.sum() > 3000 and err.max() < 5e-4


# ---------------------------------------------------------------- kernels against the oracle
# The numpy implementation the kernels replaced is the reference (tests/sim/reference/camera_ref.py).
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402

from skillgrade.sim import ray_march  # noqa: E402
from tests.sim.reference.camera_ref import ReferenceDepthCamera, ray_hit  # noqa: E402

FULL_GRID = GridSpec.covering(0.85, 0.66, 0.0025)
RECORDED = Path(__file__).parent / "data" / "camera" / "mid_pass_height_map.npz"
YAWED = CameraPose.looking_down(0.40, 0.30, 1.0, yaw_rad=0.3)


def recorded_height_map() -> HeightMap:
    """The surface mid-way through bench_sim's pass (seed 1): pile ahead of the plate, cut behind."""
    z = np.load(RECORDED)["z_m"].astype(float)
    assert z.shape == FULL_GRID.shape
    return HeightMap(FULL_GRID, z)


def random_height_map(seed: int) -> HeightMap:
    """Rough random bed with a trench, a heap and single-cell spikes (steep walls for the march)."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(FULL_GRID.x_centres_m, FULL_GRID.y_centres_m)
    z = 0.08 + rng.uniform(0, 0.05) * np.sin(2 * np.pi * x / rng.uniform(0.1, 0.5))
    z[(x > 0.3) & (x < 0.5) & (np.abs(y - 0.33) < 0.075)] -= 0.04
    z += 0.1 * np.maximum(0.0, 1.0 - np.hypot(x - rng.uniform(0.2, 0.7), y - 0.33) / 0.08)
    z += rng.normal(0.0, 0.002, z.shape)
    spikes = rng.random(z.shape) < 0.002
    z[spikes] += rng.uniform(0.0, 0.05, spikes.sum())
    return HeightMap(FULL_GRID, z)


ARM = [  # capsules where the arm stands over the box: forearm, wrist, plate holder
    Capsule((0.30, 0.33, 0.14), (0.36, 0.33, 0.30), 0.035),
    Capsule((0.36, 0.33, 0.30), (0.55, 0.40, 0.55), 0.045),
    Capsule((0.55, 0.40, 0.55), (0.70, 0.62, 0.75), 0.05),
]
BLOCK = Box((0.20, 0.20, 0.30), (0.02, 0.03, 0.02), ((0.8, -0.6, 0.0), (0.6, 0.8, 0.0), (0.0, 0.0, 1.0)))


def test_sampler_is_cv2_remap_bit_for_bit():
    # On and off the image, the border taps and the all-outside constant included.
    rng = np.random.default_rng(0)
    img = rng.normal(0.1, 0.02, (37, 53)).astype(np.float32)
    mx = rng.uniform(-3, 56, 100_000).astype(np.float32)
    my = rng.uniform(-3, 40, 100_000).astype(np.float32)
    mx[:50], my[:50] = -1.0, 5.5  # exact integers and halves on the border
    mx[50:100], my[50:100] = 52.0, 36.0
    ref = cv2.remap(img, mx.reshape(-1, 1000), my.reshape(-1, 1000), cv2.INTER_LINEAR,
                    borderMode=cv2.BORDER_CONSTANT, borderValue=-1e3).ravel()
    out = np.array([ray_march.sample_bilinear(img, x, y, np.float32(-1e3)) for x, y in zip(mx, my)])
    np.testing.assert_array_equal(out, ref)


@pytest.mark.parametrize("pose", [None, YAWED], ids=["down", "yawed"])
@pytest.mark.parametrize("surface", ["recorded", 3, 4])
def test_render_equals_the_numpy_march(surface, pose):
    hm = recorded_height_map() if surface == "recorded" else random_height_map(surface)
    new = DepthCamera(pose=pose).render(hm)
    ref = ReferenceDepthCamera(pose=pose).render(hm)
    assert (ref > 0).sum() > 100_000
    np.testing.assert_array_equal(new, ref)  # bit-identical


@pytest.mark.parametrize("pose", [None, YAWED], ids=["down", "yawed"])
def test_occluder_hits_equal_the_numpy_ray_tests(pose):
    cam = DepthCamera(pose=pose)
    pose = cam.pose
    dirs = cam._box_rays(pose)
    for occ in [*ARM, BLOCK, Capsule((0.4, 0.3, 0.5), (0.4, 0.3, 0.5), 0.03)]:  # the last: a sphere
        new, ref = occ.ray_hit(pose.position_m, dirs), ray_hit(occ, pose.position_m, dirs)
        assert np.array_equal(np.isfinite(new), np.isfinite(ref)) and np.isfinite(ref).sum() > 100
        # numpy forms d.d (einsum) and d.ab (matvec) with its own summation: last-bit differences.
        np.testing.assert_allclose(new[np.isfinite(ref)], ref[np.isfinite(ref)], rtol=0, atol=1e-12)


@pytest.mark.parametrize("noise", [CameraNoise(), CameraNoise.ideal()], ids=["noisy", "ideal"])
def test_capture_equals_the_numpy_camera(noise):
    # Renders of both views, occluders, stereo check, blur, noise streams, quantisation, dropouts.
    hm = recorded_height_map()
    new = DepthCamera(noise=noise, seed=7)
    ref = ReferenceDepthCamera(noise=noise, seed=7)
    for occluders in ((), [*ARM, BLOCK]):
        a, b = new.capture(hm, occluders), ref.capture(hm, occluders)
        assert (b > 0).sum() > 100_000
        np.testing.assert_array_equal(a, b)


def test_the_oracle_comparison_can_fail():
    # Another coarse step gives other brackets, hence other last bits: bit equality is a sharp test.
    hm = random_height_map(3)
    ref = ReferenceDepthCamera().render(hm)
    off = DepthCamera(march_step_m=0.005).render(hm)
    assert not np.array_equal(off, ref)


def test_a_sample_never_leaves_its_taps_range():
    # The march skips steps on this property (a ray above the taps' maximum is above the sample).
    rng = np.random.default_rng(1)
    img = rng.normal(0.1, 0.05, (20, 30)).astype(np.float32)
    out = np.float32(-1e3)
    for mx, my in rng.uniform(-1.5, 31.5, (20_000, 2)).astype(np.float32):
        s = ray_march.sample_bilinear(img, mx, my, out)
        ix, iy = int(np.floor(mx)), int(np.floor(my))
        taps = [img[y, x] if 0 <= x < 30 and 0 <= y < 20 else out
                for y in (iy, iy + 1) for x in (ix, ix + 1)]
        assert min(taps) <= s <= max(taps)
