"""Side-casting (issue 15): the law of :mod:`skillgrade.sim.side_cast`, its kernel against the NumPy
oracle, the yawed footprint, and what a yawed pass does to the box."""

import math

import numpy as np
import pytest

from skillgrade.sim.footprint import footprint_extent, plate_spans, swept_half_width_m
from skillgrade.sim.forces import ContactForce
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.sandbox import YAW_SQUARE_RAD, SandBox
from skillgrade.sim.side_cast import (
    cast_along_plate, force_turn_rad, level_cut_cast_share, side_flow_per_advance, turned,
)
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose
from tests.sim.reference.side_cast_ref import cast_ref, spans_ref

DEG = math.pi / 180
DELTA = 20 * DEG
TOOL = ToolGeometry()
GRID = GridSpec.covering(0.50, 0.50, 0.0025)
Y0 = 0.25


# ---------------------------------------------------------------- the law
def test_no_side_flow_while_the_plate_holds_the_material():
    """Coulomb: at or below the friction angle the cone holds the travel direction."""
    for psi in (0.0, 5 * DEG, DELTA, -DELTA):
        assert side_flow_per_advance(psi, DELTA) == 0.0
        assert force_turn_rad(psi, DELTA) == 0.0


def test_side_flow_grows_with_yaw_to_its_maximum_and_falls_with_friction():
    yaws = np.radians(np.arange(21, 56))
    k = np.array([side_flow_per_advance(p, DELTA) for p in yaws])
    assert np.all(np.diff(k) > 0)  # up to 45 deg + delta / 2 = 55 deg
    assert side_flow_per_advance(70 * DEG, DELTA) < side_flow_per_advance(55 * DEG, DELTA)
    assert side_flow_per_advance(35 * DEG, 15 * DEG) > side_flow_per_advance(35 * DEG, 25 * DEG)
    # the closed form at 35 deg: cos 35 sin 15 / cos 20
    assert side_flow_per_advance(35 * DEG, DELTA) == pytest.approx(0.2256, abs=1e-4)


def test_the_level_cut_share_is_none_while_sticking_and_grows_with_yaw_and_length():
    reach = TOOL.length_m * math.cos(45 * DEG)
    assert level_cut_cast_share(DELTA, DELTA, 0.45, TOOL.width_m, reach) == 0.0
    shares = [level_cut_cast_share(p * DEG, DELTA, 0.45, TOOL.width_m, reach) for p in (25, 35, 45)]
    assert 0 < shares[0] < shares[1] < shares[2] < 1
    longer = [level_cut_cast_share(35 * DEG, DELTA, length, TOOL.width_m, reach) for length in (2.0, 10.0)]
    assert shares[1] < longer[0] < longer[1] and longer[1] > 0.95  # what is cut last is what stays
    assert level_cut_cast_share(-35 * DEG, DELTA, 0.45, TOOL.width_m, reach) == shares[1]


def test_the_cast_side_follows_the_sign_of_the_yaw():
    assert side_flow_per_advance(35 * DEG, DELTA) == -side_flow_per_advance(-35 * DEG, DELTA) > 0
    f = turned(ContactForce(-10.0, 0.0, 3.0), force_turn_rad(35 * DEG, DELTA))
    assert f.fy_n < 0 and f.fz_n == 3.0  # material cast to +y pushes the plate to -y
    assert math.hypot(f.fx_n, f.fy_n) == pytest.approx(10.0)


