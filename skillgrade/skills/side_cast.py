"""Side-casting (issue 15): the plate's yaw about the vertical, held through a pass, so that the
material it cuts rolls along it and off its trailing end into a windrow beside the track, as a
motor grader angles its blade.

:class:`SideCastParams` is the shared part of every plate skill's parameter block: the yaw's
magnitude and the side the material goes to. Its :attr:`~SideCastParams.signed_yaw_rad` is the
plate's yaw in the pose convention of :mod:`skillgrade.world_model.tool` (``ToolPose.psi_rad``):
positive turns the plate's normal from +x towards +y, so that its +y end trails and the material
goes to +y, the left of the +x travel; negative casts to the right. :func:`pass_yaw_rad` is the
``tool_yaw_rad`` of the descriptions of skills whose blocks have these fields.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field

from skillgrade.skills.base import StrictModel
from skillgrade.units import Angle

#: The largest yaw a task may ask for (rad). At a yaw psi the plate sweeps only width * cos(psi)
#: across the track; beyond 60 deg that is less than half its width, and the plate pushes the
#: material along the track rather than letting it roll off its end (a motor grader casts at
#: about 30-45 deg).
MAX_YAW_RAD = math.radians(60)

CastSide = Literal["left", "right"]


class SideCastParams(StrictModel):
    """The plate's yaw through a pass and the side it casts the material to."""

    yaw: Angle = Field(
        0.0,
        ge=0,
        le=MAX_YAW_RAD,
        description="plate yaw about the vertical (rad) held through the pass, casting the cut material "
        "aside; 0 = square to the travel direction (the paper); at most 60 deg, beyond which the plate "
        "sweeps under half its width across the track and pushes the material along it",
    )
    cast_side: CastSide = Field(
        "left",
        description="where the cut material goes, seen along the travel direction +x: 'left' (+y, "
        "positive yaw) or 'right' (-y, negative yaw); no effect at yaw 0",
    )

    @property
    def signed_yaw_rad(self) -> float:
        """The plate's yaw ``ToolPose.psi_rad`` (rad): ``+yaw`` casting left, ``-yaw`` right."""
        return self.yaw if self.cast_side == "left" else -self.yaw

    def side_cast_fields(self) -> dict[str, object]:
        """``yaw`` and ``cast_side`` as keyword arguments, to hand them on to another block (a
        finishing skill's pass is a grading pass with its own rules)."""
        return {name: getattr(self, name) for name in SideCastParams.model_fields}


def pass_yaw_rad(params: SideCastParams) -> float:
    """The yaw (rad) a skill with this block holds through its passes (``SkillDescription.tool_yaw_rad``)."""
    return params.signed_yaw_rad
