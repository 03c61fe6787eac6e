"""Joint-velocity commands within the joint limits, compiled for the control cycle (issue 12).

Every control cycle the IK step (:mod:`skillgrade.robot.ik`) and the simulated arm
(:mod:`skillgrade.robot.simulated_arm`) bound a joint-velocity vector (rad/s) so that no bounded
joint passes its position limit within the period and no joint exceeds its speed limit. On seven
joints numpy spends ~10 us per cycle in call overhead; these kernels do the same operations in the
same order, element by element, so the commands are the same to the bit (numpy's clip, minimum
and maximum rules, NaN included).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def _minimum(a: float, b: float) -> float:
    """``np.minimum`` of two values: NaN wins."""
    return a if a < b or math.isnan(a) else b


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def _maximum(a: float, b: float) -> float:
    """``np.maximum`` of two values: NaN wins."""
    return a if a > b or math.isnan(a) else b


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def clip_scalar(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one value: the maximum with ``lo``, then the minimum with ``hi``."""
    return _minimum(_maximum(x, lo), hi)


@numba.njit(cache=True)
def clip_to_speed_limits(v: np.ndarray, vmax: np.ndarray) -> None:
    """Clip, in place, each joint's velocity ``v[j]`` (rad/s) to ``[-vmax[j], vmax[j]]``."""
    for j in range(v.size):
        v[j] = clip_scalar(v[j], -vmax[j], vmax[j])


@numba.njit(cache=True)
def clip_to_position_limits(
    v: np.ndarray, q: np.ndarray, bounded: np.ndarray, bounded_q: np.ndarray,
    lower: np.ndarray, upper: np.ndarray, dt_s: float,
) -> None:
    """Clip, in place, the velocity ``v[bounded[k]]`` (rad/s) of each bounded joint so that from
    ``q[bounded_q[k]]`` (rad) it ends the period ``dt_s`` (s) within ``[lower[k], upper[k]]`` (rad),
    or, already outside, moves no further out."""
    for k in range(bounded.size):
        a = q[bounded_q[k]]
        lo = _minimum((lower[k] - a) / dt_s, 0.0)
        hi = _maximum((upper[k] - a) / dt_s, 0.0)
        j = bounded[k]
        v[j] = clip_scalar(v[j], lo, hi)


@numba.njit(cache=True)
def scale_to_speed_limits(v: np.ndarray, vmax: np.ndarray) -> np.ndarray:
    """``v`` (rad/s) scaled down, direction kept, until every joint is within ``vmax`` (rad/s);
    ``v`` itself if it already is."""
    scale = -math.inf
    for j in range(v.size):
        ratio = abs(v[j]) / vmax[j]
        if math.isnan(ratio):
            return v  # as np.max: NaN is the maximum, and NaN > 1 is false
        scale = max(scale, ratio)
    if scale > 1.0:
        return v / scale
    return v
