"""The run folder: everything a run produced, written as it goes.

Every file is written atomically (to a temporary name, then renamed), once per completed iteration,
so a run stopped by Ctrl-C, SIGTERM, a failing sensor or an exception still leaves a readable
folder with every completed iteration and its stop reason::

    DIR/
      task.yaml                    the task file as run
      summary.json                 per-iteration records, final figures, events, stop reason
      plan.json                    the feasibility plan (skillgrade.planning), written at the start
      profiles/iteration_NN.csv    x_m, z_m of the measured profile (00 = initial), desired_m
      telemetry/iteration_NN.csv   one row per control cycle (t, x, z, setpoint, theta, ...)
      heightmaps/iteration_NN.npz  the observed height map (00 = initial; :mod:`.height_maps`)
      plots/*.png                  Fig. 5, 6, 8 analogues, cross-sections across the track
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from skillgrade.run.height_maps import SavedHeightMap, height_map_bytes


def write_atomic(path: Path, content: str | bytes) -> Path:
    """Write ``content`` (text, or bytes as they are) to ``path`` so that readers see the old file
    or the new one, never a part."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        binary = isinstance(content, bytes)
        with os.fdopen(handle, "wb" if binary else "w", encoding=None if binary else "utf-8") as stream:
            stream.write(content)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def csv_text(columns: dict[str, np.ndarray | list]) -> str:
    """Columns of equal length as CSV text with a header row; floats at full precision, text as is."""
    names = list(columns)
    cells = [[_cell(v) for v in columns[name]] for name in names]
    lines = [",".join(names)]
    lines.extend(",".join(row) for row in zip(*cells))
    return "\n".join(lines) + "\n"


def _cell(value: Any) -> str:
    if isinstance(value, str):
        return value
    return repr(float(value))


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of a CSV written by :func:`csv_text`: numeric ones as float arrays, others as text."""
    header, *rows = path.read_text(encoding="utf-8").splitlines()
    names = header.split(",")
    table = [row.split(",") for row in rows]
    columns = {}
    for i, name in enumerate(names):
        values = [row[i] for row in table]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return columns


#: What a run writes; an earlier run's copies are removed when a new run starts in the folder.
RUN_FILES = ("task.yaml", "summary.json")
RUN_FOLDERS = ("profiles", "telemetry", "heightmaps", "plots")


class RunFolder:
    """Writer of one run folder. Starting one clears an earlier run's files from it (only the
    files a run writes), so that no stale iteration is mixed into the new report."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)
        for name in RUN_FILES:
            (self.root / name).unlink(missing_ok=True)
        for name in RUN_FOLDERS:
            folder = self.root / name
            if folder.is_dir():
                for path in folder.iterdir():
                    if path.is_file():
                        path.unlink()

    def write_task(self, text: str) -> Path:
        return write_atomic(self.root / "task.yaml", text)

    def write_profile(self, iteration: int, x_m: np.ndarray, z_m: np.ndarray, desired_m: np.ndarray) -> Path:
        columns = {"x_m": x_m, "z_m": z_m, "desired_m": desired_m}
        return write_atomic(self.root / "profiles" / f"iteration_{iteration:02d}.csv", csv_text(columns))

    def write_telemetry(self, iteration: int, columns: dict[str, np.ndarray]) -> Path:
        return write_atomic(self.root / "telemetry" / f"iteration_{iteration:02d}.csv", csv_text(columns))

    def write_height_map(self, iteration: int, saved: SavedHeightMap) -> Path:
        return write_atomic(self.root / "heightmaps" / f"iteration_{iteration:02d}.npz", height_map_bytes(saved))

    def write_summary(self, summary: dict[str, Any]) -> Path:
        return write_atomic(self.root / "summary.json", json.dumps(summary, indent=2, default=_plain) + "\n")


def _plain(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")
