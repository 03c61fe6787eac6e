"""The feasibility plan of a task (issue 16): envelopes, stretches, budget and the PE floor.

The PE floor (:attr:`FeasibilityPlan.pe_floor_mm`) is a lower bound over every run: the PE (eq. 1,
:func:`skillgrade.world_model.metrics.profile_error`) of the stable projection
(:mod:`~skillgrade.planning.stable_projection`), the least-squares nearest profile to the desired
one among all the declared material lets stand, on either side of the desired line. It is 0 where
the material holds the target; no iteration can do better (``tasks/examples/step_short_dry.yaml``,
a 3 cm step in dry S1: floor 3.71 mm, a run ends at 5.12 mm).

The plate does not enter the bound. The tool envelope (:mod:`~skillgrade.planning.tool_envelope`)
says where the plate cannot leave a surface at or below the desired profile, but a run may
undercut there (cut lower and leave a surface that reads closer), so it constrains no surface a
run can leave: it stays a reported figure, :attr:`~FeasibilityPlan.tool_floor_mm`, with its
stretches. The combined envelope, the higher of the material envelope
(:mod:`~skillgrade.planning.material_envelope`) and the tool one, is the lowest surface at or
above the desired profile that stands and that the plate can leave; its PE,
:attr:`~FeasibilityPlan.envelope_pe_mm` (the floor's old meaning), is the best of a run that never
undercuts, and the material budget is counted against it.

The inputs are the task's declarations only: ``task.material.material()`` is the declared material
(a preset of :data:`skillgrade.sim.materials.PRESETS` with the task's overrides: a parameter table,
the task's declaration, not the simulator's state), the grid's cell, the tool's geometry, the
skills' angle caps and yaws, and the box with the declared initial surface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from skillgrade.planning.budget import Budget, material_budget
from skillgrade.planning.material_envelope import MaterialLimits, MaterialStretch, material_envelope
from skillgrade.planning.stable_projection import stable_projection, steepest_held_tan
from skillgrade.planning.tool_envelope import ToolLimits, ToolStretch, tool_envelope
from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile

#: The rules' cap on the grading angle when no skill states one (rad; the paper's 60 deg).
DEFAULT_THETA_MAX_RAD = math.radians(60)

#: Height change (m) below which the stable projection counts as leaving a sample as desired.
CHANGE_TOL_M = 1e-6


@dataclass(frozen=True)
class FeasibilityPlan:
    """What the declared material, tool and box allow at best (m; PE figures in mm)."""

    desired: Profile
    #: The stable projection of the desired profile (m; :mod:`~skillgrade.planning.stable_projection`).
    stable_target: Profile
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
        """The lower bound on every run's PE: the stable projection's PE (mm; the module docstring)."""
        return profile_error(self.stable_target, self.desired) * 1e3

    @property
    def envelope_pe_mm(self) -> float:
        """The best PE of a surface at or above the desired profile that stands and the plate can
        leave: the combined envelope's (mm; not a bound: a run may undercut)."""
        return profile_error(self.envelope, self.desired) * 1e3

    @property
    def material_envelope_pe_mm(self) -> float:
        """The material envelope's PE (mm): the faces laid back, at or above the desired profile."""
        return profile_error(self.material_envelope, self.desired) * 1e3

    @property
    def tool_floor_mm(self) -> float:
        """The tool envelope's PE (mm): what the plate alone costs a run that never undercuts."""
        return profile_error(self.tool_envelope, self.desired) * 1e3

    def working_target(self, x_range_m: tuple[float, float] | None = None, tol_m: float = CHANGE_TOL_M) -> Profile:
        """The desired profile with a stretch replaced by the stable projection (m): ``retarget``.

        The samples within ``x_range_m`` (m, ends included; the nearest sample when none lies
        inside) and every run of samples the projection moves by more than ``tol_m`` (m) that
        overlaps them or borders them take the projection's heights; the rest stay desired. At the
        ends of those runs the projection meets the desired profile, so the working target is
        continuous, and over them it is a profile the material holds (the projection's slopes).
        ``None``: the whole stable projection. The tree's ``retarget`` recovery grades to it on a
        stretch the material cannot hold (a material stretch).
        """
        x, z_des, stable = self.desired.x_m, self.desired.z_m, self.stable_target.z_m
        if x_range_m is None:
            return Profile(x, stable.copy())
        lo, hi = sorted(float(v) for v in x_range_m)
        seed = (x >= lo) & (x <= hi)
        if not seed.any():
            seed[int(np.argmin(np.abs(x - 0.5 * (lo + hi))))] = True
        take = seed | _runs_touching(np.abs(stable - z_des) > tol_m, seed)
        return Profile(x, np.where(take, stable, z_des))

    def summary_dict(self) -> dict[str, Any]:
        """Floors, stretches and budget: the ``plan`` block of ``summary.json``."""
        return {
            "pe_floor_mm": self.pe_floor_mm,
            "envelope_pe_mm": self.envelope_pe_mm,
            "material_envelope_pe_mm": self.material_envelope_pe_mm,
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
            "stable_target_m": self.stable_target.z_m.tolist(),
            "material_envelope_m": self.material_envelope.z_m.tolist(),
            "tool_envelope_m": self.tool_envelope.z_m.tolist(),
            "envelope_m": self.envelope.z_m.tolist(),
        }
        return data

    def headline(self) -> str:
        """One line: the floor, then the envelope figures of a run that never undercuts."""
        return (f"plan: PE floor {self.pe_floor_mm:.2f} mm (stable projection); at or above the desired "
                f"{self.envelope_pe_mm:.2f} mm (material {self.material_envelope_pe_mm:.2f} mm, "
                f"{len(self.material_stretches)} stretch(es); tool {self.tool_floor_mm:.2f} mm, "
                f"{len(self.tool_stretches)} stretch(es))")

    def _projection_line(self, steepest_deg: float) -> str:
        """How far the stable projection moves the desired profile, below and above it."""
        gap = self.stable_target.z_m - self.desired.z_m
        moved = int(np.count_nonzero(np.abs(gap) > CHANGE_TOL_M))
        return (f"  stable projection: slopes up to {steepest_deg:.1f} deg between cells stand; "
                f"{moved} sample(s) moved, "
                f"up to {max(-gap.min(initial=0.0), 0.0) * 1e3:.1f} mm below the desired and "
                f"{max(gap.max(initial=0.0), 0.0) * 1e3:.1f} mm above")

    def lines(self) -> list[str]:
        """The plan as terminal lines."""
        out = [self.headline()]
        m, t = self.material, self.tool
        out.append(f"  material {m.get('name')}: repose {m.get('repose_angle_deg', 0):.1f} deg, "
                   f"c {m.get('cohesion_pa', 0):.0f} Pa, phi {m.get('friction_angle_deg', 0):.1f} deg")
        for s in self.material_stretches:
            out.append(f"    face {s.x_start_m:.3f}-{s.x_end_m:.3f} m, {s.height_m * 1e3:.1f} mm high: "
                       f"slope {math.degrees(s.slope_rad):.1f} deg > limit {math.degrees(s.limit_rad):.1f} deg")
        out.append(self._projection_line(m.get("steepest_held_deg", 0.0)))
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


