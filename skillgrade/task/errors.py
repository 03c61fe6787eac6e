"""Task-file errors that name the file, the line, the dotted field path and the reason.

pydantic reports a location such as ``('skills', 0, 'grading', 'grading', 'speed', 'table', 2)``:
it contains the tags of tagged unions (the skill name twice, a profile's ``kind``), which are not
keys of the file. :func:`issues_from_validation` walks the location against the file's data to
drop them, giving ``skills[0].grading.speed.table[2]``, looks the line up in the
:class:`~skillgrade.task.source.SourceMap`, and, for an unknown key or tag, suggests the closest
allowed one by walking the models.
"""

from __future__ import annotations

import difflib
import types
import typing
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, Discriminator, ValidationError

from skillgrade.task.source import Path, SourceMap


class FieldValueError(ValueError):
    """A check of the whole task that faults one field: ``path`` (a tuple of keys and indices from
    the task's root, e.g. ``("sandbox", "fill", "width")``) names it, so the issue carries that
    field's dotted path and line rather than the file's."""

    def __init__(self, path: Path, message: str) -> None:
        super().__init__(message)
        self.path = tuple(path)


@dataclass(frozen=True)
class TaskIssue:
    """One problem of a task file (1-based line)."""

    file: str
    line: int
    path: str
    message: str
    column: int | None = None

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" + (f":{self.column}" if self.column else "")
        return f"{where}: {self.path or '<file>'}: {self.message}"


class TaskFileError(Exception):
    """A task file that cannot be run; ``issues`` lists every problem found."""

    def __init__(self, issues: list[TaskIssue]) -> None:
        super().__init__("\n".join(str(issue) for issue in issues))
        self.issues = issues


def dotted(path: Path) -> str:
    """``('skills', 0, 'grading')`` -> ``skills[0].grading``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def issues_from_validation(
    error: ValidationError, data: Any, source: SourceMap, file: str, model: type[BaseModel]
) -> list[TaskIssue]:
    """One :class:`TaskIssue` per pydantic error, in file order."""
    issues = []
    for item in error.errors(include_url=False):
        loc = tuple(item["loc"])
        path = data_path(loc, data)
        cause = item.get("ctx", {}).get("error")
        if isinstance(cause, FieldValueError):  # the field it names, whether the file gives it or not
            loc, path = loc + cause.path, path + cause.path
        message = _message(item, loc, path, data, model)
        line = source.key_line(path) if item["type"] == "extra_forbidden" else None
        issues.append(TaskIssue(file, line or source.line_of(path), dotted(path), message))
    return sorted(issues, key=lambda issue: issue.line)


def data_path(loc: tuple, data: Any) -> Path:
    """The part of a pydantic location that names keys and indices of ``data``."""
    path: list[str | int] = []
    node = data
    for position, part in enumerate(loc):
        last = position == len(loc) - 1
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and part < len(node):
            node = node[part]
        elif not last:
            continue  # a union tag, not a key of the file
        else:
            node = None
        path.append(part)
    return tuple(path)


def _message(item: dict, loc: tuple, path: Path, data: Any, model: type[BaseModel]) -> str:
    kind = item["type"]
    if kind == "extra_forbidden":
        key = str(loc[-1])
        return "unknown key" + _suggestion(key, allowed_keys(model, loc[:-1]))
    if kind == "union_tag_invalid":
        ctx = item.get("ctx", {})
        expected = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        return f"unknown {ctx.get('discriminator', 'tag').strip(chr(39))} {ctx.get('tag')!r}" + \
            _suggestion(str(ctx.get("tag")), expected)
    if kind == "unknown_skill":
        entry = _at(data, path)
        names = allowed_keys(model, tuple(path[:-1]) + (0,))
        if isinstance(entry, dict) and len(entry) == 1:
            name = next(iter(entry))
            return f"unknown skill {name!r}" + _suggestion(str(name), names)
        return f"expected a mapping with one skill name as its only key (skills: {', '.join(names)})"
    message = item["msg"]
    return message[len("Value error, "):] if message.startswith("Value error, ") else message


def _suggestion(word: str, allowed: list[str]) -> str:
    close = difflib.get_close_matches(word, allowed, n=1, cutoff=0.6)
    if close:
        return f"; did you mean {close[0]!r}?"
    return f"; allowed: {', '.join(allowed)}" if allowed else ""


def _at(data: Any, path: Path) -> Any:
    for part in path:
        data = data[part]
    return data


def allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the model reached from ``model`` along the pydantic location ``loc``.

    At a tagged union (a profile's ``kind``, a skill entry), the location's next part is the tag;
    where ``loc`` ends on one, the allowed keys are the members' fields (for skills, their names).
    """
    node = _Node(model, tagged=False)
    for part in loc:
        node = _child(node, part)
        if node is None:
            return []
    return [name for m in _members(node.annotation) if _is_model(m) for name in m.model_fields]


@dataclass(frozen=True)
class _Node:
    annotation: Any
    tagged: bool


def _child(node: _Node, part: str | int) -> _Node | None:
    members = _members(node.annotation)
    if node.tagged and isinstance(part, str):
        for member in members:
            if _is_model(member) and _tag_of(member) == part:
                return _Node(member, tagged=False)
        return None
    if isinstance(part, str):
        for member in members:
            if _is_model(member) and part in member.model_fields:
                info = member.model_fields[part]
                tagged = info.discriminator is not None or _has_discriminator(info.annotation)
                return _Node(info.annotation, tagged)
        return None
    for member in members:
        args, origin = typing.get_args(member), typing.get_origin(member)
        if origin in (list, tuple) and args:
            item = args[0] if origin is list or args[-1] is Ellipsis else args[min(part, len(args) - 1)]
            return _Node(item, _has_discriminator(item))
    return None


def _tag_of(model: type[BaseModel]) -> str | None:
    """The tag that selects ``model`` in its union: its ``kind`` literal, or its only field's name."""
    if "kind" in model.model_fields:
        values = typing.get_args(model.model_fields["kind"].annotation)
        return values[0] if len(values) == 1 else None
    fields = list(model.model_fields)
    return fields[0] if len(fields) == 1 else None


def _has_discriminator(annotation: Any) -> bool:
    while typing.get_origin(annotation) is typing.Annotated:
        annotation, *metadata = typing.get_args(annotation)
        for meta in metadata:
            if isinstance(meta, Discriminator) or getattr(meta, "discriminator", None) is not None:
                return True
    return False


def _members(annotation: Any) -> list[Any]:
    """The alternatives of an annotation, with Annotated, Optional and unions unwrapped."""
    while typing.get_origin(annotation) is typing.Annotated:
        annotation = typing.get_args(annotation)[0]
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        result = []
        for arg in typing.get_args(annotation):
            if arg is not type(None):
                result.extend(_members(arg))
        return result
    return [annotation]


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)
