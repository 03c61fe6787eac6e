"""Granular relaxation: dry steps fall to the repose angle, moist steps hold below H_c."""

import math
from pathlib import Path

import numpy as np
import pytest

from skillgrade.sim import intact_failure, loose_flow, relax
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.intact_failure import culmann_stable_height_m
from skillgrade.sim.loose_flow import relax_loose_sweep
from skillgrade.sim.sandbox import SandBox
from skillgrade.world_model.heightmap import GridSpec
from tests.sim.reference import relax_ref


def max_slopes_deg(h: np.ndarray, cell: float) -> tuple[float, float]:
    """Steepest axis and diagonal slope (deg) between any two neighbouring cells."""
    ax = max(np.abs(np.diff(h, axis=1)).max(initial=0), np.abs(np.diff(h, axis=0)).max(initial=0)) / cell
    d1 = np.abs(h[1:, 1:] - h[:-1, :-1]).max(initial=0)
    d2 = np.abs(h[1:, :-1] - h[:-1, 1:]).max(initial=0)
    return math.degrees(math.atan(ax)), math.degrees(math.atan(max(d1, d2) / (cell * math.sqrt(2))))


def step_box(grid: GridSpec, material: str, height_m: float) -> SandBox:
    box = SandBox(PRESETS[material], grid, seed=3)
    z = np.where(grid.x_centres_m < 0.25, 0.02 + height_m, 0.02)
    box.fill(np.broadcast_to(z, grid.shape))
    return box


@pytest.mark.parametrize("height_m", [0.03, 0.08, 0.12])
def test_dry_step_relaxes_to_repose_angle(strip_grid, height_m):
    box = step_box(strip_grid, "S1", height_m)
    m0 = box.total_mass_kg()
    box.relax()
    h = box.heights_m.copy()
    axis, diag = max_slopes_deg(h, strip_grid.cell_m)
    assert axis == pytest.approx(33.0, abs=1.0)
    assert diag <= 34.0
    assert abs(box.total_mass_kg() - m0) <= 1e-9 * m0
    assert box.relax() == 1  # already converged: one sweep that moves nothing
    np.testing.assert_array_equal(box.heights_m, h)


def test_dry_mound_relaxes_in_2d_diagonals_included():
    grid = GridSpec(nx=60, ny=60, cell_m=0.0025)
    box = SandBox(PRESETS["S1"], grid, seed=1)
    z = np.full(grid.shape, 0.01)
    z[25:35, 25:35] = 0.06
    box.fill(z)
    m0 = box.total_mass_kg()
    box.relax()
    axis, diag = max_slopes_deg(box.heights_m, grid.cell_m)
    assert axis <= 34.0 and diag <= 34.0
    assert abs(box.total_mass_kg() - m0) <= 1e-9 * m0


def test_moist_step_below_stable_height_stays(strip_grid):
    box = step_box(strip_grid, "S2", 0.03)
    before = box.heights_m.copy()
    box.relax()
    np.testing.assert_array_equal(box.heights_m, before)


def test_moist_step_above_stable_height_fails(strip_grid):
    m = PRESETS["S2"]
    h_c = m.stable_face_height_m
    box = step_box(strip_grid, "S2", h_c + 0.03)
    top = 0.02 + h_c + 0.03
    m0 = box.total_mass_kg()
    box.relax()
    h = box.heights_m
    # The face failed: its crest came down, failed material lies loose at the toe, and no
    # vertical face higher than H_c is left.
    x = strip_grid.x_centres_m
    assert h[:, x < 0.25].min() < top - 0.01
    assert box.loose_m[:, x > 0.25].sum() > 0
    assert np.abs(np.diff(h, axis=1)).max() < h_c
    assert abs(box.total_mass_kg() - m0) <= 1e-9 * m0


