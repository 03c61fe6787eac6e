"""Tool envelope: the lowest surface the plate can leave without cutting below the desired profile.

Construction (the paper's theta_min, Fig. 4a, :func:`skillgrade.robot.angle_bounds.theta_min`):
in a pass along +x the plate's underside is a straight segment of length L rising forward from its
lower edge p_control at the grading angle theta, which the rules cap at theta_max (``max_angle``,
60 deg by default; a fixed-mode skill's ``fixed_angle``). The edge traces the surface left behind.
An edge at height z over x cuts nothing ahead when every desired point over the footprint,
0 <= x' - x <= L cos(theta) cos(psi), lies below the plate line, z_des(x') <= z + (x' - x)
tan(theta) / cos(psi) (psi: the plate's yaw, which stretches the profile along the plate). A
steeper plate clears more over a shorter footprint, so theta_max is the best angle, and

    z_tool(x) = max(z_des(x), max over 0 <= x' - x <= L cos(theta_max) cos(psi) of
                [z_des(x') - (x' - x) tan(theta_max) / cos(psi)]).

This fills valleys narrower than the plate's footprint and the foot of flanks steeper than
theta_max; theta_min does not enter (a flatter plate never reaches lower). The test is on the
samples (no interpolation between them); the arm's own theta_max (its links) is ignored, which
can only lower the envelope. A run can still undercut here, so the envelope bounds only runs that
stay at or above the desired profile and is left out of the PE floor (:mod:`~skillgrade.planning.plan`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Gap (m) above the desired profile below which the envelope counts as on target.
GAP_TOL_M = 1e-5


@dataclass(frozen=True)
class ToolLimits:
    """The plate and the angle rules the envelope needs (SI)."""

    length_m: float
    theta_max_rad: float = math.radians(60)
    yaw_rad: float = 0.0


@dataclass(frozen=True)
class ToolStretch:
    """A stretch the plate cannot reach down to the desired profile."""

    x_start_m: float
    x_end_m: float
    max_gap_m: float
    slope_rad: float  # the steepest rising desired slope over the stretch and the footprint ahead
    limit_rad: float  # theta_max

    def to_dict(self) -> dict[str, float]:
        return {
            "x_start_m": self.x_start_m, "x_end_m": self.x_end_m, "max_gap_mm": self.max_gap_m * 1e3,
            "slope_deg": math.degrees(self.slope_rad), "limit_deg": math.degrees(self.limit_rad),
        }


def tool_envelope(
    x_m: np.ndarray, z_des_m: np.ndarray, tool: ToolLimits
) -> tuple[np.ndarray, list[ToolStretch]]:
    """The tool envelope (m) on the samples ``x_m`` and the stretches where it stands above."""
    x, z = np.asarray(x_m, dtype=float), np.asarray(z_des_m, dtype=float)
    cos_psi = math.cos(tool.yaw_rad)
    reach = tool.length_m * math.cos(tool.theta_max_rad) * cos_psi
    rise = math.tan(tool.theta_max_rad) / cos_psi
    out = z.copy()
    ends = np.searchsorted(x, x + reach + 1e-12, side="right")
    for k in range(x.size):
        ahead = slice(k, ends[k])
        out[k] = max(out[k], float(np.max(z[ahead] - (x[ahead] - x[k]) * rise)))
    gap = out - z
    slope = np.arctan(np.diff(z) / np.diff(x)) if x.size > 1 else np.zeros(0)
    stretches = []
    above = gap > GAP_TOL_M
    k = 0
    while k < x.size:
        if not above[k]:
            k += 1
            continue
        j = k
        while j + 1 < x.size and above[j + 1]:
            j += 1
        last = min(int(ends[j]), x.size - 1)
        steep = float(np.max(slope[k:last])) if last > k else 0.0
        stretches.append(ToolStretch(float(x[k]), float(x[j]), float(np.max(gap[k:j + 1])), steep,
                                     tool.theta_max_rad))
        k = j + 1
    return out, stretches
