"""Reece's fundamental earthmoving equation with the McKyes-Ali wedge (DESIGN §4, "Blade force").

A blade of width ``w`` moving through soil at depth ``d`` fails a wedge in front of it along a plane
rising at the failure angle ``beta``. Reece (1964) wrote the resistance as

    F = w (gamma d^2 N_gamma + c d N_c + c_a d N_a + q d N_q)

and McKyes & Ali (1977; McKyes, *Soil Cutting and Tillage*, 1985, ch. 4) give the factors of the
two-dimensional wedge, with rake angle ``alpha`` (blade face to the horizontal, measured on the soil
side's back, so 90 deg is a vertical blade), soil friction ``phi`` and soil-tool friction ``delta``:

    D       = cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)
    N_gamma = (cot alpha + cot beta) / (2 D)
    N_c     = (1 + cot beta cot(beta + phi)) / D
    N_a     = (1 - cot alpha cot(beta + phi)) / D
    N_q     = (cot alpha + cot beta) / D

The soil chooses the failure angle that minimises ``F`` (upper-bound theorem); where ``D <= 0`` or the
wedge has no area (``cot beta <= -cot alpha``) no passive wedge can form at that ``beta``. If none
can form at any ``beta`` the blade cannot fail the soil in this mode and :func:`mckyes_force` returns
``inf`` (the caller then uses another mechanism). The resultant acts on the blade at ``delta`` from
its normal: horizontal ``F sin(alpha + delta)`` against the travel, vertical ``F cos(alpha + delta)``
(downward on the blade while ``alpha + delta < 90 deg``).

Textbook check (McKyes 1985): alpha 60, delta 20, phi 35 deg, d 0.5 m, rho 1800 kg/m^3, w 1 m gives
beta* = 28.1 deg and F = 8.03 kN.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numba
import numpy as np

G_M_S2 = 9.81

# Failure angles searched (rad): a uniform 0.02 deg grid. The factors depend on the angles only, so
# they are tabulated once per (alpha, delta, phi) and each call is a compiled pass over the table.
_BETAS = np.radians(np.linspace(0.5, 89.5, 4451))


@dataclass(frozen=True)
class WedgeForce:
    """Result of :func:`mckyes_force`.

    Attributes:
        force_n: resultant ``F`` on the blade (N); ``inf`` if no passive wedge can form.
        beta_rad: failure angle that minimises ``F`` (rad); ``nan`` if none.
        horizontal_n: ``F sin(alpha + delta)`` (N), the resistance against the travel.
        vertical_n: ``F cos(alpha + delta)`` (N), positive = pushing the blade DOWN.
    """

    force_n: float
    beta_rad: float
    horizontal_n: float
    vertical_n: float


def _factors(alpha: float, delta: float, phi: float, beta: np.ndarray):
    cot_a = 1.0 / math.tan(alpha) if abs(math.tan(alpha)) > 1e-12 else 0.0
    cot_b = 1.0 / np.tan(beta)
    cot_bp = 1.0 / np.tan(beta + phi)
    d = math.cos(alpha + delta) + math.sin(alpha + delta) * cot_bp
    area = cot_a + cot_b  # 2 x wedge area / d^2; must be positive
    ok = (d > 1e-9) & (area > 0)
    d = np.where(ok, d, 1.0)
    n_gamma = area / (2 * d)
    n_c = (1 + cot_b * cot_bp) / d
    n_a = (1 - cot_a * cot_bp) / d
    n_q = area / d
    return ok, n_gamma, n_c, n_a, n_q


@functools.lru_cache(maxsize=256)
def _table(alpha: float, delta: float, phi: float):
    """Indices into ``_BETAS`` of the admissible failure angles, and the factors there."""
    ok, ng, nc, na, nq = _factors(alpha, delta, phi, _BETAS)
    idx = np.flatnonzero(ok)
    return idx, ng[idx], nc[idx], na[idx], nq[idx]


def mckyes_force(
    alpha_rad: float,
    delta_rad: float,
    phi_rad: float,
    depth_m: float,
    width_m: float,
    unit_weight_n_m3: float,
    cohesion_pa: float = 0.0,
    adhesion_pa: float = 0.0,
    surcharge_pa: float = 0.0,
) -> WedgeForce:
    """Minimum-resistance McKyes wedge force on a blade (N), failure angle minimised.

    Args:
        alpha_rad: rake angle (rad), face to horizontal; may exceed pi/2 (overhanging face).
        delta_rad: soil-blade friction angle (rad).
        phi_rad: soil internal friction angle (rad).
        depth_m: cutting depth d (m).
        width_m: blade width w (m).
        unit_weight_n_m3: gamma = rho g (N/m^3).
        cohesion_pa, adhesion_pa: c and c_a (Pa).
        surcharge_pa: q on the soil surface over the wedge (Pa).
    """
    if depth_m <= 0 or width_m <= 0:
        return WedgeForce(0.0, math.nan, 0.0, 0.0)

    idx, ng, nc, na, nq = _table(float(alpha_rad), float(delta_rad), float(phi_rad))
    if idx.size == 0:
        return WedgeForce(math.inf, math.nan, math.inf, math.inf)
    j, force = _least_resistance(
        ng, nc, na, nq, width_m,
        unit_weight_n_m3 * depth_m**2, cohesion_pa * depth_m, adhesion_pa * depth_m, surcharge_pa * depth_m,
    )
    beta = float(_BETAS[idx[j]])
    if not math.isfinite(force):
        return WedgeForce(math.inf, math.nan, math.inf, math.inf)
    return WedgeForce(
        force,
        beta,
        force * math.sin(alpha_rad + delta_rad),
        force * math.cos(alpha_rad + delta_rad),
    )


@numba.njit(cache=True)
def _least_resistance(n_gamma, n_c, n_a, n_q, width_m, weight_term, cohesion_term, adhesion_term, surcharge_term):
    """Index and value of the smallest positive ``F = w (a N_gamma + b N_c + c N_a + d N_q)`` over
    the tabulated failure angles (the first one on ties); ``inf`` where none is positive (a
    non-physical, negative factor means the mechanism is not admissible at that beta)."""
    best_j = 0
    best = np.inf
    for j in range(n_gamma.size):
        f = width_m * (
            weight_term * n_gamma[j] + cohesion_term * n_c[j] + adhesion_term * n_a[j] + surcharge_term * n_q[j]
        )
        if f > 0 and f < best:
            best, best_j = f, j
    return best_j, best
