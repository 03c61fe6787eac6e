"""The stable projection (skillgrade.planning.stable_projection): exact, a bound, and its slope law."""

import inspect
import itertools
import math

import numpy as np
import pytest

from skillgrade.planning.material_envelope import MaterialLimits
from skillgrade.planning.stable_projection import (
    RELAX_DEAD_BAND_M,
    project_bounded_steps,
    stable_projection,
    steepest_held_tan,
)
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.relax import relax_to_rest
from skillgrade.sim.sandbox import SandBox
from skillgrade.world_model.slope_stability import culmann_stable_height_m

CELL_M = 0.0025
X = np.arange(0.0, 0.4, CELL_M) + CELL_M / 2
WEAK = MaterialLimits(math.radians(33), 5.0, math.radians(33), 15000.0)


def limits(name):
    m = PRESETS[name]
    return MaterialLimits(m.repose_angle_rad, m.cohesion_pa, m.friction_angle_rad, m.unit_weight_n_m3)


def brute_force(d, b):
    """The QP's minimiser by enumerating active sets: each interval free, at +b or at -b; the
    equality-constrained least squares of each set, the best feasible one (exact for a convex QP)."""
    best, best_cost = None, math.inf
    for signs in itertools.product((0, 1, -1), repeat=d.size - 1):
        z = np.empty(d.size)
        start = 0
        for k in range(d.size):  # blocks tied by active constraints: base + offsets
            if k == d.size - 1 or signs[k] == 0:
                offsets = np.concatenate(([0.0], np.cumsum([signs[j] * b[j] for j in range(start, k)])))
                z[start:k + 1] = np.mean(d[start:k + 1] - offsets) + offsets
                start = k + 1
        if np.all(np.abs(np.diff(z)) <= b + 1e-12):
            cost = float(np.sum((z - d) ** 2))
            if cost < best_cost:
                best, best_cost = z, cost
    return best


@pytest.mark.parametrize("seed", range(12))
def test_the_projection_is_the_brute_force_minimiser_of_small_problems(seed):
    rng = np.random.default_rng(seed)
    d = rng.normal(0.0, 0.02, 7)
    b = rng.uniform(0.0, 0.02, 6)
    b[rng.integers(0, 6)] = 0.0 if seed % 3 == 0 else b[0]  # now and then a tied pair
    np.testing.assert_allclose(project_bounded_steps(d, b), brute_force(d, b), atol=1e-12)


def test_no_feasible_profile_is_nearer_than_the_projection():
    rng = np.random.default_rng(5)
    d = np.cumsum(rng.normal(0.0, 0.004, 300))
    b = np.full(299, 0.0015)
    b[100:120] = np.inf  # free intervals too
    z = project_bounded_steps(d, b)
    assert np.all(np.abs(np.diff(z)) <= b + 1e-12)
    for _ in range(200):  # the optimality condition (d - z) . (y - z) <= 0 for feasible y
        y = np.concatenate(([rng.normal(d[0], 0.01)], rng.uniform(-1, 1, 299) * np.minimum(b, 0.01))).cumsum()
        assert np.dot(d - z, y - z) <= 1e-12
        assert np.sum((y - d) ** 2) >= np.sum((z - d) ** 2)


def test_a_dry_step_projects_to_a_ramp_at_the_limit_centred_on_it():
    h, j = 0.05, 80
    d = np.where(np.arange(X.size) < j, 0.12, 0.12 - h)
    s = steepest_held_tan(limits("S1"), CELL_M)
    z = stable_projection(X, d, limits("S1"), CELL_M)
    ramp = np.clip(h / 2 + s * CELL_M * (j - 0.5 - np.arange(X.size)), 0.0, h) + 0.12 - h
    np.testing.assert_allclose(z, ramp, atol=1e-12)
    assert np.sum(z != d) == 2 * math.ceil(h / 2 / (s * CELL_M) - 0.5)  # as many moved above as below


def test_a_profile_the_material_holds_projects_onto_itself():
    gentle = 0.1 + 0.01 * np.sin(X / 0.05)  # slopes up to 11 deg
    np.testing.assert_array_equal(stable_projection(X, gentle, limits("S1"), CELL_M), gentle)
    step = np.where(X < 0.2, 0.12, 0.07)  # a 5 cm step: S2 holds it (DESIGN §4, Fig. 8d)
    np.testing.assert_array_equal(stable_projection(X, step, limits("S2"), CELL_M), step)


def test_the_slope_law_is_repose_plus_the_dead_band_dry_and_one_cell_faces_cohesive():
    assert inspect.signature(SandBox).parameters["tol_m"].default == RELAX_DEAD_BAND_M
    s1 = steepest_held_tan(limits("S1"), CELL_M)
    assert s1 == pytest.approx(math.tan(math.radians(33)) + RELAX_DEAD_BAND_M / CELL_M)
    steeper_phi = MaterialLimits(math.radians(30), 0.0, math.radians(36), 15000.0)
    assert steepest_held_tan(steeper_phi, CELL_M) == pytest.approx(math.tan(math.radians(36)) + 0.004)
    i = math.atan(steepest_held_tan(WEAK, CELL_M) - RELAX_DEAD_BAND_M / CELL_M)
    assert math.radians(45) < i < math.radians(89)
    h_c = culmann_stable_height_m(np.array([i]), WEAK.cohesion_pa, WEAK.friction_angle_rad, WEAK.unit_weight_n_m3)
    assert float(h_c[0]) == pytest.approx(CELL_M * math.tan(i), rel=1e-6)  # a one-cell face at its H_c


def relaxed(material, intact, seed=0):
    """The surface (m) the simulator's relaxation leaves from ``intact`` with a loose sprinkle."""
    m = PRESETS[material] if isinstance(material, str) else material
    rng = np.random.default_rng(seed)
    intact, loose = intact.copy(), rng.uniform(0.0, 0.004, intact.shape)
    relax_to_rest(intact, loose, None, CELL_M, math.tan(m.repose_angle_rad), m.cohesion_pa, m.friction_angle_rad,
                  m.unit_weight_n_m3, lambda: rng.permutation(8), RELAX_DEAD_BAND_M)
    return intact + loose


@pytest.mark.parametrize("material", ["S1", "weak"])
def test_no_surface_the_simulator_leaves_is_steeper_or_nearer_than_the_bound(material):
    rng = np.random.default_rng(2)
    rows = 6
    step = np.where(X < 0.2, 0.12, 0.07)
    rough = step + rng.normal(0.0, 0.003, X.size)
    weak = PRESETS["S1"].with_overrides(cohesion_pa=5.0)
    m = PRESETS["S1"] if material == "S1" else weak
    lim = limits("S1") if material == "S1" else MaterialLimits(m.repose_angle_rad, 5.0, m.friction_angle_rad,
                                                              m.unit_weight_n_m3)
    s = steepest_held_tan(lim, CELL_M)
    for start in (step, rough):
        surface = relaxed(m, np.tile(start, (rows, 1)))
        assert np.max(np.abs(np.diff(surface, axis=1))) <= s * CELL_M + 1e-12
        profile = surface.mean(axis=0)  # the track's average, as a measured profile
        bound = stable_projection(X, step, lim, CELL_M)
        assert np.sqrt(np.mean((profile - step) ** 2)) >= np.sqrt(np.mean((bound - step) ** 2))
        assert not np.allclose(profile, step, atol=1e-3)  # the face did fail: the check is not empty
