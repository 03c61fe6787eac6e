"""Experiment suites by name: what each runs and how it reports (issue 16, item 4).

A :class:`SuiteKind` pairs the runs of a suite (the jobs, one per task and seed, for the parallel
executor of :mod:`skillgrade.experiments.execute`) with the builder of its report (tables,
findings, figures, ``report.md``). ``skillgrade experiments NAME`` runs the kind registered as
NAME; later suites (recovery, force, faults, surfaces, calibration) register their own.

The registry is fed from three places, so no suite makes the process import arbitrary code:

- skillgrade's own suites: the tables suites ``tasks/NAME/suite.json`` (the paper's), found by
  name under the working directory as before, or by a suite file's path
  (:func:`table_suite`);
- the entry-point group ``skillgrade.suites`` of installed packages, each entry naming a
  :class:`SuiteKind`;
- in-process registration with :func:`register_suite`, e.g. by a test or a plugin module.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from skillgrade.experiments.execute import Job, jobs_for
from skillgrade.experiments.suite import load_suite

ENTRY_POINT_GROUP = "skillgrade.suites"

#: ``jobs(out, seeds, run_plots)``: the suite's runs, each writing its folder under ``out``.
JobsBuilder = Callable[[Path, int, bool], list[Job]]
#: ``report(out, summaries, wall_s, workers, seeds)``: writes the suite's report; its path.
ReportBuilder = Callable[[Path, list[dict[str, Any]], float, int, int], Path]


@dataclass(frozen=True)
class SuiteKind:
    """One experiment suite.

    Attributes:
        name: what ``skillgrade experiments`` calls it.
        description: one line for the command's help and errors.
        jobs: its runs (:data:`JobsBuilder`), built when the suite starts.
        report: its report (:data:`ReportBuilder`), built from every run's summary once all ended.
    """

    name: str
    description: str
    jobs: JobsBuilder
    report: ReportBuilder


_SUITES: dict[str, SuiteKind] = {}
_LOADED = False


def register_suite(kind: SuiteKind, replace: bool = False) -> SuiteKind:
    """Add ``kind``; a second suite of the same name is refused unless ``replace``."""
    if not isinstance(kind, SuiteKind):
        raise TypeError(f"expected a SuiteKind, got {type(kind).__name__}")
    existing = _SUITES.get(kind.name)
    if existing is not None and existing is not kind and not replace:
        raise ValueError(f"a suite named {kind.name!r} is already registered")
    _SUITES[kind.name] = kind
    return kind


def unregister_suite(name: str) -> None:
    """Remove the suite ``name`` (tests)."""
    _SUITES.pop(name, None)


def suite_names() -> list[str]:
    """The registered suites' names (entry points loaded), sorted."""
    _load_entry_points()
    return sorted(_SUITES)


def resolve_suite(name_or_path: str | Path) -> SuiteKind:
    """The suite registered as ``name_or_path``, else the tables suite of that name
    (``tasks/NAME/suite.json``) or at that path; a clear error naming what exists otherwise."""
    _load_entry_points()
    key = str(name_or_path)
    if key in _SUITES:
        return _SUITES[key]
    try:
        return table_suite(name_or_path)
    except FileNotFoundError as error:
        known = ", ".join(sorted(_SUITES)) or "none"
        raise FileNotFoundError(f"{error}; registered suites: {known}") from None


def table_suite(name_or_path: str | Path) -> SuiteKind:
    """The kind of a tables suite file (:mod:`skillgrade.experiments.suite`: the paper's Tables
    II-IV and the angle study), reported by :func:`skillgrade.experiments.report.write_report`."""
    from skillgrade.experiments.report import step_x_m, write_report

    suite, task_dir = load_suite(name_or_path)

    def jobs(out: Path, seeds: int, run_plots: bool) -> list[Job]:
        return jobs_for(suite, task_dir, out, seeds, run_plots)

    def report(out: Path, summaries: list[dict[str, Any]], wall_s: float, workers: int, seeds: int) -> Path:
        return write_report(out, suite, summaries, wall_s, workers, seeds, step_x_m(suite, task_dir))

    return SuiteKind(suite.name, f"tables suite {suite.name} ({len(suite.task_names())} tasks)", jobs, report)


def _load_entry_points() -> None:
    global _LOADED
    if _LOADED:
        return
    _LOADED = True
    for point in sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda p: p.name):
        kind = point.load()
        if not isinstance(kind, SuiteKind) or kind.name != point.name:
            raise ValueError(f"entry point {point.name!r} ({point.value}) does not name a SuiteKind {point.name!r}")
        register_suite(kind)
