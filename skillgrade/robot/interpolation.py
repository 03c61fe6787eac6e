"""One-point linear interpolation and sorted search, compiled for the control cycle (issue 12).

:func:`interp` is ``np.interp(x, xs, zs)`` for one ``x``: numpy's formula and special cases, in
its order, so the value is the same to the bit; :func:`search_right` is
``np.searchsorted(xs, x, side="right")``. Written out rather than taken from numba's numpy
support, which costs seconds to compile on a cold cache.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def search_right(xs: np.ndarray, x: float) -> int:
    """The number of ``xs`` (ascending) at or below ``x``: where ``x`` goes after its equals."""
    lo, hi = 0, xs.size
    while lo < hi:
        mid = (lo + hi) // 2
        if x < xs[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@numba.njit(cache=True)
def interp(x: float, xs: np.ndarray, zs: np.ndarray) -> float:
    """``np.interp(x, xs, zs)`` for one ``x``: piecewise linear through (``xs``, ``zs``), held
    at the end values beyond them, NaN for NaN."""
    n = xs.size
    if math.isnan(x):
        return x
    if x < xs[0]:
        return zs[0]
    if x >= xs[n - 1]:
        return zs[n - 1]
    j = search_right(xs, x) - 1
    if xs[j] == x:
        return zs[j]
    slope = (zs[j + 1] - zs[j]) / (xs[j + 1] - xs[j])
    z = slope * (x - xs[j]) + zs[j]
    if math.isnan(z):  # as numpy: from the other end, or the flat value
        z = slope * (x - xs[j + 1]) + zs[j + 1]
        if math.isnan(z) and zs[j] == zs[j + 1]:
            z = zs[j]
    return z
