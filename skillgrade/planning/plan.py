"""The feasibility plan of a task (issue 16): envelopes, stretches, budget and the PE floor.

The combined envelope is the higher of the material envelope
(:mod:`~skillgrade.planning.material_envelope`) and the tool envelope
(:mod:`~skillgrade.planning.tool_envelope`): no surface below it both stands and can be left by the
plate, so its PE against the desired profile (eq. 1, :func:`skillgrade.world_model.metrics.profile_error`)
is the best any surface at or above the desired profile can do. It is 0 where the material holds
the target and the plate fits it. It is not a bound on every run: a face that fails spreads to
both sides of the desired line, and a surface partly below the target can read a lower PE than
any surface above it (``tasks/examples/step_short_dry.yaml``, a 3 cm step in dry S1: floor
7.14 mm, the run ends at 5.12 mm). A bound over every surface the material holds would be the least-squares
projection of the target onto the slope limits.

The inputs are the task's declarations only: ``task.material.material()`` is the declared material
(a preset of :data:`skillgrade.sim.materials.PRESETS` with the task's overrides: a parameter table,
the task's declaration, not the simulator's state), the tool's geometry, the skills' angle caps and
yaws, and the box with the declared initial surface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skillgrade.planning.budget import Budget, material_budget
from skillgrade.planning.material_envelope import MaterialLimits, MaterialStretch, material_envelope
from skillgrade.planning.tool_envelope import ToolLimits, ToolStretch, tool_envelope
from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile

#: The rules' cap on the grading angle when no skill states one (rad; the paper's 60 deg).
DEFAULT_THETA_MAX_RAD = math.radians(60)


@dataclass(frozen=True)
class FeasibilityPlan:
    """What the declared material, tool and box allow at best (m; PE floors in mm)."""

    desired: Profile
    material_envelope: Profile
    tool_envelope: Profile
    material_stretches: list[MaterialStretch]
    tool_stretches: list[ToolStretch]
    budget: Budget | None
    material: dict[str, Any] = field(default_factory=dict)
    tool: dict[str, Any] = field(default_factory=dict)

    @property
    def envelope(self) -> Profile:
        """The combined envelope: the higher of the two at every sample (m)."""
        return Profile(self.desired.x_m, np.maximum(self.material_envelope.z_m, self.tool_envelope.z_m))

    @property
    def pe_floor_mm(self) -> float:
        return profile_error(self.envelope, self.desired) * 1e3

    @property
    def material_floor_mm(self) -> float:
        return profile_error(self.material_envelope, self.desired) * 1e3

    @property
    def tool_floor_mm(self) -> float:
        return profile_error(self.tool_envelope, self.desired) * 1e3

    def summary_dict(self) -> dict[str, Any]:
        """Floors, stretches and budget: the ``plan`` block of ``summary.json``."""
        return {
            "pe_floor_mm": self.pe_floor_mm,
            "material_floor_mm": self.material_floor_mm,
            "tool_floor_mm": self.tool_floor_mm,
            "material_stretches": [s.to_dict() for s in self.material_stretches],
            "tool_stretches": [s.to_dict() for s in self.tool_stretches],
            "budget": None if self.budget is None else self.budget.to_dict(),
        }

    def to_dict(self) -> dict[str, Any]:
        """Everything, with the profiles: the content of ``plan.json``."""
        data = self.summary_dict()
        data["material"], data["tool"] = self.material, self.tool
        data["profiles"] = {
            "x_m": self.desired.x_m.tolist(),
            "desired_m": self.desired.z_m.tolist(),
            "material_envelope_m": self.material_envelope.z_m.tolist(),
            "tool_envelope_m": self.tool_envelope.z_m.tolist(),
            "envelope_m": self.envelope.z_m.tolist(),
        }
        return data

    def headline(self) -> str:
        """One line: the floor and where it comes from."""
        return (f"plan: PE floor {self.pe_floor_mm:.2f} mm (material {self.material_floor_mm:.2f} mm, "
                f"{len(self.material_stretches)} stretch(es); tool {self.tool_floor_mm:.2f} mm, "
                f"{len(self.tool_stretches)} stretch(es))")

    def lines(self) -> list[str]:
        """The plan as terminal lines."""
        out = [self.headline()]
        m, t = self.material, self.tool
        out.append(f"  material {m.get('name')}: repose {m.get('repose_angle_deg', 0):.1f} deg, "
                   f"c {m.get('cohesion_pa', 0):.0f} Pa, phi {m.get('friction_angle_deg', 0):.1f} deg")
        for s in self.material_stretches:
            out.append(f"    face {s.x_start_m:.3f}-{s.x_end_m:.3f} m, {s.height_m * 1e3:.1f} mm high: "
                       f"slope {math.degrees(s.slope_rad):.1f} deg > limit {math.degrees(s.limit_rad):.1f} deg")
        out.append(f"  tool: plate {t.get('length_m', 0) * 1e3:.0f} mm, theta_max {t.get('theta_max_deg', 0):.0f} deg, "
                   f"yaw {t.get('yaw_deg', 0):.0f} deg")
        for s in self.tool_stretches:
            out.append(f"    unreachable {s.x_start_m:.3f}-{s.x_end_m:.3f} m, up to {s.max_gap_m * 1e3:.1f} mm above: "
                       f"slope {math.degrees(s.slope_rad):.1f} deg vs theta_max {math.degrees(s.limit_rad):.0f} deg")
        b = self.budget
        if b is not None:
            out.append(f"  budget: excess {b.excess_m3 * 1e6:.0f} cm^3 ({b.excess_m3 * b.bulk_density_kg_m3:.2f} kg), "
                       f"deficit {b.deficit_m3 * 1e6:.0f} cm^3, net {b.net_excess_m3 * 1e6:.0f} cm^3 "
                       f"({b.net_excess_m3 * b.bulk_density_kg_m3:.2f} kg)")
            out.append(f"          room ahead {b.room_ahead_m3 * 1e6:.0f} cm^3 "
                       f"({b.room_ahead_m3 * b.bulk_density_kg_m3:.2f} kg), beside {b.room_beside_m3 * 1e6:.0f} cm^3 "
                       f"({b.room_beside_m3 * b.bulk_density_kg_m3:.2f} kg): "
                       + ("fits ahead" if b.fits_ahead else "fits only with side-casting" if b.fits
                          else "does not fit"))
        return out


def _angle_cap_rad(angle: Any) -> float | None:
    """The largest plate angle (rad) a skill's ``angle`` block allows: a fixed-mode skill's
    ``fixed_angle``, an adaptive one's ``max_angle``, a plain number as it is; None if none."""
    if isinstance(angle, (int, float)):
        return float(angle)
    if getattr(angle, "mode", None) == "fixed" and getattr(angle, "fixed_angle", None) is not None:
        return float(angle.fixed_angle)
    cap = getattr(angle, "max_angle", None)
    return None if cap is None else float(cap)


