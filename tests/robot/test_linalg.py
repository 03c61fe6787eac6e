import numpy as np
import pytest

from skillgrade.robot.linalg import solve


def test_solve_is_numpys_solve_to_the_bit():
    rng = np.random.default_rng(4)
    for _ in range(200):
        j = rng.normal(size=(6, 7))
        a = j @ j.T + 4e-4 * np.eye(6)
        b1, b2 = rng.normal(size=6), rng.normal(size=(6, 2))
        assert np.array_equal(solve(a, b1), np.linalg.solve(a, b1))
        assert np.array_equal(solve(a, b2), np.linalg.solve(a, b2))


def test_a_singular_matrix_raises_as_numpy_does():
    with pytest.raises(np.linalg.LinAlgError), pytest.warns(RuntimeWarning):
        solve(np.zeros((6, 6)), np.ones(6))
