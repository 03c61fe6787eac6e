"""Force assembly on the forward-leaning plate: directions, rake mapping, drag."""

import math

import numpy as np
import pytest

from skillgrade.sim.forces import ContactForce, drag_force, plate_contact_force, wedge_force
from skillgrade.sim.materials import PRESETS

S2 = PRESETS["S2"]


def test_contact_force_magnitude_and_sum():
    f = ContactForce(3.0, 0.0, 4.0) + ContactForce(0.0, 0.0, 0.0)
    assert f.magnitude_n == 5.0 and f.scaled(2).fz_n == 8.0


def test_plate_pressure_pushes_back_and_up():
    sink = np.full((4, 6), 0.01)
    f, area = plate_contact_force(sink, math.radians(45), 0.0025, S2, 0.15)
    assert f.fx_n < 0 and f.fz_n > 0 and area > 0
    # Normal along (-sin, cos) plus friction tan(delta) along -(cos, sin).
    t = math.tan(S2.tool_friction_angle_rad)
    assert f.fx_n / f.fz_n == pytest.approx(-(1 + t) / (1 - t))


def test_no_sinkage_no_plate_force():
    f, area = plate_contact_force(np.zeros((3, 3)), 0.5, 0.0025, S2, 0.15)
    assert f.magnitude_n == 0 and area == 0


def test_wedge_uses_least_resistance_mechanism():
    # At 45 deg the plate face (rake 135 deg) cannot lift a wedge: the dead wedge governs, finite.
    f = wedge_force(math.radians(45), 0.02, 0.15, S2, 0.0)
    assert math.isfinite(f.fx_n) and f.fx_n < 0
    assert wedge_force(math.radians(45), 0.0, 0.15, S2, 0.0).magnitude_n == 0


def test_drag_is_pile_weight_times_tan_phi():
    f = drag_force(2.0, S2)
    assert f.fx_n == pytest.approx(-2.0 * 9.81 * math.tan(S2.friction_angle_rad))


def test_pile_over_the_wedge_is_surcharge_and_only_the_pile_beyond_it_drags():
    from skillgrade.sim.forces import cut_and_pile_forces

    m, cell, theta = PRESETS["S2"], 0.0025, math.radians(45)
    none = np.zeros((60, 80))
    wedge0, drag0 = cut_and_pile_forces(theta, 0.02, none, cell, m, 0.15)
    assert drag0.magnitude_n == 0.0
    assert wedge0.magnitude_n == pytest.approx(wedge_force(theta, 0.02, 0.15, m, 0.0).magnitude_n)
    over = none.copy()
    over[:, :2] = 0.01  # within the first two columns: over a 2 cm deep wedge
    wedge1, drag1 = cut_and_pile_forces(theta, 0.02, over, cell, m, 0.15)
    assert wedge1.magnitude_n > wedge0.magnitude_n and drag1.magnitude_n == 0.0
    beyond = none.copy()
    beyond[:, 60:] = 0.01
    _, drag2 = cut_and_pile_forces(theta, 0.02, beyond, cell, m, 0.15)
    mass = beyond.sum() * cell * cell * m.bulk_density_kg_m3
    assert drag2.magnitude_n == pytest.approx(drag_force(mass, m).magnitude_n)


def test_kernels_match_their_numpy_oracle():
    """Plate pressure and pile sums against the NumPy forces (tests/sim/reference): the pile's
    split bit for bit; the plate load to round-off (the kernel's ``pow`` is the C library's,
    NumPy's is its own SIMD one on CPUs that have it, and they differ in the last bit)."""
    from skillgrade.sim.forces import cut_and_pile_forces
    from skillgrade.sim.materials import PRESETS
    from tests.sim.reference.plate_ref import cut_and_pile_forces_ref, plate_contact_force_ref

    rng = np.random.default_rng(11)
    for _ in range(500):
        m = PRESETS[str(rng.choice(["S1", "S2", "S3", "W1"]))]
        shape = (int(rng.integers(1, 70)), int(rng.integers(1, 60)))
        sink = np.maximum(rng.uniform(-0.01, 0.01, shape), 0.0)
        theta, sign = rng.uniform(0, 1.55), float(rng.choice([-1.0, 1.0]))
        f, area = plate_contact_force(sink, theta, 0.0025, m, 0.15, sign)
        g, area_ref = plate_contact_force_ref(sink, theta, 0.0025, m, 0.15, sign)
        assert area == area_ref
        for a, b in ((f.fx_n, g.fx_n), (f.fz_n, g.fz_n)):
            assert a == pytest.approx(b, rel=1e-13, abs=1e-300)
        rise = np.maximum(rng.uniform(-0.01, 0.02, shape), 0.0)
        depth = rng.uniform(0, 0.04)
        assert cut_and_pile_forces(theta, depth, rise, 0.0025, m, 0.15, sign) == cut_and_pile_forces_ref(
            theta, depth, rise, 0.0025, m, 0.15, sign
        )
