"""The desired or measured height at the tool, read once or more per rule per control cycle.

:meth:`Profile.height_at <skillgrade.world_model.profile.Profile.height_at>` is ``np.interp`` behind
a scalar check: 3-7 us a call, and a control cycle makes five to seven of them (issue 12).
:func:`height_at` is the same interpolation compiled (:func:`skillgrade.robot.interpolation.interp`:
numpy's formula and special cases, bit for bit), at a fraction of a microsecond.
"""

from __future__ import annotations

from skillgrade.robot.interpolation import interp
from skillgrade.world_model.profile import Profile


def height_at(profile: Profile, x_m: float) -> float:
    """``profile.height_at(x_m)`` (m) for one position ``x_m`` (m), bit for bit."""
    return interp(x_m, profile.x_m, profile.z_m)
