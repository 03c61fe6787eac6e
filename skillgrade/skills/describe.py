"""A skill's human-readable description: what ``skillgrade skills`` prints."""

from __future__ import annotations

from pydantic import BaseModel

from skillgrade.skills.base import SkillDescription


def describe_skill(description: SkillDescription) -> str:
    """Name, summary, pre-conditions and every parameter with its default and meaning."""
    lines = [f"{description.name}: {description.summary}"]
    for condition in description.preconditions:
        lines.append(f"  pre-condition {condition.name}: {condition.doc}")
    role = description.recovery
    if role is not None:
        trigger = (role.find.__doc__ or role.find.__name__).strip().splitlines()[0]
        action = "a pass of its own" if role.moves_robot else "changes the working target, no motion"
        lines.append(f"  trigger: {trigger} ({action}; at most {role.attempts} per stretch)")
    lines.extend(_parameter_lines(description.params, indent="  "))
    return "\n".join(lines)


def _parameter_lines(model: type[BaseModel], indent: str, prefix: str = "") -> list[str]:
    lines = []
    for name, info in model.model_fields.items():
        annotation = info.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            lines.extend(_parameter_lines(annotation, indent, f"{prefix}{name}."))
            continue
        default = info.get_default(call_default_factory=True)
        if isinstance(default, tuple) and default and isinstance(default[0], BaseModel):
            default = [d.model_dump() for d in default]
        text = f"{indent}{prefix}{name} = {default!r}"
        if info.description:
            text += f"  # {info.description}"
        lines.append(text)
    return lines
