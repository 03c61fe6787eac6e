"""The skill entries of a task file: one key, the skill's name, holding its parameter block; the
union of them a registry allows (``skills`` and ``recovery.skills``); and the ``recovery`` block
(issue 16)."""

from __future__ import annotations

from typing import Annotated, Any, Union

from pydantic import Discriminator, Field, Tag, create_model

from skillgrade.skills.base import StrictModel


class RecoverySpec(StrictModel):
    """Whether the tree acts on what its monitors and the feasibility plan say (issue 16), and with
    which recovery skills (:class:`~skillgrade.skills.base.RecoveryRole`).

    On by default: a new task recovers. The paper's tasks turn it off, since they reproduce the
    paper, whose loop only repeats its skill (Sec. IV-B)."""

    enabled: bool = Field(True, description="offer the recovery skills before stopping for no progress")
    skills: list[Any] = Field(default_factory=list, description="the recovery skills, most urgent first")

    def entries(self) -> list[SkillEntry]:
        """The recovery skills the tree offers: none when recovery is off."""
        return list(self.skills) if self.enabled else []


class SkillEntry(StrictModel):
    """One entry of ``skills``: a single key, the skill's name, holding its parameter block."""

    @property
    def name(self) -> str:
        return next(iter(type(self).model_fields))

    @property
    def params(self) -> StrictModel:
        return getattr(self, self.name)


def skill_name(value: Any) -> str | None:
    if isinstance(value, dict) and len(value) == 1:
        return next(iter(value))
    if isinstance(value, SkillEntry):
        return value.name
    return None


def entry_union(descriptions: list, error: str) -> Any:
    """The discriminated union of one-key entries, one per skill in ``descriptions``."""
    entries = [
        Annotated[
            create_model(
                f"{d.name.title().replace('_', '')}Entry",
                __base__=SkillEntry,
                __doc__=d.summary,
                **{d.name: (d.params, Field(default_factory=d.params))},
            ),
            Tag(d.name),
        ]
        for d in descriptions
    ]
    union = Union[tuple(entries)]  # noqa: UP007 - built at run time from the registry
    return Annotated[union, Discriminator(skill_name, custom_error_type="unknown_skill", custom_error_message=error)]
