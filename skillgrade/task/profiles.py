"""Task-file blocks for the desired and the initial profile (paper Fig. 8(g), Assumption 1).

Each block is tagged by ``kind`` and turns itself into a :class:`~skillgrade.world_model.Profile`
sampled at the positions the task gives it (the sandbox's cell centres along the grading line).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from skillgrade.skills.base import StrictModel
from skillgrade.units import Length
from skillgrade.world_model import generators
from skillgrade.world_model.profile import Profile

Point = tuple[Length, Length]


class _Ranged(StrictModel):
    x_range: tuple[Length, Length] = Field(description="start and end of the profile along x (m)")

    @model_validator(mode="after")
    def _range_increases(self):
        if not self.x_range[0] < self.x_range[1]:
            raise ValueError("x_range must increase")
        return self

    def span_m(self) -> tuple[float, float]:
        return self.x_range


class SplineSpec(_Ranged):
    """Profiles 1-3: cubic spline through ``n_points`` seeded random equidistant points."""

    kind: Literal["spline"]
    base_height: Length = Field(gt=0, description="mean height of the control points (m)")
    amplitude: Length = Field(gt=0, description="control points lie within +- amplitude/2 (m)")
    n_points: int = Field(15, ge=3, description="number of control points (paper: 15)")
    seed: int = Field(0, ge=0, description="seed of the control points")

    def profile(self, x_m: np.ndarray) -> Profile:
        return generators.spline_profile(x_m, self.base_height, self.amplitude, self.n_points, self.seed)


class StepSpec(_Ranged):
    """Profile 4: one vertical step."""

    kind: Literal["step"]
    step_at: Length = Field(description="x of the step (m)")
    height_before: Length = Field(gt=0, description="height before the step (m)")
    height_after: Length = Field(gt=0, description="height after the step (m)")

    def profile(self, x_m: np.ndarray) -> Profile:
        return generators.step_profile(x_m, self.step_at, self.height_before, self.height_after)


class StaircaseSpec(_Ranged):
    """Profile 5: falling then rising vertical steps."""

    kind: Literal["staircase"]
    top_height: Length = Field(gt=0, description="height of the first tread (m)")
    step_height: Length = Field(gt=0, description="height of each riser (m)")
    steps_down: int = Field(ge=0)
    steps_up: int = Field(ge=0)

    def profile(self, x_m: np.ndarray) -> Profile:
        return generators.staircase_profile(
            x_m, self.top_height, self.step_height, self.steps_down, self.steps_up
        )


class FlatSpec(_Ranged):
    """A level profile."""

    kind: Literal["flat"]
    height: Length = Field(gt=0, description="height (m)")

    def profile(self, x_m: np.ndarray) -> Profile:
        return generators.flat_profile(x_m, self.height)


class PointsSpec(StrictModel):
    """Explicit control points ``[[x, z], ...]``, linear between them."""

    kind: Literal["points"]
    points: list[Point] = Field(min_length=2, description="[x, z] pairs (m)")

    @model_validator(mode="after")
    def _distinct_x(self):
        xs = [x for x, _ in self.points]
        if len(set(xs)) != len(xs):
            raise ValueError("points must have distinct x")
        return self

    def span_m(self) -> tuple[float, float]:
        xs = [x for x, _ in self.points]
        return min(xs), max(xs)

    def profile(self, x_m: np.ndarray) -> Profile:
        return generators.points_profile(x_m, self.points)


DesiredSpec = Annotated[
    SplineSpec | StepSpec | StaircaseSpec | FlatSpec | PointsSpec, Field(discriminator="kind")
]


class OffsetInitial(StrictModel):
    """The desired profile raised by ``pe``: the initial PE is exactly ``pe``."""

    kind: Literal["offset"]
    pe: Length = Field(gt=0, description="initial profile error (m); paper: about 5.5 cm")

    def profile(self, desired: Profile, seed: int) -> Profile:
        return generators.offset_initial(desired, self.pe)


class LevelInitial(StrictModel):
    """A level surface above the desired profile with initial PE ``pe``."""

    kind: Literal["level"]
    pe: Length = Field(gt=0, description="initial profile error (m); paper: about 5.5 cm")

    def profile(self, desired: Profile, seed: int) -> Profile:
        return generators.level_initial(desired, self.pe)


class MoundInitial(StrictModel):
    """The desired profile plus a seeded smooth mound, scaled to initial PE ``pe``."""

    kind: Literal["mound"]
    pe: Length = Field(gt=0, description="initial profile error (m); paper: about 5.5 cm")
    bumps: int = Field(4, ge=1, description="number of Gaussian bumps")
    min_cover: Length = Field(0.005, ge=0, description="material above desired everywhere (m)")
    seed: int | None = Field(None, ge=0, description="seed of the mound; default: the task seed")

    def profile(self, desired: Profile, seed: int) -> Profile:
        own = seed if self.seed is None else self.seed
        return generators.mound_initial(desired, self.pe, own, self.bumps, self.min_cover)


class RakedInitial(StrictModel):
    """The desired profile under a thin cover, raked across the grading line: the surface a
    finishing pass meets after the bulk has been graded off, or sand raked loose before a run."""

    kind: Literal["raked"]
    cover: Length = Field(gt=0, description="material above the desired profile between the grooves (m)")
    groove_depth: Length = Field(gt=0, description="depth of a groove below the cover (m)")
    groove_width: Length = Field(0.01, gt=0, description="width of a groove at the surface (m)")
    groove_spacing: Length = Field(0.025, gt=0, description="distance between groove centres, the tine pitch (m)")

    @model_validator(mode="after")
    def _grooves_fit(self):
        if self.groove_width > self.groove_spacing:
            raise ValueError("groove_width must not exceed groove_spacing")
        return self

    def profile(self, desired: Profile, seed: int) -> Profile:
        return generators.raked_initial(
            desired, self.cover, self.groove_depth, self.groove_width, self.groove_spacing
        )


class PointsInitial(StrictModel):
    """Explicit initial control points ``[[x, z], ...]`` (may violate Assumption 1)."""

    kind: Literal["points"]
    points: list[Point] = Field(min_length=2, description="[x, z] pairs (m)")

    def profile(self, desired: Profile, seed: int) -> Profile:
        return generators.points_profile(desired.x_m, self.points)


InitialSpec = Annotated[
    OffsetInitial | LevelInitial | MoundInitial | RakedInitial | PointsInitial, Field(discriminator="kind")
]
