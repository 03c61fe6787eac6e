import numpy as np
import pytest

from skillgrade.world_model import generators as gen
from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile

X = np.linspace(0.125, 0.725, 241)


def test_natural_spline_passes_through_its_knots_and_reproduces_a_line():
    kx = np.linspace(0, 1, 6)
    kz = np.array([0.0, 1.0, -1.0, 2.0, 0.5, 0.0])
    assert gen.natural_cubic_spline(kx, kz, kx) == pytest.approx(kz)
    assert gen.natural_cubic_spline(kx, 2 * kx + 1, np.array([0.33, 0.77])) == pytest.approx([1.66, 2.54])


def test_natural_spline_has_continuous_slope_and_zero_end_curvature():
    kx = np.linspace(0, 1, 5)
    kz = np.array([0.0, 1.0, 0.0, 1.0, 0.0])
    x = np.linspace(0, 1, 4001)
    z = gen.natural_cubic_spline(kx, kz, x)
    slope = np.diff(z) / np.diff(x)
    assert np.max(np.abs(np.diff(slope))) < 0.05  # no kink at the knots
    curvature = np.diff(z, 2) / (x[1] - x[0]) ** 2
    assert abs(curvature[0]) < 0.1 and abs(curvature[-1]) < 0.1


def test_spline_profile_is_seeded_and_bounded():
    a = gen.spline_profile(X, base_height_m=0.1, amplitude_m=0.04, n_points=15, seed=3)
    assert a == gen.spline_profile(X, 0.1, 0.04, 15, seed=3)
    assert a != gen.spline_profile(X, 0.1, 0.04, 15, seed=4)
    assert a.z_m.min() > 0.1 - 0.04 and a.z_m.max() < 0.1 + 0.04  # overshoot stays moderate
    knots = np.linspace(X[0], X[-1], 15)
    assert np.all(np.abs(a.height_at(knots) - 0.1) <= 0.02 + 1e-4)


def test_step_and_staircase_shapes():
    step = gen.step_profile(X, step_x_m=0.425, height_before_m=0.12, height_after_m=0.07)
    assert step.height_at(0.3) == 0.12 and step.height_at(0.6) == 0.07
    stairs = gen.staircase_profile(X, top_height_m=0.13, step_height_m=0.02, steps_down=2, steps_up=2)
    levels = np.unique(np.round(stairs.z_m, 6))
    assert levels.tolist() == pytest.approx([0.09, 0.11, 0.13])
    treads = np.split(stairs.z_m, np.flatnonzero(np.diff(stairs.z_m)) + 1)
    assert [round(t[0], 3) for t in treads] == [0.13, 0.11, 0.09, 0.11, 0.13]


def test_points_and_flat():
    points = gen.points_profile(X, [(0.725, 0.1), (0.125, 0.0)])
    assert points.height_at(0.425) == pytest.approx(0.05)
    assert np.all(gen.flat_profile(X, 0.08).z_m == 0.08)


@pytest.mark.parametrize("make", [gen.offset_initial, gen.level_initial, gen.mound_initial])
def test_initial_profiles_obey_assumption_1_with_the_requested_pe(make):
    desired = gen.spline_profile(X, 0.1, 0.04, seed=1)
    initial = make(desired, 0.055)
    assert np.all(initial.z_m >= desired.z_m)
    assert profile_error(initial, desired) == pytest.approx(0.055, rel=1e-9)


def test_level_initial_refuses_an_impossible_pe():
    desired = Profile(X, np.where(X < 0.4, 0.05, 0.15))  # 10 cm step: a level surface is far off
    with pytest.raises(ValueError, match="level initial surface"):
        gen.level_initial(desired, 0.01)


def test_mound_is_seeded():
    desired = gen.flat_profile(X, 0.1)
    assert gen.mound_initial(desired, 0.05, seed=2) == gen.mound_initial(desired, 0.05, seed=2)
    assert gen.mound_initial(desired, 0.05, seed=2) != gen.mound_initial(desired, 0.05, seed=3)


def test_raked_grooves_sit_a_pitch_apart_below_the_cover():
    desired = gen.flat_profile(np.linspace(0.25, 0.50, 1001), 0.1)  # 0.25 mm samples
    raked = gen.raked_initial(desired, cover_m=0.004, groove_depth_m=0.0055, groove_width_m=0.01, groove_spacing_m=0.025)
    assert raked.z_m.max() == pytest.approx(0.104) and raked.z_m.min() == pytest.approx(0.0985)
    bottom = np.isclose(raked.z_m, 0.0985)
    starts = desired.x_m[np.flatnonzero(np.diff(bottom.astype(int)) == 1) + 1]
    assert starts.size == 10  # 25 cm of bed, a groove every 2.5 cm, the first half a pitch in
    assert np.diff(starts) == pytest.approx(0.025, abs=3e-4)
    assert starts[0] == pytest.approx(0.25 + 0.0125 - 0.0025, abs=3e-4)  # flat bottom: half the width
    lowered = raked.z_m < 0.104 - 1e-12
    # each groove is 1 cm wide: 39 samples 0.25 mm apart strictly inside its edges
    assert lowered.sum() == 10 * 39


def test_raked_initial_refuses_grooves_wider_than_their_pitch():
    desired = gen.flat_profile(X, 0.1)
    with pytest.raises(ValueError, match="do not fit"):
        gen.raked_initial(desired, 0.004, 0.005, 0.03, 0.025)
    with pytest.raises(ValueError, match="positive"):
        gen.raked_initial(desired, 0.004, 0.0, 0.01, 0.025)
