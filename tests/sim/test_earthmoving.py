"""Reece/McKyes wedge force: textbook case and its trends in depth, cohesion, surcharge and rake."""

import math

import numpy as np
import pytest

from skillgrade.sim.earthmoving import mckyes_force

DEG = math.pi / 180
GAMMA = 1800 * 9.81


def test_textbook_case_reproduces_mckyes():
    r = mckyes_force(60 * DEG, 20 * DEG, 35 * DEG, 0.5, 1.0, GAMMA)
    assert r.beta_rad / DEG == pytest.approx(28.1, abs=0.05)
    assert r.force_n == pytest.approx(8030, rel=0.002)
    assert r.horizontal_n == pytest.approx(r.force_n * math.sin(80 * DEG))
    assert r.vertical_n == pytest.approx(r.force_n * math.cos(80 * DEG))


def test_force_grows_with_depth_and_cohesion():
    f = [mckyes_force(45 * DEG, 20 * DEG, 35 * DEG, d, 0.15, 15350).force_n for d in (0.01, 0.02, 0.04)]
    assert f[0] < f[1] < f[2]
    # Pure gravity term: F ~ d^2.
    assert f[2] / f[1] == pytest.approx(4.0, rel=1e-3)
    c = [mckyes_force(45 * DEG, 20 * DEG, 35 * DEG, 0.03, 0.15, 15350, c).force_n for c in (0, 250, 500)]
    assert c[0] < c[1] < c[2]


def test_force_is_linear_in_surcharge():
    q = np.array([0.0, 200.0, 400.0, 800.0])
    f = np.array([mckyes_force(45 * DEG, 20 * DEG, 35 * DEG, 0.03, 0.15, 15350, 0, 0, qi).force_n for qi in q])
    slope = np.diff(f) / np.diff(q)
    assert slope.min() > 0
    # With the failure angle re-minimised the slope may drift only slightly.
    assert slope.max() / slope.min() == pytest.approx(1.0, abs=0.02)


def test_force_is_u_shaped_in_rake_angle():
    alphas = np.arange(10, 91, 5) * DEG
    f = np.array([mckyes_force(a, 20 * DEG, 35 * DEG, 0.5, 1.0, GAMMA).force_n for a in alphas])
    i = int(np.argmin(f))
    assert 0 < i < len(f) - 1
    assert np.all(np.diff(f[: i + 1]) < 0) and np.all(np.diff(f[i:]) > 0)


def test_overhanging_face_that_pushes_down_forms_no_wedge():
    # The grading plate at 45 deg has a geometric rake of 135 deg: D < 0 for every beta.
    assert math.isinf(mckyes_force(135 * DEG, 20 * DEG, 35 * DEG, 0.03, 0.15, 15350).force_n)


def test_zero_depth_is_zero_force():
    assert mckyes_force(45 * DEG, 20 * DEG, 35 * DEG, 0.0, 0.15, 15350).force_n == 0.0


def test_the_compiled_minimum_matches_the_numpy_oracle():
    """The failure angle and force of every call equal the NumPy search's (tests/sim/reference)."""
    from tests.sim.reference.plate_ref import mckyes_force_ref

    rng = np.random.default_rng(2)
    for _ in range(2000):
        args = (rng.uniform(0.2, 2.9), rng.uniform(0.2, 0.5), rng.uniform(0.5, 0.8), rng.uniform(-0.01, 0.06),
                0.15, 15350.0, float(rng.choice([0.0, 250.0, 500.0])), rng.uniform(0, 300), rng.uniform(0, 800))
        got, want = mckyes_force(*args), mckyes_force_ref(*args)
        assert got.force_n == want.force_n or (math.isinf(got.force_n) and math.isinf(want.force_n))
        assert got.beta_rad == want.beta_rad or (math.isnan(got.beta_rad) and math.isnan(want.beta_rad))
