import math

import numpy as np
import pytest

from skillgrade.robot.force_estimation import (
    TorqueSensorModel,
    TorqueSensorSpec,
    WrenchEstimator,
)
from skillgrade.robot.reachability import check_reachable, poses_along_x


@pytest.fixture(scope="module")
def grading_qs(gen3, gen3_ik):
    x = np.linspace(0.125, 0.725, 7)
    report = check_reachable(gen3, poses_along_x(x, 0.1, math.radians(30), 0.33), gen3_ik)
    assert report.reachable
    return report.configurations


def test_recovery_is_exact_without_noise(gen3, grading_qs):
    est = WrenchEstimator(gen3)
    rng = np.random.default_rng(3)
    for q in grading_qs:
        for _ in range(20):
            f = rng.uniform(-150, 150, 3)
            w = est.estimate(q, est.joint_torques(q, f), time_s=1.5)
            np.testing.assert_allclose(w.force_n, f, atol=1e-9)
            np.testing.assert_allclose(w.moment_nm, 0.0, atol=1e-9)
            assert w.time_s == 1.5 and w.force_magnitude_n == pytest.approx(np.linalg.norm(f))


def test_moments_are_recovered_too(gen3, grading_qs):
    est = WrenchEstimator(gen3)
    q = grading_qs[3]
    tau = est.joint_torques(q, np.array([10.0, -5.0, 20.0]), np.array([0.5, -1.0, 0.2]))
    w = est.estimate(q, tau)
    np.testing.assert_allclose(w.moment_nm, [0.5, -1.0, 0.2], atol=1e-9)


def test_no_force_reads_zero_with_the_tool_mass_compensated(gen3, grading_qs):
    est = WrenchEstimator(gen3)
    for q in grading_qs:
        tau = est.joint_torques(q, np.zeros(3))
        assert np.abs(tau).max() > 1.0  # the arm does carry its weight and the tool's
        np.testing.assert_allclose(est.estimate(q, tau).force_n, 0.0, atol=1e-9)


def test_sensor_errors_give_the_reported_drift_and_noise(gen3, grading_qs):
    """Bias drift: 10-20 N standard deviation of the force estimate (DESIGN §4); noise: a few N."""
    est = WrenchEstimator(gen3)
    spec = TorqueSensorSpec()
    drift, noise = [], []
    for seed, q in enumerate(grading_qs):
        tau = est.joint_torques(q, np.zeros(3))
        bias_only = TorqueSensorModel(TorqueSensorSpec(noise_std_nm=(0.0,) * 7), seed)
        noise_only = TorqueSensorModel(TorqueSensorSpec(bias_std_nm=(0.0,) * 7), seed)
        for _ in range(400):  # bias samples 10 s apart over ~67 min
            drift.append(est.estimate(q, tau + bias_only.error(10.0)).force_n)
            noise.append(est.estimate(q, tau + noise_only.error(0.001)).force_n)
    drift_std = float(np.sqrt(np.mean(np.sum(np.square(drift), axis=1))))
    noise_std = float(np.sqrt(np.mean(np.sum(np.square(noise), axis=1))))
    assert 10.0 <= drift_std <= 20.0, drift_std
    assert 1.0 <= noise_std <= 4.0, noise_std
    assert spec.bias_time_constant_s == 120.0


def test_bias_is_slow_and_starts_at_zero():
    model = TorqueSensorModel(TorqueSensorSpec(noise_std_nm=(0.0,) * 7), seed=0)
    first = model.error(0.001)
    assert np.abs(first).max() < 0.2  # one millisecond of drift
    for _ in range(1000):
        model.error(0.001)
    assert np.abs(model.bias_nm - first).max() < 0.5  # one second later: still small


def test_sensor_is_deterministic_with_a_seed():
    a, b = TorqueSensorModel(TorqueSensorSpec(), 7), TorqueSensorModel(TorqueSensorSpec(), 7)
    assert np.array_equal(a.error(0.001), b.error(0.001))
    assert not np.array_equal(a.error(0.001), TorqueSensorModel(TorqueSensorSpec(), 8).error(0.001))


def test_ideal_sensor_has_no_error():
    model = TorqueSensorModel(TorqueSensorSpec.ideal(6), 0)
    assert np.array_equal(model.error(0.001), np.zeros(6))


def test_the_compiled_sensor_error_follows_the_numpy_model_to_the_bit():
    """The Ornstein-Uhlenbeck update in numpy, reading by reading, as before it was compiled and
    its draws taken in blocks (issue 12)."""
    spec = TorqueSensorSpec()
    model, rng = TorqueSensorModel(spec, seed=9), np.random.default_rng(9)
    noise, bias_std = np.asarray(spec.noise_std_nm), np.asarray(spec.bias_std_nm)
    bias = np.zeros(7)
    for dt in [0.025] * 600 + [0.001, 10.0] + [0.025] * 10:  # across a block of draws
        decay = math.exp(-dt / spec.bias_time_constant_s)
        n = rng.standard_normal((2, 7))
        bias = decay * bias + bias_std * math.sqrt(1.0 - decay * decay) * n[0]
        assert np.array_equal(model.error(dt), bias + noise * n[1])
        assert np.array_equal(model.bias_nm, bias)
