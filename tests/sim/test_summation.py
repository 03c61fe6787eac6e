"""NumPy's summation order in numba: equal to ``np.sum`` bit for bit, on every shape that matters."""

import numpy as np
import pytest

from skillgrade.sim.summation import block_sum, pairwise_sum


def values(rng, shape):
    # Magnitudes spread over nine decades so that any change of order shows in the last bits.
    return rng.standard_normal(shape) * 10.0 ** rng.uniform(-6, 3, shape)


@pytest.mark.parametrize("n", [*range(0, 140), 255, 256, 257, 1000, 4097, 8192, 10001])
def test_pairwise_sum_is_numpys_sum(n):
    rng = np.random.default_rng(n)
    a = values(rng, n)
    assert pairwise_sum(a, 0, n, 1) == a.sum()
    assert pairwise_sum(a, 1, (n - 1) // 3, 3) == a[1::3][: (n - 1) // 3].sum()


def test_a_loop_in_order_would_differ():
    """The order matters: a left-to-right loop misses NumPy's sum (the test above can fail)."""
    rng = np.random.default_rng(0)
    misses = 0
    for _ in range(200):
        a = values(rng, 300)
        acc = 0.0
        for v in a:
            acc += v
        misses += acc != a.sum()
    assert misses > 50


def test_block_sum_is_numpys_sum_of_the_block():
    """Contiguous blocks, strided ones, and strided ones over NumPy's 8192-value buffer."""
    rng = np.random.default_rng(1)
    scratch = np.empty(8192)
    for _ in range(1500):
        ny, nx = rng.integers(1, 300), rng.integers(1, 120)
        a = values(rng, (ny, nx))
        r0, r1 = sorted(rng.integers(0, ny + 1, 2))
        c0, c1 = sorted(rng.integers(0, nx + 1, 2))
        if rng.random() < 0.3:
            c0, c1 = 0, nx
        assert block_sum(a, r0, r1, c0, c1, scratch) == a[r0:r1, c0:c1].sum()