def test_culmann_vertical_face_is_rankine_critical_height():
    c, phi, gamma = 250.0, math.radians(35), 1565 * 9.81
    h = culmann_stable_height_m(np.array([math.pi / 2]), c, phi, gamma)[0]
    assert h == pytest.approx(4 * c / gamma * math.tan(math.pi / 4 + phi / 2))
    assert math.isinf(culmann_stable_height_m(np.array([phi - 0.01]), c, phi, gamma)[0])


def test_sweep_conserves_mass_and_never_overshoots():
    rng = np.random.default_rng(0)
    intact = np.zeros((20, 20))
    loose = rng.uniform(0, 0.02, (20, 20))
    total = loose.sum()
    for _ in range(50):
        relax_loose_sweep(intact, loose, 0.0025, math.tan(math.radians(33)), rng.permutation(8))
    assert loose.min() >= 0
    assert loose.sum() == pytest.approx(total, rel=1e-12)


def test_held_cells_do_not_exchange():
    intact = np.zeros((1, 4))
    loose = np.array([[0.05, 0.0, 0.0, 0.0]])
    movable = np.array([[True, False, True, True]])
    relax_loose_sweep(intact, loose, 0.0025, 0.6, np.arange(8), movable)
    assert loose[0, 1] == 0.0 and loose[0, 0] == 0.05