def _runs_touching(mask: np.ndarray, seed: np.ndarray) -> np.ndarray:
    """The runs of consecutive True samples of ``mask`` that overlap or border a ``seed`` sample."""
    near = seed.copy()
    near[1:] |= seed[:-1]
    near[:-1] |= seed[1:]
    out = np.zeros_like(mask)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    for start, end in zip(edges[::2], edges[1::2]):
        if near[start:end].any():
            out[start:end] = True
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


def material_limits(declared: Any) -> MaterialLimits:
    """The parameters of a declared :class:`~skillgrade.sim.materials.Material` the plan uses (SI)."""
    return MaterialLimits(declared.repose_angle_rad, declared.cohesion_pa, declared.friction_angle_rad,
                          declared.unit_weight_n_m3)


def _material_dict(declared: Any, limits: MaterialLimits, cell_m: float) -> dict[str, Any]:
    steepest_deg = math.degrees(math.atan(steepest_held_tan(limits, cell_m)))
    return {"name": declared.name, "repose_angle_deg": math.degrees(declared.repose_angle_rad),
            "cohesion_pa": declared.cohesion_pa, "friction_angle_deg": math.degrees(declared.friction_angle_rad),
            "unit_weight_n_m3": declared.unit_weight_n_m3, "bulk_density_kg_m3": declared.bulk_density_kg_m3,
            "steepest_held_deg": steepest_deg, "cell_m": cell_m}


def plan_task(task: Any) -> FeasibilityPlan:
    """The feasibility plan of a validated task (:class:`skillgrade.task.schema.TaskBase`)."""
    desired = task.desired_profile()
    declared = task.material.material()
    limits, cell_m = material_limits(declared), float(task.sandbox.cell)
    z_mat, m_stretches = material_envelope(desired.x_m, desired.z_m, limits)
    z_stable = stable_projection(desired.x_m, desired.z_m, limits, cell_m)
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
        desired, Profile(desired.x_m, z_stable), Profile(desired.x_m, z_mat), Profile(desired.x_m, z_tool),
        m_stretches, t_stretches, budget, material=_material_dict(declared, limits, cell_m),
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
    """A warning when the task's PE objective lies below the plan's floor (no run can reach it), or
    below the best of a surface at or above the desired profile (only a run that undercuts part of
    the profile can); None otherwise."""
    objective_mm = task.termination.pe_objective * 1e3
    if objective_mm < plan.pe_floor_mm:
        return (f"termination.pe_objective {objective_mm:.2f} mm lies below the plan's PE floor "
                f"{plan.pe_floor_mm:.2f} mm, the PE of the profile nearest the desired one that the material "
                f"holds: no run can reach it (skillgrade plan shows why)")
    if objective_mm < plan.envelope_pe_mm:
        return (f"termination.pe_objective {objective_mm:.2f} mm lies below {plan.envelope_pe_mm:.2f} mm, the best "
                f"a surface at or above the desired profile can do: only a run that leaves part of the surface "
                f"below the desired line reaches it (skillgrade plan shows why)")
    return None
