"""NumPy's summation order, as a numba kernel: so that the simulator's kernels add up exactly what
the NumPy code they replaced added up, bit for bit.

``np.sum`` of float64 does not add left to right: along the contiguous axis it sums pairwise
(NumPy's ``pairwise_sum``: fewer than 8 values in order; up to 128 in eight interleaved partial
sums; beyond that the two halves, split at a multiple of 8, recursively). Its error grows like
log n rather than n, and a plain loop differs from it in the last bits, which a closed loop can
amplify into a different run. Reductions over a C-contiguous block coalesce into one such sum;
a strided 2-D block NumPy buffers and sums in chunks of whole rows (:func:`block_sum`).
"""

from __future__ import annotations

import numba
import numpy as np

_BLOCK = 128  # NumPy's PW_BLOCKSIZE
_BUFFER = 8192  # NumPy's default iterator buffer (np.getbufsize())


@numba.njit(cache=True)
def _leaf_sum(a: np.ndarray, start: int, n: int, stride: int) -> float:
    """NumPy's pairwise sum for ``n <= 128`` values: in order below 8, else eight partial sums."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i * stride]
        return res
    r0 = a[start]
    r1 = a[start + stride]
    r2 = a[start + 2 * stride]
    r3 = a[start + 3 * stride]
    r4 = a[start + 4 * stride]
    r5 = a[start + 5 * stride]
    r6 = a[start + 6 * stride]
    r7 = a[start + 7 * stride]
    i = 8
    stop = n - n % 8
    while i < stop:
        k = start + i * stride
        r0 += a[k]
        r1 += a[k + stride]
        r2 += a[k + 2 * stride]
        r3 += a[k + 3 * stride]
        r4 += a[k + 4 * stride]
        r5 += a[k + 5 * stride]
        r6 += a[k + 6 * stride]
        r7 += a[k + 7 * stride]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i * stride]
        i += 1
    return res


@numba.njit(cache=True)
def pairwise_sum(a: np.ndarray, start: int, n: int, stride: int) -> float:
    """``np.sum`` of the ``n`` values ``a[start], a[start + stride], ...`` of the 1-D array ``a``.

    Above 128 values NumPy recurses on two halves (split at a multiple of 8); the recursion is
    walked here with an explicit stack (numba's cache does not reload recursive functions safely).
    """
    if n <= _BLOCK:
        return _leaf_sum(a, start, n, stride)
    depth = 64  # halving from 2**63 values: more than enough
    starts = np.empty(depth, np.int64)
    sizes = np.empty(depth, np.int64)
    phase = np.zeros(depth, np.int64)
    left = np.empty(depth)
    top = 0
    starts[0], sizes[0] = start, n
    ret = 0.0
    while top >= 0:
        m = sizes[top]
        half = m // 2
        half -= half % 8
        if phase[top] == 0:
            if m <= _BLOCK:
                ret = _leaf_sum(a, starts[top], m, stride)
                top -= 1
                continue
            phase[top] = 1
            starts[top + 1], sizes[top + 1], phase[top + 1] = starts[top], half, 0
            top += 1
        elif phase[top] == 1:
            left[top] = ret
            phase[top] = 2
            starts[top + 1], sizes[top + 1], phase[top + 1] = starts[top] + half * stride, m - half, 0
            top += 1
        else:
            ret = left[top] + ret
            top -= 1
    return ret


@numba.njit(cache=True)
def block_sum(a: np.ndarray, r0: int, r1: int, c0: int, c1: int, scratch: np.ndarray) -> float:
    """``np.sum`` of the block ``a[r0:r1, c0:c1]`` of a C-contiguous 2-D array.

    A contiguous block (whole rows, or one row) is one pairwise sum. A strided one NumPy copies, in
    row-major order, into its iterator's buffer (8192 values, filled with whole rows) and sums each
    buffer pairwise in turn; ``scratch`` (1-D float64, at least ``min(size, 8192)`` long) plays that
    buffer.
    """
    rows, cols = r1 - r0, c1 - c0
    if rows <= 0 or cols <= 0:
        return 0.0
    flat = a.reshape(-1)
    width = a.shape[1]
    if rows == 1 or cols == width:
        return pairwise_sum(flat, r0 * width + c0, rows * cols, 1)
    chunk = max(_BUFFER // cols, 1) * cols
    total = 0.0
    filled = 0
    for r in range(r0, r1):
        for c in range(c0, c1):
            scratch[filled] = a[r, c]
            filled += 1
        if filled + cols > chunk:
            total += pairwise_sum(scratch, 0, filled, 1)
            filled = 0
    if filled:
        total += pairwise_sum(scratch, 0, filled, 1)
    return total
