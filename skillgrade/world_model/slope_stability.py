"""Stability of a cohesive face: Culmann's critical height (tree- and simulator-free).

Culmann's planar wedge (e.g. Terzaghi, *Theoretical Soil Mechanics*, 1943): a face of slope i in a
material of cohesion c, friction angle phi and unit weight gamma stands up to

    H_c(i) = 4 c sin(i) cos(phi) / (gamma (1 - cos(i - phi))),

which for a vertical face (i = 90 deg) is ``(4 c / gamma) tan(45 deg + phi/2)``; at or below phi
any height stands. This is the failure criterion the simulator applies to intact faces
(:mod:`skillgrade.sim.intact_failure`) and the one the feasibility plan
(:mod:`skillgrade.planning`) applies to the desired profile, so both live here, away from either.
"""

from __future__ import annotations

import math

import numpy as np


def culmann_stable_height_m(
    slope_rad: np.ndarray, cohesion_pa: float, phi_rad: float, unit_weight_n_m3: float
) -> np.ndarray:
    """Culmann's critical height (m) of a planar slope at ``slope_rad`` (rad); inf at or below phi."""
    i = np.asarray(slope_rad, dtype=float)
    denom = unit_weight_n_m3 * (1.0 - np.cos(i - phi_rad))
    with np.errstate(divide="ignore", invalid="ignore"):
        h = 4.0 * cohesion_pa * np.sin(i) * math.cos(phi_rad) / denom
    return np.where(i > phi_rad + 1e-9, h, np.inf)


def steepest_stable_slope_rad(
    height_m: float, cohesion_pa: float, phi_rad: float, unit_weight_n_m3: float, floor_rad: float
) -> float:
    """The steepest slope (rad, in [``floor_rad``, pi/2]) whose Culmann height is at least ``height_m``.

    H_c falls monotonically with i above phi, so the answer is found by bisection; ``floor_rad``
    (the loose repose angle) is returned when no steeper slope holds a face that high.
    """
    def holds(i: float) -> bool:
        return bool(culmann_stable_height_m(np.array([i]), cohesion_pa, phi_rad, unit_weight_n_m3)[0] >= height_m)

    if cohesion_pa <= 0 or not holds(floor_rad):
        return floor_rad
    if holds(math.pi / 2):
        return math.pi / 2
    low, high = floor_rad, math.pi / 2
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if holds(mid) else (low, mid)
    return low
