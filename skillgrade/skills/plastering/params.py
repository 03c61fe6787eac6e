"""Parameters of the plastering skill: how much material a pass carries and how it is spread.

A plasterer loads the trowel, lays the material where the wall lies low and draws the trowel over
it at a flat angle, striking it off at the finished surface. Here the tool's dispenser is filled
with ``load`` before each pass, releases in proportion to the deficit ahead of the plate, and the
plate, at the spreading ``angle`` and ``speed``, strikes the heap off at the desired profile.
"""

from __future__ import annotations

import math

from pydantic import Field

from skillgrade.skills.side_cast import SideCastParams
from skillgrade.units import Angle, Force, Fraction, Length, Speed, Volume


class PlasteringParams(SideCastParams):
    """The plastering skill's parameter block; the plate square to the travel direction
    unless ``yaw`` says otherwise (:class:`SideCastParams`)."""

    load: Volume = Field(0.001, gt=0, description="material loaded onto the tool before each pass (m^3)")
    angle: Angle = Field(math.radians(20), gt=0, lt=math.pi / 2, description="spreading angle of the plate (rad)")
    speed: Speed = Field(0.01, gt=0, description="progress speed while spreading (m/s)")
    overfill: Fraction = Field(
        0.25, ge=0, le=2,
        description="extra released beyond the deficit's volume, for what the heap sheds beside the plate (-)",
    )
    deficit_tolerance: Length = Field(
        0.003, gt=0, description="runs while some of the profile lies more than this below the desired (m)"
    )
    force_limit: Force = Field(30.0, gt=0, description="F_lim of the insertion rule (N)")