def _reference_sweep(intact, loose, cell_m, tan_repose, order, movable, tol_m):
    """The sweep on plain strided views of the grid: the definition the fast layout must match."""
    ny, nx = intact.shape
    views = {
        0: lambda p: ((slice(None), slice(p, nx - 1, 2)), (slice(None), slice(p + 1, nx, 2)), 1.0),
        1: lambda p: ((slice(p, ny - 1, 2), slice(None)), (slice(p + 1, ny, 2), slice(None)), 1.0),
        2: lambda p: ((slice(0, ny - 1), slice(p, nx - 1, 2)), (slice(1, ny), slice(p + 1, nx, 2)), math.sqrt(2)),
        3: lambda p: ((slice(0, ny - 1), slice(p + 1, nx, 2)), (slice(1, ny), slice(p, nx - 1, 2)), math.sqrt(2)),
    }
    h = intact + loose
    for code in order:
        ia, ib, dist = views[int(code) // 2](int(code) % 2)
        diff = h[ia] - h[ib]
        e = np.abs(diff) - dist * cell_m * tan_repose
        active = (e > tol_m) & movable[ia] & movable[ib]
        t = np.copysign(e, diff) * 0.5 * active
        t = np.maximum(np.minimum(t, loose[ia]), -loose[ib])
        loose[ia] -= t
        loose[ib] += t
        h[ia] -= t
        h[ib] += t


@pytest.mark.parametrize("shape", [(1, 1), (1, 6), (5, 1), (6, 8), (7, 9), (8, 7), (2, 3)])
def test_sweep_matches_the_pairwise_definition_bit_for_bit(shape):
    rng = np.random.default_rng(sum(shape))
    intact = rng.uniform(0, 0.01, shape)
    loose = np.where(rng.random(shape) < 0.7, rng.uniform(0, 0.01, shape), 0.0)
    movable = rng.random(shape) < 0.8
    expected = loose.copy()
    for sweep in range(6):
        order = rng.permutation(8)
        relax_loose_sweep(intact, loose, 0.0025, 0.7, order, movable, 1e-5)
        _reference_sweep(intact, expected, 0.0025, 0.7, order, movable, 1e-5)
        np.testing.assert_array_equal(loose, expected)


@pytest.mark.parametrize("block", [(slice(1, 4), slice(2, 7)), (slice(0, 2), slice(0, 1)), (slice(3, 6), slice(5, 9))])
def test_held_block_is_the_mask_without_those_cells(block):
    rng = np.random.default_rng(7)
    intact = rng.uniform(0, 0.01, (6, 9))
    loose = rng.uniform(0, 0.01, (6, 9))
    movable = np.ones((6, 9), dtype=bool)
    movable[block] = False
    expected = loose.copy()
    for _ in range(4):
        order = rng.permutation(8)
        relax_loose_sweep(intact, loose, 0.0025, 0.7, order, tol_m=1e-5, held=block)
        relax_loose_sweep(intact, expected, 0.0025, 0.7, order, movable, 1e-5)
        np.testing.assert_array_equal(loose, expected)


# ------------------------------------------------------------------ the kernels against the oracle
# The numba kernels must give bit for bit what the numpy reference (tests/sim/reference/relax_ref.py,
# today's code before the kernels) gives: same pairs, same floating-point operations in the same order.
CELL_M = 0.0025
STATES = Path(__file__).parent / "data" / "relax_states.npz"


def assert_bits_equal(actual: np.ndarray, expected: np.ndarray) -> None:
    """Equal bit for bit (signed zeros included), not just to a tolerance."""
    np.testing.assert_array_equal(actual, expected)
    np.testing.assert_array_equal(actual.view(np.int64), expected.view(np.int64))


def material_args(name: str) -> tuple[float, float, float, float]:
    """(tan repose, cohesion Pa, friction angle rad, unit weight N/m3) of a preset."""
    m = PRESETS[name]
    return math.tan(m.repose_angle_rad), m.cohesion_pa, m.friction_angle_rad, m.unit_weight_n_m3


def random_layers(rng: np.random.Generator, shape: tuple[int, int], relief_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Intact blocks and steps up to ``relief_m`` (m) under a patchy loose layer: unstable everywhere."""
    intact = 0.02 + relief_m * rng.random(shape) * (rng.random(shape) < 0.5)
    loose = np.where(rng.random(shape) < 0.7, rng.uniform(0, 0.01, shape), 0.0)
    return intact, loose


def random_block(rng: np.random.Generator, ny: int, nx: int) -> tuple[slice, slice]:
    r0, r1 = sorted(rng.integers(0, ny + 1, 2))
    c0, c1 = sorted(rng.integers(0, nx + 1, 2))
    return slice(int(r0), int(r1)), slice(int(c0), int(c1))


SHAPES = [(1, 1), (1, 9), (9, 1), (2, 2), (6, 8), (7, 9), (8, 7), (13, 16), (31, 24)]


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("seed", range(6))
def test_sweep_kernel_is_the_reference_on_random_states(shape, seed):
    rng = np.random.default_rng([seed, *shape])
    intact, loose = random_layers(rng, shape, 0.01)
    movable = (rng.random(shape) < 0.8) if seed % 3 == 1 else None
    held = random_block(rng, *shape) if seed % 2 else None
    expected = loose.copy()
    for _ in range(5):
        order = rng.permutation(8)
        relax_loose_sweep(intact, loose, CELL_M, 0.7, order, movable, 1e-5, held)
        relax_ref.relax_loose_sweep(intact, expected, CELL_M, 0.7, order, movable, 1e-5, held)
        assert_bits_equal(loose, expected)


@pytest.mark.parametrize("seed", range(8))
def test_sweep_window_kernel_on_views_of_a_bigger_box(seed):
    """The njit kernel the sandbox calls: strided window views, a larger scratch, the held block in
    window indices, and whether anything moved."""
    rng = np.random.default_rng(seed)
    intact, loose = random_layers(rng, (40, 50), 0.01)
    win = (slice(5, 5 + int(rng.integers(1, 30))), slice(3, 3 + int(rng.integers(1, 40))))
    part = loose[win]  # a view: strided in rows
    held = random_block(rng, *part.shape)
    expected = loose.copy()
    h = np.empty((40, 50))
    for _ in range(4):
        order = rng.permutation(8)
        before = part.copy()
        moved = loose_flow.sweep_window(
            intact[win], part, h, order, CELL_M, 0.7, 1e-5, held[0].start, held[0].stop, held[1].start, held[1].stop
        )
        relax_ref.relax_loose_sweep(intact[win], expected[win], CELL_M, 0.7, order, tol_m=1e-5, held=held)
        assert_bits_equal(loose, expected)
        assert moved == bool((part != before).any())


@pytest.mark.parametrize("material", ["S1", "S2", "S3"])
@pytest.mark.parametrize("shape", [(1, 1), (1, 12), (12, 1), (9, 14), (40, 33), (64, 80)])
def test_fail_intact_kernel_is_the_reference_on_random_states(material, shape):
    tan, c, phi, gamma = material_args(material)
    converted_cells = 0
    for seed in range(4):
        rng = np.random.default_rng([seed, *shape])
        # Faces up to twice the material's stable height, so that cohesive faces fail too.
        relief = 0.05 if c == 0 else 2 * PRESETS[material].stable_face_height_m
        intact, loose = random_layers(rng, shape, relief)
        movable = (rng.random(shape) < 0.8) if seed % 2 else None
        i_ref, l_ref = intact.copy(), loose.copy()
        conv = intact_failure.fail_intact(intact, loose, CELL_M, tan, c, phi, gamma, movable, 1e-5)
        expected = relax_ref.fail_intact(i_ref, l_ref, CELL_M, tan, c, phi, gamma, movable, 1e-5)
        assert_bits_equal(conv, expected)
        assert_bits_equal(intact, i_ref)
        assert_bits_equal(loose, l_ref)
        converted_cells += int((conv > 0).sum())
    if shape[0] * shape[1] >= 100:
        assert converted_cells > 0  # the comparison is not vacuous


def test_fail_intact_cohesive_face_only_where_it_exceeds_h_c():
    """A face a little above H_c fails, one a little below stands (the cohesive path decides)."""
    tan, c, phi, gamma = material_args("S2")
    h_c = PRESETS["S2"].stable_face_height_m
    for face, fails in [(h_c * 1.05, True), (h_c * 0.95, False)]:
        intact = np.full((20, 120), 0.02)
        intact[:, :60] += face
        expected = relax_ref.fail_intact(intact.copy(), np.zeros_like(intact), CELL_M, tan, c, phi, gamma)
        conv = intact_failure.fail_intact(intact, np.zeros_like(intact), CELL_M, tan, c, phi, gamma)
        assert_bits_equal(conv, expected)
        assert bool(conv.any()) == fails


def random_box(rng: np.random.Generator, shape: tuple[int, int], relief_m: float) -> tuple[np.ndarray, np.ndarray]:
    """A flat bed with a few loose mounds and intact steps: many sweeps to rest."""
    ny, nx = shape
    intact = np.full(shape, 0.03)
    loose = np.zeros(shape)
    for _ in range(3):
        r, c = rng.integers(0, ny), rng.integers(0, nx)
        rr, cc = np.ogrid[:ny, :nx]
        loose += np.maximum(0.0, 0.02 - 0.002 * np.hypot(rr - r, cc - c)) * rng.uniform(0.5, 1.0)
    intact[:, : nx // 3] += relief_m * rng.uniform(0.5, 1.0)
    return intact, loose


def relax_both(intact, loose, material, seed, region=None, max_sweeps=20000):
    """relax_to_rest of the package and of the reference on copies; (sweeps, arrays, rng states) each."""
    tan, c, phi, gamma = material_args(material)
    out = []
    for impl in (relax, relax_ref):
        i, l, failed = intact.copy(), loose.copy(), np.zeros_like(intact)
        rng = np.random.default_rng(seed)
        n = impl.relax_to_rest(
            i, l, failed, CELL_M, tan, c, phi, gamma, lambda: rng.permutation(8), 1e-5, region, max_sweeps
        )
        out.append((n, (i, l, failed), rng.bit_generator.state))
    return out


def assert_same_relaxation(got, expected, m0: float) -> None:
    (n, arrays, state), (n_ref, arrays_ref, state_ref) = got, expected
    assert n == n_ref
    for a, b in zip(arrays, arrays_ref):
        assert_bits_equal(a, b)
    assert state == state_ref  # as many sweep orders drawn: the sandbox's generator goes on the same
    i, l, _ = arrays
    assert abs((i + l).sum() - m0) <= 1e-9 * m0


@pytest.mark.parametrize("material", ["S1", "S2"])
@pytest.mark.parametrize("shape", [(1, 30), (30, 1), (17, 23), (40, 48)])
@pytest.mark.parametrize("seed", range(2))
def test_relax_to_rest_is_the_reference_on_random_boxes(material, shape, seed):
    rng = np.random.default_rng([seed, *shape])
    intact, loose = random_box(rng, shape, 0.2 if material == "S2" else 0.03)
    region = random_block(rng, *shape) if seed else None
    got, expected = relax_both(intact, loose, material, seed, region)
    assert expected[0] > 1 or region is not None  # something to relax (a region may hold nothing)
    assert_same_relaxation(got, expected, (intact + loose).sum())


def test_relax_to_rest_stops_at_max_sweeps_as_the_reference():
    rng = np.random.default_rng(3)
    intact, loose = random_box(rng, (30, 40), 0.03)
    got, expected = relax_both(intact, loose, "S1", 3, max_sweeps=37)
    assert expected[0] == 37
    assert_same_relaxation(got, expected, (intact + loose).sum())


@pytest.fixture(scope="module")
def recorded() -> dict[str, np.ndarray]:
    """States recorded from the pass of ``benchmarks/bench_sim.py`` (S2 and S1) with the numpy
    reference by ``tests/sim/reference/record_relax_states.py`` (its docstring says what): tool
    windows of the sub-step sweep and of the failure check, and a 48 x 64 crop of the box around the
    pile before ``end_pass``."""
    with np.load(STATES) as data:
        return dict(data)


@pytest.mark.parametrize("material", ["S2", "S1"])
@pytest.mark.parametrize("k", range(3))
def test_sweep_kernel_is_the_reference_on_recorded_windows(recorded, material, k):
    key = f"{material}_sweep{k}"
    intact, loose = recorded[f"{key}_intact"], recorded[f"{key}_loose"].copy()
    r0, r1, c0, c1 = recorded[f"{key}_held"]
    held = (slice(r0, r1), slice(c0, c1))
    order = recorded[f"{key}_order"]
    tan = material_args(material)[0]
    expected = loose.copy()
    relax_loose_sweep(intact, loose, CELL_M, tan, order, tol_m=1e-5, held=held)
    relax_ref.relax_loose_sweep(intact, expected, CELL_M, tan, order, tol_m=1e-5, held=held)
    assert_bits_equal(loose, expected)
    assert (loose != recorded[f"{key}_loose"]).sum() > 1000  # a real sweep, not a no-op


@pytest.mark.parametrize("material", ["S2", "S1"])
@pytest.mark.parametrize("k", range(3))
def test_fail_intact_kernel_is_the_reference_on_recorded_windows(recorded, material, k):
    key = f"{material}_fail{k}"
    tan, c, phi, gamma = material_args(material)
    movable = recorded[f"{key}_movable"]
    intact, loose = recorded[f"{key}_intact"].copy(), recorded[f"{key}_loose"].copy()
    i_ref, l_ref = intact.copy(), loose.copy()
    conv = intact_failure.fail_intact(intact, loose, CELL_M, tan, c, phi, gamma, movable, 1e-5)
    expected = relax_ref.fail_intact(i_ref, l_ref, CELL_M, tan, c, phi, gamma, movable, 1e-5)
    assert_bits_equal(conv, expected)
    assert_bits_equal(intact, i_ref)
    assert_bits_equal(loose, l_ref)
    if material == "S1":  # the S2 pass cuts no face above H_c: nothing fails in its windows
        assert conv.any()


@pytest.mark.parametrize("material", ["S2", "S1"])
def test_relax_to_rest_is_the_reference_on_the_recorded_box(recorded, material):
    intact, loose = recorded[f"{material}_box_intact"], recorded[f"{material}_box_loose"]
    got, expected = relax_both(intact, loose, material, 11)
    assert expected[0] > 1000  # diffusion-limited: thousands of sweeps
    assert_same_relaxation(got, expected, (intact + loose).sum())