# ---------------------------------------------------------------- the footprint
@pytest.mark.parametrize("psi_deg", [10.0, 35.0, -35.0, 60.0])
def test_yawed_spans_match_the_sampled_rectangle(psi_deg):
    pose = ToolPose(0.2013, Y0 + 0.0011, 0.05, 30 * DEG, psi_deg * DEG)
    reach = TOOL.length_m * math.cos(pose.theta_rad)
    r0, r1, first, last = plate_spans(GRID, pose, TOOL.width_m, reach)
    ref = spans_ref(GRID, pose, TOOL.width_m, reach)
    assert sorted(ref) == list(range(r0, r1))
    for i, r in enumerate(range(r0, r1)):
        assert abs(first[i] - ref[r][0]) <= 1 and abs(last[i] - ref[r][1]) <= 1  # sampling: a cell
    # the plate's area, within a cell's border around it
    cells = int((last - first + 1).sum())
    area = TOOL.width_m * reach / GRID.cell_area_m2
    assert area <= cells <= area + 2 * (TOOL.width_m + reach) / GRID.cell_m + 4


def test_a_square_plate_keeps_its_block_of_the_sampled_rectangle():
    """Square, the spans are one block: the band's rows and the columns holding the edge and the
    front, as the sampled rectangle has them."""
    pose = ToolPose(0.2013, Y0 + 0.0011, 0.05, 30 * DEG)
    r0, r1, first, last = plate_spans(GRID, pose, TOOL.width_m, 0.08)
    ref = spans_ref(GRID, pose, TOOL.width_m, 0.08)
    assert sorted(ref) == list(range(r0, r1))
    assert {ref[r] for r in ref} == {(int(first[0]), int(last[0]))}
    assert len(set(first)) == 1 and len(set(last)) == 1


@pytest.mark.parametrize("psi_deg", [0.0, 20.0, -35.0, 60.0])
def test_the_swept_half_width_is_the_footprints_farther_side(psi_deg):
    pose = ToolPose(0.2, Y0, 0.05, 30 * DEG, psi_deg * DEG)
    _, (y_lo, y_hi) = footprint_extent(pose, TOOL.width_m, 0.08)
    half = swept_half_width_m(TOOL.width_m, 0.08, pose.psi_rad)
    assert half == pytest.approx(max(Y0 - y_lo, y_hi - Y0), abs=1e-12)


