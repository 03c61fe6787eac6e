"""The world-model blackboard: every shared key, its type and its meaning, in one place.

The paper's world model stores "the current and desired profiles" (Sec. III); the tree's
behaviours communicate only through it and through the robot interface. Keys are absolute and
namespaced (``/world_model/...`` for beliefs about the material, ``/task/...`` for the loop's own
state). A behaviour declares the keys it reads and writes by building a :class:`BoardAccess` in
its constructor, so ownership is visible in ``py_trees`` blackboard introspection and an undeclared
access fails loudly.

py_trees keeps one process-global blackboard: tests must call :func:`reset` between trees.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import py_trees

from skillgrade.planning.plan import FeasibilityPlan
from skillgrade.world_model.events import ForceLog
from skillgrade.world_model.heightmap import HeightMap
from skillgrade.world_model.profile import Profile

T = TypeVar("T")


@dataclass(frozen=True)
class Key(Generic[T]):
    """A typed blackboard key.

    Attributes:
        path: absolute blackboard name, e.g. ``/world_model/desired_profile``.
        type: the type every stored value must have.
        doc: what the value means, with its unit.
    """

    path: str
    type: type
    doc: str


@dataclass
class IterationRecord:
    """What one grading iteration achieved, as assessed after it (paper Sec. IV-B).

    Attributes:
        iteration: 1-based iteration number.
        skill: name of the skill that ran.
        reason: why that skill was selected.
        pe_m: profile error after the iteration (m).
        ra_m: roughness after the iteration (m).
        duration_s: robot time spent in the iteration (s).
        force_violation_pct: share of in-contact force samples above the limit (%).
        max_force_n: largest estimated force magnitude during the iteration (N).
        max_undercut_m: deepest point below the desired profile (m).
        force_limit_n: the limit the violations are counted against (N), if the skill has one.
        pe_working_m: profile error after the iteration against the working target (m): equal to
            ``pe_m`` unless a recovery retargeted a stretch.
        contact_samples: force samples in contact during the iteration.
        violating_samples: of those, the samples above the force limit.
        violating_angle_falling: violating samples taken while the plate angle was falling.
        contact_angle_falling: in-contact samples taken while the plate angle was falling.
        events: emergence events detected in this iteration (plain dicts).
    """

    iteration: int
    skill: str
    reason: str
    pe_m: float
    ra_m: float
    duration_s: float
    force_violation_pct: float
    max_force_n: float
    max_undercut_m: float
    force_limit_n: float | None = None
    pe_working_m: float | None = None
    contact_samples: int = 0
    violating_samples: int = 0
    violating_angle_falling: int = 0
    contact_angle_falling: int = 0
    events: list[dict[str, Any]] = field(default_factory=list)


@dataclass(frozen=True)
class RecoveryRecord:
    """One recovery the tree started (issue 16): which, in which iteration, where and why.

    Attributes:
        skill: the recovery skill's name.
        iteration: the iteration it was started in (1-based; a recovery that only changes the
            working target starts in the iteration whose skill then works to it).
        x_range_m: the stretch it acts on (m).
        reason: what triggered it, in words (the monitors' events or the plan).
    """

    skill: str
    iteration: int
    x_range_m: tuple[float, float]
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {"skill": self.skill, "iteration": self.iteration, "x_range_m": list(self.x_range_m),
                "reason": self.reason}


@dataclass
class TaskState:
    """The observe-assess-iterate loop's own state.

    Attributes:
        iteration: iterations completed so far.
        done: the assessment decided to stop.
        stop_reason: ``objective``, ``no_progress``, ``max_iterations``, ``interrupted`` or
            ``error`` once done, else None.
        message: why the loop stopped, in words.
        pe_history_m: PE after each observation, the initial one first (m).
        ra_history_m: Ra after each observation, the initial one first (m).
        exhausted: skills whose last iteration made no progress; they are not selected again
            (until a recovery changes the situation).
        recoveries: every recovery started, in order (:class:`RecoveryRecord`).

    The PE history is against the working target (:data:`TARGET_PROFILE`), which drives progress
    and the objective; it equals the desired profile's unless a recovery retargeted a stretch.
    """

    iteration: int = 0
    done: bool = False
    stop_reason: str | None = None
    message: str | None = None
    pe_history_m: list[float] = field(default_factory=list)
    ra_history_m: list[float] = field(default_factory=list)
    exhausted: list[str] = field(default_factory=list)
    recoveries: list[RecoveryRecord] = field(default_factory=list)

    def tried(self, skill: str, x_range_m: tuple[float, float]) -> int:
        """How often ``skill`` has been started on a stretch overlapping ``x_range_m`` (m)."""
        a, b = x_range_m
        return sum(1 for r in self.recoveries if r.skill == skill and r.x_range_m[0] <= b and a <= r.x_range_m[1])

    def stop(self, reason: str, message: str) -> None:
        self.done, self.stop_reason, self.message = True, reason, message


@dataclass
class SkillSelection:
    """The skill chosen for the current iteration and why.

    Attributes:
        skill: registered skill name.
        reason: why the selection chose it.
        start_s, end_s: robot-time span of its execution (s); ``end_s`` is None while it runs.
        force_limit_n: the force limit its violations are counted against (N), if it has one.
    """

    skill: str
    reason: str
    start_s: float
    end_s: float | None = None
    force_limit_n: float | None = None


DESIRED_PROFILE: Key[Profile] = Key(
    "/world_model/desired_profile", Profile, "the profile to obtain along the grading line (m)"
)
TARGET_PROFILE: Key[Profile] = Key(
    "/world_model/target_profile",
    Profile,
    "the working target the skills grade to (m): the desired profile, except on the stretches a "
    "recovery retargeted to what the material holds (issue 16); PE is reported against both",
)
PLAN: Key[FeasibilityPlan] = Key(
    "/world_model/plan", FeasibilityPlan, "the task's feasibility plan (skillgrade.planning), made before any motion"
)
RECOVERY: Key[tuple] = Key(
    "/task/recovery", tuple, "the stretches the current recovery acts on: a RecoveryRecord each"
)
MEASURED_HEIGHT_MAP: Key[HeightMap] = Key(
    "/world_model/measured_height_map", HeightMap, "the surface seen at the last observation (m)"
)
MEASURED_PROFILE: Key[Profile] = Key(
    "/world_model/measured_profile",
    Profile,
    "the grading line's profile at the last observation, averaged over the tool width (m)",
)
MEASURED_LINE: Key[Profile] = Key(
    "/world_model/measured_line",
    Profile,
    "the grading line's profile at the last observation over the whole length the height map "
    "covers (a pass's run-in and run-out included), averaged over the tool width (m); the rules "
    "read it, the metrics read the measured profile",
)
PREVIOUS_PROFILE: Key[Profile] = Key(
    "/world_model/previous_profile", Profile, "the measured profile one observation earlier (m)"
)
HISTORY: Key[list] = Key(
    "/world_model/history", list, "IterationRecord of every completed iteration, in order"
)
FORCE_LOG: Key[ForceLog] = Key(
    "/world_model/force_log", ForceLog, "tool path and estimated force of the current pass (m, rad, N)"
)
EVENTS: Key[list] = Key("/world_model/events", list, "EmergenceEvent of every detection, in order")
TASK_STATE: Key[TaskState] = Key("/task/state", TaskState, "the loop's iteration count and stop decision")
SELECTION: Key[SkillSelection] = Key("/task/selection", SkillSelection, "the skill of the current iteration")

ALL_KEYS: tuple[Key, ...] = (
    DESIRED_PROFILE,
    TARGET_PROFILE,
    PLAN,
    RECOVERY,
    MEASURED_HEIGHT_MAP,
    MEASURED_PROFILE,
    MEASURED_LINE,
    PREVIOUS_PROFILE,
    HISTORY,
    FORCE_LOG,
    EVENTS,
    TASK_STATE,
    SELECTION,
)


class BoardAccess:
    """One behaviour's declared, typed view of the blackboard.

    Build it in the behaviour's constructor with the keys the behaviour reads and writes; ``get``
    and ``set`` then take :class:`Key` objects, check the value's type on write, and py_trees
    refuses any key that was not declared.

    The control cycle reads and writes about twenty keys per tick, and a py_trees client costs
    2-3 us per access (issue 12): while no activity stream records the accesses, a declared key
    goes straight to py_trees' storage under the name the client registered it as; anything else
    (an undeclared key, a missing value, an activity stream) takes the client's own path, with its
    checks, errors and records.
    """

    def __init__(self, owner: str, read: tuple[Key, ...] = (), write: tuple[Key, ...] = ()) -> None:
        self._client = py_trees.blackboard.Client(name=owner)
        for key in read:
            self._client.register_key(key.path, access=py_trees.common.Access.READ)
        for key in write:
            self._client.register_key(key.path, access=py_trees.common.Access.WRITE)
        remappings = self._client.remappings
        self._readable = {key.path: remappings[key.path] for key in (*read, *write)}
        self._writable = {key.path: remappings[key.path] for key in write}

    def get(self, key: Key[T]) -> T:
        """The stored value; raises KeyError if it was never set."""
        name = self._readable.get(key.path)
        if name is not None and _Blackboard.activity_stream is None:
            value = _Blackboard.storage.get(name, _MISSING)
            if value is not _MISSING:
                return value
        return self._client.get(key.path)

    def get_or(self, key: Key[T], default: T) -> T:
        """The stored value, or ``default`` if it was never set."""
        name = self._readable.get(key.path)
        if name is not None and _Blackboard.activity_stream is None:
            value = _Blackboard.storage.get(name, _MISSING)
            return default if value is _MISSING else value
        return self._client.get(key.path) if self._client.exists(key.path) else default

    def exists(self, key: Key) -> bool:
        name = self._readable.get(key.path)
        if name is not None and _Blackboard.activity_stream is None:
            return name in _Blackboard.storage
        return self._client.exists(key.path)

    def set(self, key: Key[T], value: T) -> None:
        """Store ``value``; raises TypeError if it is not a ``key.type``."""
        if not isinstance(value, key.type):
            raise TypeError(f"{key.path} takes {key.type.__name__}, got {type(value).__name__}")
        name = self._writable.get(key.path)
        if name is not None and _Blackboard.activity_stream is None:
            _Blackboard.storage[name] = value
        else:
            self._client.set(key.path, value)


_Blackboard = py_trees.blackboard.Blackboard

#: Marks a key absent from the storage (None is a value a key may hold).
_MISSING = object()


def reset() -> None:
    """Forget every key and client: call between trees (tests, repeated runs in one process)."""
    py_trees.blackboard.Blackboard.clear()
