"""Profile plots in the style of the paper's Fig. 7-8: desired profile, initial and later profiles."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: plots go to files only
import matplotlib.pyplot as plt  # noqa: E402

from skillgrade.world_model.profile import Profile  # noqa: E402


def plot_profiles(
    path: Path,
    desired: Profile,
    profiles: Sequence[tuple[str, Profile]],
    title: str,
) -> Path:
    """Write a PNG of ``desired`` (dashed) and the labelled ``profiles``, heights in mm.

    The area below the desired profile where a profile undercuts it is shaded red (Fig. 7b).
    """
    figure, axes = plt.subplots(figsize=(9, 3.6), dpi=120)
    colours = plt.cm.viridis([0.85 * i / max(1, len(profiles) - 1) for i in range(len(profiles))])
    for (label, profile), colour in zip(profiles, colours):
        axes.plot(profile.x_m * 1e3, profile.z_m * 1e3, color=colour, lw=1.4, label=label)
        below = profile.height_at(desired.x_m) < desired.z_m
        axes.fill_between(desired.x_m * 1e3, profile.height_at(desired.x_m) * 1e3, desired.z_m * 1e3,
                          where=below, color="tab:red", alpha=0.25, lw=0)
    axes.plot(desired.x_m * 1e3, desired.z_m * 1e3, "k--", lw=1.6, label="desired")
    return save_profile_axes(figure, axes, title, path)


def save_profile_axes(figure, axes, title: str, path: Path) -> Path:
    """Label ``axes`` as a profile along the grading line (mm), title it, write ``figure`` to
    ``path`` (PNG) and close it; returns ``path``."""
    axes.set_xlabel("x along the grading line [mm]")
    axes.set_ylabel("height above box floor [mm]")
    axes.set_title(title)
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    plt.close(figure)
    return path