def tool_limits(task: Any) -> ToolLimits:
    """The plate's length and the largest angle cap and yaw any of the task's skills allows."""
    theta, yaw = None, 0.0
    for entry in task.skills:
        params = entry.params
        cap = _angle_cap_rad(getattr(params, "angle", None))
        if cap is not None:
            theta = cap if theta is None else max(theta, cap)
        yaw = max(yaw, abs(float(getattr(params, "yaw", 0.0) or 0.0)))
    return ToolLimits(task.tool_geometry().length_m, DEFAULT_THETA_MAX_RAD if theta is None else theta, yaw)


def plan_task(task: Any) -> FeasibilityPlan:
    """The feasibility plan of a validated task (:class:`skillgrade.task.schema.TaskBase`)."""
    desired = task.desired_profile()
    declared = task.material.material()
    limits = MaterialLimits(declared.repose_angle_rad, declared.cohesion_pa, declared.friction_angle_rad,
                            declared.unit_weight_n_m3)
    z_mat, m_stretches = material_envelope(desired.x_m, desired.z_m, limits)
    tool = tool_limits(task)
    z_tool, t_stretches = tool_envelope(desired.x_m, desired.z_m, tool)
    envelope = np.maximum(z_mat, z_tool)
    try:
        initial = task.initial_height_map()
    except ValueError:
        budget = None
    else:
        budget = material_budget(initial, desired.x_m, envelope, task.sandbox.grading_line_y_m, task.tool.width,
                                 task.sandbox.size[2], declared.repose_angle_rad, declared.bulk_density_kg_m3)
    return FeasibilityPlan(
        desired, Profile(desired.x_m, z_mat), Profile(desired.x_m, z_tool), m_stretches, t_stretches, budget,
        material={"name": declared.name, "repose_angle_deg": math.degrees(declared.repose_angle_rad),
                  "cohesion_pa": declared.cohesion_pa, "friction_angle_deg": math.degrees(declared.friction_angle_rad),
                  "unit_weight_n_m3": declared.unit_weight_n_m3, "bulk_density_kg_m3": declared.bulk_density_kg_m3},
        tool={"length_m": tool.length_m, "width_m": task.tool.width, "theta_max_deg": math.degrees(tool.theta_max_rad),
              "yaw_deg": math.degrees(tool.yaw_rad)},
    )


def write_plan(folder: Any, plan: FeasibilityPlan) -> Any:
    """Write ``plan.json`` into ``folder`` (a :class:`pathlib.Path`); returns its path."""
    import json
    from pathlib import Path

    path = Path(folder) / "plan.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(plan.to_dict(), indent=2) + "\n", encoding="utf-8")
    return path


def objective_warning(task: Any, plan: FeasibilityPlan) -> str | None:
    """A warning when the task's PE objective lies below the plan's floor; None otherwise."""
    objective_mm = task.termination.pe_objective * 1e3
    if objective_mm >= plan.pe_floor_mm:
        return None
    return (f"termination.pe_objective {objective_mm:.2f} mm lies below the plan's PE floor "
            f"{plan.pe_floor_mm:.2f} mm, the best a surface at or above the desired profile can do "
            f"(skillgrade plan shows why)")
