"""Parameters of the smoothing skill: a shallow, slow pass with the plate nearly flat.

The paper's angle rule already smooths where little material is left ("a smaller angle (parallel
to the surface) is used to smooth out the material surface", Sec. IV-A.2); this skill makes that
a pass of its own: the plate at ``angle`` (never below theta_min, so the desired profile is not
cut), at Table I's finishing speed, its edge at most ``max_depth`` below the measured surface.
"""

from __future__ import annotations

import math

from pydantic import Field

from skillgrade.skills.side_cast import SideCastParams
from skillgrade.units import Angle, Force, Length, Speed


class SmoothingParams(SideCastParams):
    """The smoothing skill's parameter block; the plate square to the travel direction
    unless ``yaw`` says otherwise (:class:`SideCastParams`)."""

    angle: Angle = Field(math.radians(5), gt=0, lt=math.pi / 4, description="plate angle (rad), bounded below by theta_min")
    speed: Speed = Field(0.005, gt=0, description="progress speed (m/s); Table I's finishing speed")
    max_depth: Length = Field(0.002, gt=0, description="deepest cut below the measured surface (m)")
    pe_band: Length = Field(0.010, gt=0, description="runs only once PE is at most this (m)")
    force_limit: Force = Field(30.0, gt=0, description="F_lim of the insertion rule (N)")
