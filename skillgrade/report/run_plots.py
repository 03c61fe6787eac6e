"""The plots of a run folder, after the paper's figures.

- ``plots/profiles.png``: the measured profile after every iteration with the desired one (Fig. 8);
- ``plots/force.png``: estimated force over robot time with the limit, and its histogram during
  contact (Fig. 5);
- ``plots/iteration_NN.png``: height, angle (and the plate's yaw, where it is turned) and force
  along the line during one iteration (Fig. 6);
- ``plots/cross_sections.png``: height across the track at a few x positions after every iteration,
  from the observed height maps: the windrow a side-casting pass leaves beside the track.

Everything is read back from the folder's files, so the plots can be redrawn from any run
folder, even an interrupted one (``skillgrade report DIR``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # headless: plots go to files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skillgrade.report.cross_sections import plot_cross_sections  # noqa: E402
from skillgrade.report.profiles_plot import plot_profiles  # noqa: E402
from skillgrade.run.height_maps import read_height_map  # noqa: E402
from skillgrade.run.run_folder import read_csv  # noqa: E402
from skillgrade.world_model.profile import Profile  # noqa: E402


#: Shares of the desired span at which the cross-sections are cut.
CROSS_SECTION_SHARES = (0.25, 0.5, 0.75)

#: Yaw (rad) above which the pass plot draws it: half a degree, above the arm's tracking noise.
YAW_SHOWN_RAD = np.radians(0.5)


def plot_run(folder: Path, summary: dict[str, Any]) -> list[Path]:
    """Write every plot of the run in ``folder``; returns their paths."""
    folder = Path(folder)
    written = []
    profiles = sorted((folder / "profiles").glob("iteration_*.csv"))
    if profiles:
        written.append(_profiles(folder, profiles, summary))
    maps = sorted((folder / "heightmaps").glob("iteration_*.npz"))
    if maps:
        written.append(_cross_sections(folder, maps, summary))
    telemetry = sorted((folder / "telemetry").glob("iteration_*.csv"))
    limit = _force_limit(summary)
    if telemetry:
        written.append(_force(folder, telemetry, limit))
        for path in telemetry:
            written.append(_iteration(folder, path, limit))
    return written


def _force_limit(summary: dict[str, Any]) -> float | None:
    limits = [r.get("force_limit_n") for r in summary.get("iterations", [])]
    return next((v for v in limits if v), None)


def _profiles(folder: Path, paths: list[Path], summary: dict[str, Any]) -> Path:
    first = read_csv(paths[0])
    desired = Profile(first["x_m"], first["desired_m"])
    labelled = []
    for path in paths:
        data = read_csv(path)
        labelled.append((_label(path), Profile(data["x_m"], data["z_m"])))
    stop = summary.get("stop_reason")
    return plot_profiles(folder / "plots" / "profiles.png", desired, labelled,
                         f"{summary.get('task')}: profiles after each iteration (stop: {stop})")


def _label(path: Path) -> str:
    n = int(path.stem.split("_")[1])
    return "initial" if n == 0 else f"iteration {n}"


def _cross_sections(folder: Path, paths: list[Path], summary: dict[str, Any]) -> Path:
    labelled = [(_label(path), read_height_map(path)) for path in paths]
    span = summary.get("desired_span_m")
    if span is None:
        x = labelled[0][1].height_map.grid.x_centres_m
        span = (x[0], x[-1])
    x_positions = [span[0] + share * (span[1] - span[0]) for share in CROSS_SECTION_SHARES]
    return plot_cross_sections(folder / "plots" / "cross_sections.png", labelled, x_positions,
                               f"{summary.get('task')}: across the track after each iteration")


def _force(folder: Path, paths: list[Path], limit: float | None) -> Path:
    t, force = [], []
    for path in paths:
        data = read_csv(path)
        in_pass = data["phase"] == "pass"
        t.append(data["t_s"][in_pass])
        force.append(data["force_estimated_n"][in_pass])
    t, force = np.concatenate(t), np.concatenate(force)
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 3.6), dpi=120, gridspec_kw={"width_ratios": [3, 1]})
    left.plot(t, force, lw=0.6, color="tab:blue")
    right.hist(force[force > 2.0], bins=40, orientation="horizontal", color="tab:blue", alpha=0.8)
    for axes in (left, right):
        if limit:
            axes.axhline(limit, color="tab:red", ls="--", lw=1.2, label=f"F_lim {limit:.0f} N")
        axes.grid(alpha=0.3)
    left.set_xlabel("robot time [s]")
    left.set_ylabel("estimated force [N]")
    left.set_title("estimated tool force during the passes (Fig. 5a)")
    right.set_xlabel("samples in contact")
    right.set_title("histogram (Fig. 5b)")
    if limit:
        left.legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    return _save(figure, folder / "plots" / "force.png")


def _iteration(folder: Path, path: Path, limit: float | None) -> Path:
    data = read_csv(path)
    in_pass = data["phase"] == "pass"
    x = data["x_m"][in_pass] * 1e3
    figure, (height, angle, force) = plt.subplots(3, 1, figsize=(9, 6.4), dpi=120, sharex=True)
    height.plot(x, data["z_m"][in_pass] * 1e3, label="tool height z_mes")
    height.plot(x, data["z_setpoint_m"][in_pass] * 1e3, lw=0.8, label="z_setpoint")
    height.set_ylabel("height [mm]")
    height.legend(fontsize=8)
    angle.plot(x, np.degrees(data["theta_rad"][in_pass]), label="theta")
    angle.plot(x, np.degrees(data["theta_target_rad"][in_pass]), lw=0.8, label="theta target")
    yawed = _yawed(data, in_pass)
    if yawed:
        angle.plot(x, np.degrees(data["psi_rad"][in_pass]), label="yaw psi (+: casting left)")
        angle.plot(x, np.degrees(data["psi_target_rad"][in_pass]), lw=0.8, ls="--", label="yaw target")
    angle.set_ylabel("angle [deg]")
    angle.legend(fontsize=8)
    force.plot(x, data["force_estimated_n"][in_pass], lw=0.8, label="estimated")
    force.plot(x, data["force_true_n"][in_pass], lw=0.8, alpha=0.7, label="true (simulator)")
    if limit:
        force.axhline(limit, color="tab:red", ls="--", lw=1.0, label="F_lim")
    force.set_ylabel("force [N]")
    force.set_xlabel("x along the grading line [mm]")
    force.legend(fontsize=8)
    for axes in (height, angle, force):
        axes.grid(alpha=0.3)
    quantities = "height, angle, yaw and force" if yawed else "height, angle and force"
    height.set_title(f"{path.stem.replace('_', ' ')}: {quantities} along the pass (Fig. 6)")
    figure.tight_layout()
    return _save(figure, folder / "plots" / f"{path.stem}.png")


def _yawed(data: dict[str, np.ndarray], in_pass: np.ndarray) -> bool:
    """Whether the telemetry has the yaw (run folders from before issue 15 do not) and the plate
    was turned during the pass (a square plate's 0 deg would only crowd the angle panel)."""
    if "psi_rad" not in data or "psi_target_rad" not in data:
        return False
    yaw = np.concatenate([data["psi_rad"][in_pass], data["psi_target_rad"][in_pass]])
    return bool(np.nanmax(np.abs(yaw), initial=0.0) > YAW_SHOWN_RAD)


def _save(figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    plt.close(figure)
    return path
