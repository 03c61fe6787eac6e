"""The small linear solves of the control cycle (DESIGN §5: solves, never ``pinv``).

The IK step and the force estimate each solve one 6 x 6 system per control cycle. Of the ~10 us
``np.linalg.solve`` takes for it, LAPACK's ``gesv`` is about one: the rest is the wrapper's checks
and the switch of the floating-point error state that turns a singular matrix into an exception
(issue 12). :func:`solve` calls the same numpy LAPACK routine directly, so the solution is the same
to the bit, and checks the result instead.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.linalg import LinAlgError

try:  # numpy's own LAPACK gufuncs: private, so a numpy without them falls back to the public solve
    from numpy.linalg import _umath_linalg
except ImportError:  # pragma: no cover - every numpy from 1.26 to 2.4 has them
    _umath_linalg = None


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for a float64 ``a`` (n x n) and ``b`` (n, or n x k).

    A singular ``a`` raises :class:`numpy.linalg.LinAlgError` as ``np.linalg.solve`` does (after
    numpy's warning of the invalid value): where LAPACK fails, numpy fills the solution with NaN,
    so its first element tells (a NaN input that reaches it raises too).
    """
    if _umath_linalg is None:
        return np.linalg.solve(a, b)
    x = _umath_linalg.solve1(a, b) if b.ndim == 1 else _umath_linalg.solve(a, b)
    if math.isnan(x.item(0)):
        raise LinAlgError("Singular matrix")
    return x
