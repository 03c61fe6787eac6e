"""The feasibility plan's figure: desired profile, its stable projection (the PE floor's profile),
material and tool envelopes, flagged stretches (:mod:`skillgrade.planning.plan`)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: plots go to files only
import matplotlib.pyplot as plt  # noqa: E402

from skillgrade.planning.plan import FeasibilityPlan  # noqa: E402
from skillgrade.report.profiles_plot import save_profile_axes  # noqa: E402


def plot_plan(path: Path, plan: FeasibilityPlan, title: str) -> Path:
    """Write a PNG of ``plan`` (heights in mm): the stable projection red, the envelopes (surfaces at
    or above the desired profile) orange, blue and green; material stretches shaded orange, tool
    ones blue."""
    figure, axes = plt.subplots(figsize=(9, 3.6), dpi=120)
    x = plan.desired.x_m * 1e3
    axes.plot(x, plan.material_envelope.z_m * 1e3, color="tab:orange", lw=1.4, label="material envelope")
    axes.plot(x, plan.tool_envelope.z_m * 1e3, color="tab:blue", lw=1.2, label="tool envelope")
    axes.plot(x, plan.envelope.z_m * 1e3, color="tab:green", lw=0.8, alpha=0.8, label="combined")
    axes.plot(x, plan.stable_target.z_m * 1e3, color="tab:red", lw=1.4,
              label=f"stable projection (PE floor {plan.pe_floor_mm:.2f} mm)")
    axes.plot(x, plan.desired.z_m * 1e3, "k--", lw=1.6, label="desired")
    for stretches, colour in ((plan.material_stretches, "tab:orange"), (plan.tool_stretches, "tab:blue")):
        for s in stretches:
            axes.axvspan(s.x_start_m * 1e3, s.x_end_m * 1e3, color=colour, alpha=0.15, lw=0)
    return save_profile_axes(figure, axes, title, path)