# ---------------------------------------------------------------- the kernel
@pytest.mark.parametrize("step", [1, -1])
def test_the_cast_kernel_matches_its_numpy_oracle(step):
    rng = np.random.default_rng(7)
    shape = (40, 60)
    intact = rng.uniform(0.05, 0.06, shape)
    loose = rng.uniform(0.0, 0.01, shape) * (rng.uniform(size=shape) > 0.3)
    pre = intact + rng.uniform(-0.004, 0.004, shape)
    tags = rng.uniform(0.0, 1e-3, shape + (6,))
    r0, r1 = 10, 30
    last = np.sort(rng.integers(15, 30, r1 - r0))[::step].copy()
    first = last - 8
    want = cast_ref(loose, intact, tags, pre, r0, r1, first, last, 12, 0.3, step)
    got_loose, got_tags = loose.copy(), tags.copy()
    beside = cast_along_plate(intact, got_loose, got_tags, pre, r0, r1, first, last,
                              np.full(r1 - r0, 12, dtype=np.int64), 0.3, step)
    np.testing.assert_allclose(got_loose, want[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(got_tags, want[1], rtol=0, atol=1e-15)
    assert beside == pytest.approx(want[2], abs=1e-15) and beside > 0
    assert got_loose.sum() == pytest.approx(loose.sum(), abs=1e-12)  # only moved
    assert np.all(got_loose >= 0)


# ---------------------------------------------------------------- a pass
def level_pass(psi_deg, material="S2", depth=0.03, x0=0.08, x1=0.28, level=0.10, speed=0.01, dt=0.05):
    """A level cut at 45 deg; returns the box and its surface before."""
    box = SandBox(PRESETS[material], GRID, 0.25, seed=0)
    box.fill(level)
    before = box.heights_m.copy()
    box.begin_pass(0)
    n = int(round((x1 - x0) / (speed * dt)))
    forces = [box.step(ToolPose(x0 + k * speed * dt, Y0, level - depth, 45 * DEG, psi_deg * DEG), TOOL, dt)
              for k in range(n + 1)]
    box.end_pass()
    return box, before, forces


def sides(box, before, psi_deg=35.0):
    """Material gained (m^3) beyond the band a plate yawed by ``psi_deg`` sweeps, on +y and -y."""
    d = (box.heights_m - before) * GRID.cell_area_m2
    half = swept_half_width_m(TOOL.width_m, TOOL.length_m * math.cos(45 * DEG), psi_deg * DEG)
    y = GRID.y_centres_m
    return d[y > Y0 + half].sum(), d[y < Y0 - half].sum()


@pytest.fixture(scope="module")
def passes():
    return {p: level_pass(p) for p in (0.0, 35.0, -35.0)}


def test_a_yawed_pass_conserves_the_mass(passes):
    for psi, (box, before, _) in passes.items():
        m0 = before.sum() * GRID.cell_area_m2
        assert abs(box.total_volume_m3() + box.spilled_volume_m3 - m0) <= 1e-9 * m0


def test_the_windrow_lies_on_the_named_side_and_mirrors(passes):
    left, right = sides(*passes[35.0][:2])
    left_m, right_m = sides(*passes[-35.0][:2])
    left_0, right_0 = sides(*passes[0.0][:2])  # the same band
    assert left > 2 * right and right_m > 2 * left_m  # the cast side, either way
    assert left > 2 * left_0 and right < right_0  # more than the square plate spills there, less opposite
    assert left == pytest.approx(right_m, rel=0.05) and right == pytest.approx(left_m, rel=0.15)
    assert passes[35.0][0].cast_volume_m3 > 0 and passes[0.0][0].cast_volume_m3 == 0


def test_the_lateral_force_opposes_the_cast_side(passes):
    fy = {p: np.mean([f.fy_n for f in fs[len(fs) // 2:]]) for p, (_, _, fs) in passes.items()}
    assert fy[0.0] == 0.0
    assert fy[35.0] < -1.0 and fy[-35.0] > 1.0
    assert fy[35.0] == pytest.approx(-fy[-35.0], rel=0.05)


def test_a_yaw_within_the_square_band_is_the_square_plate_bit_for_bit():
    a, _, fa = level_pass(0.0, x1=0.12)
    b, _, fb = level_pass(0.5 * YAW_SQUARE_RAD / DEG, x1=0.12)
    assert np.array_equal(a.heights_m, b.heights_m)
    assert [f.to_dict() for f in fa] == [f.to_dict() for f in fb]


def test_a_small_yaw_is_close_to_the_square_plate():
    """Continuity at the square band's edge: 2 mrad moves the plate's ends by 0.15 mm."""
    a, before, fa = level_pass(0.0, x1=0.16)
    b, _, fb = level_pass(2e-3 / DEG, x1=0.16)
    cut_a = (before - a.heights_m)[(before - a.heights_m) > 0].sum()
    cut_b = (before - b.heights_m)[(before - b.heights_m) > 0].sum()
    assert cut_b == pytest.approx(cut_a, rel=0.03)
    fx_a = np.mean([f.fx_n for f in fa[len(fa) // 2:]])
    fx_b = np.mean([f.fx_n for f in fb[len(fb) // 2:]])
    assert fx_b == pytest.approx(fx_a, rel=0.05)


def test_the_cast_share_follows_the_law_against_yaw():
    """What leaves the trailing end grows with the yaw past the friction angle, none below it."""
    cast = {p: level_pass(p, x1=0.22)[0].cast_volume_m3 for p in (15.0, 30.0, 45.0)}
    assert cast[15.0] == 0.0
    assert 0 < cast[30.0] < cast[45.0]


# ---------------------------------------------------------------- the level cut
def test_a_level_cut_in_s2_casts_what_the_law_predicts():
    """The issue's cut: 3 cm over 45 cm in S2 at 35 deg, in the 85 x 66 cm box. What leaves the
    trailing end is the law's share within 30 %, the windrow lies on the cast side, and the pile at
    the cut's end is smaller than the square plate's. (The issue asked for 60 % beside the track and
    40 % of the square plate's end pile; Coulomb's law on a 15 cm plate gives about 15 % and 85 %,
    see the README.)"""
    grid = GridSpec.covering(0.85, 0.66, 0.0025)
    psi = 35 * DEG
    out = {}
    for p in (0.0, psi):
        box = SandBox(PRESETS["S2"], grid, 0.25, seed=0)
        box.fill(0.12)
        before = box.heights_m.copy()
        box.begin_pass(0)
        for k in range(1801):
            box.step(ToolPose(0.15 + k * 0.00025, 0.33, 0.09, 45 * DEG, p), TOOL, 0.025)
        box.end_pass()
        d = (box.heights_m - before) * grid.cell_area_m2
        y, x = grid.y_centres_m[:, None], grid.x_centres_m[None, :]
        half = swept_half_width_m(TOOL.width_m, TOOL.length_m * math.cos(45 * DEG), psi)
        track = np.abs(y - 0.33) <= half
        out[p] = {
            "cut": -d[(d < 0) & track & (x <= 0.60)].sum(),
            "cast": box.cast_volume_m3,
            "left": d[np.broadcast_to(y > 0.33 + half, d.shape)].sum(),
            "right": d[np.broadcast_to(y < 0.33 - half, d.shape)].sum(),
            "end": d[track & (x > 0.60 + TOOL.length_m)].sum(),
        }
    yawed, square = out[psi], out[0.0]
    predicted = level_cut_cast_share(psi, DELTA, 0.45, TOOL.width_m, TOOL.length_m * math.cos(45 * DEG))
    assert yawed["cast"] / yawed["cut"] == pytest.approx(predicted, rel=0.3)
    assert yawed["left"] > 3 * yawed["right"]
    assert yawed["end"] < square["end"]


# ---------------------------------------------------------------- the other kernels' yawed paths
def test_the_row_by_row_deposit_is_the_block_oracle_in_each_row():
    """A yawed footprint's deposit (rows with their own spans and underside) is, row by row, the
    NumPy deposit of a one-row block (tests/sim/reference/deposit_ref.py)."""
    from skillgrade.sim.plate_pass import deposit_rows
    from skillgrade.sim.tracer import NO_TAGS
    from tests.sim.reference.deposit_ref import deposit_ahead_ref

    rng = np.random.default_rng(5)
    cell, tan_r, ahead_cells = 0.0025, 0.84, 16
    for _ in range(100):
        ny, nx = 24, 80
        intact = 0.05 + rng.uniform(0, 0.01, (ny, nx))
        loose = rng.uniform(0, 0.003, (ny, nx)) * (rng.random((ny, nx)) < 0.5)
        r0, r1 = 4, 20
        first = np.sort(rng.integers(5, 30, r1 - r0)).astype(np.int64)
        last = first + rng.integers(0, 12, r1 - r0)
        plate = 0.052 + np.cumsum(rng.uniform(-0.001, 0.002, (r1 - r0, int((last - first).max()) + 1)), axis=1)
        volume = rng.uniform(0, 0.02, r1 - r0) * (rng.random(r1 - r0) < 0.8)
        got, want = loose.copy(), loose.copy()
        deposit_rows(intact, got, NO_TAGS, r0, r1, first, last, nx, plate, volume, np.zeros(r1 - r0), cell, tan_r,
                     np.full(r1 - r0, ahead_cells, dtype=np.int64))
        for i in range(r1 - r0):
            n = last[i] - first[i] + 1
            deposit_ahead_ref(intact, want, slice(r0 + i, r0 + i + 1), slice(first[i], last[i] + 1), plate[i, :n],
                              volume[i:i + 1], cell, tan_r, ahead_cells * cell)
        np.testing.assert_array_equal(got, want)


def test_the_skewed_window_sweep_is_the_masked_oracle():
    """Row bounds and held spans (some adjacent spans not meeting, left to the mask) sweep as the
    NumPy sweep with every cell outside its row's bounds or held made immovable."""
    from skillgrade.sim.loose_flow import sweep_window_traced_held
    from tests.sim.reference.loose_flow_ref import traced_sweep

    rng = np.random.default_rng(9)
    ny, nx = 30, 50
    for trial in range(20):
        intact = 0.05 + rng.uniform(0, 0.02, (ny, nx))
        loose = rng.uniform(0, 0.01, (ny, nx))
        tags = rng.uniform(0, 1e-3, (ny, nx, 6))
        x = 0.0025 * np.arange(nx) + 0.00125
        row_lo = rng.integers(0, 10, ny).astype(np.int64)
        row_hi = (row_lo + rng.integers(20, 40, ny)).clip(max=nx).astype(np.int64)
        hold_lo = np.zeros(ny, np.int64)
        hold_hi = np.zeros(ny, np.int64)
        held = np.zeros((ny, nx), bool)
        for r in range(8, 22):  # a skewed footprint, with a jump at row 15 so two spans do not meet
            hold_lo[r] = 12 + (r - 8) // 2 + (6 if r >= 15 else 0)
            hold_hi[r] = hold_lo[r] + (4 if r == 15 else 9)
            held[r, hold_lo[r]:hold_hi[r]] = True
        inside = (np.arange(nx)[None, :] >= row_lo[:, None]) & (np.arange(nx)[None, :] < row_hi[:, None])
        order = rng.permutation(8).astype(np.int64)
        got_l, got_t = loose.copy(), tags.copy()
        want_l, want_t = loose.copy(), tags.copy()
        sweep_window_traced_held(intact, got_l, got_t, x, 0, 0, np.empty((ny, nx)), held, row_lo, row_hi, hold_lo,
                                 hold_hi, order, 0.0025, 0.7, 1e-5)
        traced_sweep(intact, want_l, want_t, x, 0.0025, 0.7, order, inside & ~held, 1e-5)
        np.testing.assert_allclose(got_l, want_l, rtol=0, atol=1e-15)
        np.testing.assert_allclose(got_t, want_t, rtol=0, atol=1e-15)


def test_a_yawed_plate_cuts_a_bed_to_its_own_underside():
    """Pressed into a level bed at 60 deg (steeper than the repose angle: cut, not pressed), the
    yawed plate leaves every footprint cell at the height of its underside plane over the cell, the
    plane through the edge rising along (cos psi, sin psi) at tan theta."""
    psi, theta = 35 * DEG, 60 * DEG
    box = SandBox(PRESETS["S2"], GRID, 0.25, seed=0)
    box.fill(0.15)
    pose = ToolPose(0.20, Y0, 0.05, theta, psi)
    box.begin_pass(0)
    box.step(pose, TOOL, 0.025)
    reach = TOOL.length_m * math.cos(theta)
    r0, r1, first, last = plate_spans(GRID, pose, TOOL.width_m, reach)
    h = box.heights_m
    checked = 0
    for i, r in enumerate(range(r0, r1)):
        c = np.arange(first[i], last[i] + 1)
        s = (GRID.x_centres_m[c] - pose.x_m) * math.cos(psi) + (GRID.y_centres_m[r] - pose.y_m) * math.sin(psi)
        under = np.maximum(pose.z_m + np.clip(s, 0.0, reach) * math.tan(theta), 0.0)
        cut = under < 0.15  # where the underside lies in the bed: all of it
        np.testing.assert_allclose(h[r, c][cut], under[cut], rtol=0, atol=1e-12)
        checked += int(cut.sum())
    assert checked == int((last - first + 1).sum())
