"""Material envelope: the lowest profile at or above the desired one whose faces the material holds.

Dry material (DESIGN §6): no slope steeper than the loose repose angle phi_r stands, so the
holdable profile is z_hold(x) = max over x' of [z_des(x') - tan(phi_r) |x - x'|], computed with one
forward and one backward pass over the samples.

Cohesive material: the same failure criterion as the simulator's intact faces
(:mod:`skillgrade.sim.intact_failure`, Culmann's planar wedge, Terzaghi 1943,
:mod:`skillgrade.world_model.slope_stability`). A *face* is a maximal run of sample intervals
steeper than phi_r falling the same way; its height H is the drop from its top to its toe. The face
holds when H <= H_c(i) at its mean slope i, and then stays as desired. Otherwise it is laid back to
the steepest slope whose Culmann height is at least H (phi_r for dry material) and the passes
propagate that limit. The face height after laying back is taken as the desired one (exact over a
level toe, a close bound otherwise); the mean slope is the optimistic choice, so that the envelope
errs low. Its PE is the best of a surface at or above the desired profile, not a bound on every run
(a failed face spreads below the desired line too): the bound is the stable projection,
:mod:`~skillgrade.planning.stable_projection`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skillgrade.world_model.slope_stability import culmann_stable_height_m, steepest_stable_slope_rad

#: Slack on the slope test (dimensionless): a face exactly at repose holds.
SLOPE_TOL = 1e-9


@dataclass(frozen=True)
class MaterialLimits:
    """The declared material's parameters the envelope needs (SI)."""

    repose_angle_rad: float
    cohesion_pa: float = 0.0
    friction_angle_rad: float = 0.0
    unit_weight_n_m3: float = 1.0


@dataclass(frozen=True)
class MaterialStretch:
    """A face of the desired profile steeper than the material holds."""

    x_start_m: float
    x_end_m: float
    height_m: float
    slope_rad: float  # the face's steepest slope between samples
    limit_rad: float  # the steepest slope a face this high holds

    def to_dict(self) -> dict[str, float]:
        return {
            "x_start_m": self.x_start_m, "x_end_m": self.x_end_m, "height_m": self.height_m,
            "slope_deg": math.degrees(self.slope_rad), "limit_deg": math.degrees(self.limit_rad),
        }


def _faces(x: np.ndarray, z: np.ndarray, tan_repose: float) -> list[tuple[int, int]]:
    """(first, last) interval index of each maximal same-sign run steeper than ``tan_repose``."""
    slope = np.diff(z) / np.diff(x)
    sign = np.where(slope > tan_repose + SLOPE_TOL, 1, np.where(slope < -tan_repose - SLOPE_TOL, -1, 0))
    faces, k = [], 0
    while k < sign.size:
        if sign[k] == 0:
            k += 1
            continue
        j = k
        while j + 1 < sign.size and sign[j + 1] == sign[k]:
            j += 1
        faces.append((k, j))
        k = j + 1
    return faces


def limited_slope_envelope(x: np.ndarray, z: np.ndarray, tan_limit: np.ndarray) -> np.ndarray:
    """Lowest profile >= ``z`` whose interval k is no steeper than ``tan_limit[k]`` (inf: free):
    one forward and one backward pass (DESIGN §6)."""
    out = np.array(z, dtype=float)
    dx = np.diff(x)
    for k in range(out.size - 1):
        out[k + 1] = max(out[k + 1], out[k] - tan_limit[k] * dx[k])
    for k in range(out.size - 2, -1, -1):
        out[k] = max(out[k], out[k + 1] - tan_limit[k] * dx[k])
    return out


def material_envelope(
    x_m: np.ndarray, z_des_m: np.ndarray, material: MaterialLimits
) -> tuple[np.ndarray, list[MaterialStretch]]:
    """The material envelope (m) on the samples ``x_m`` and the faces it lays back."""
    x, z = np.asarray(x_m, dtype=float), np.asarray(z_des_m, dtype=float)
    tan_repose = math.tan(material.repose_angle_rad)
    tan_limit = np.full(max(x.size - 1, 0), tan_repose)
    stretches = []
    for first, last in _faces(x, z, tan_repose):
        height = abs(z[last + 1] - z[first])
        run = x[last + 1] - x[first]
        mean = math.atan2(height, run)
        steepest = float(np.max(np.abs(np.arctan(np.diff(z[first:last + 2]) / np.diff(x[first:last + 2])))))
        c = material.cohesion_pa
        h_c = float(culmann_stable_height_m(np.array([mean]), c, material.friction_angle_rad,
                                            material.unit_weight_n_m3)[0]) if c > 0 else 0.0
        if height <= h_c:
            tan_limit[first:last + 1] = np.inf
            continue
        limit = steepest_stable_slope_rad(height, c, material.friction_angle_rad, material.unit_weight_n_m3,
                                          material.repose_angle_rad)
        tan_limit[first:last + 1] = math.tan(limit)
        stretches.append(MaterialStretch(float(x[first]), float(x[last + 1]), float(height), steepest, limit))
    return limited_slope_envelope(x, z, tan_limit), stretches
