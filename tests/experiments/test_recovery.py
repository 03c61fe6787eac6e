"""The recovery experiment: its runs (both arms, same seeds), its rows and its targets (issue 16)."""

import json
from pathlib import Path

import pytest

from skillgrade.experiments import recovery
from skillgrade.experiments.execute import task_of
from skillgrade.experiments.registry import resolve_suite

ROOT = Path(__file__).resolve().parents[2]


def test_every_task_runs_in_both_arms_on_the_same_seeds(monkeypatch):
    monkeypatch.chdir(ROOT)
    jobs = resolve_suite("recovery").jobs(Path("/tmp/out"), 2, False)
    suite, _ = recovery.load_recovery_suite()
    tasks = {job.task_path.stem for job in jobs}
    assert {t.task for t in suite.tasks} < tasks and sum(t.startswith("exp2_") for t in tasks) == 10
    for task in tasks:
        arms = {(j.recovery, j.seed) for j in jobs if j.task_path.stem == task}
        seeds = {seed for _, seed in arms}
        assert len(seeds) == 2 and arms == {(on, s) for on in (False, True) for s in seeds}
    off = next(j for j in jobs if j.task_path.stem == "exp2_p1_s1" and j.recovery is False)
    on = next(j for j in jobs if j.task_path.stem == "exp2_p1_s1" and j.recovery is True)
    assert not task_of(off).recovery.entries() and [e.name for e in task_of(on).recovery.entries()] == [
        "retarget", "clear_accumulation", "cast_aside"]
    assert off.out.parts[-3:] == ("exp2_p1_s1", "baseline", f"seed_{off.seed}")


def summary(task, enabled, seed, pe, time_s, floor=1.0, stretches=0, recoveries=(), stop="no_progress"):
    return {"task_file": task, "recovery_arm": enabled, "seed": seed, "material": "S1", "stop_reason": stop,
            "plan": {"pe_floor_mm": floor, "material_stretches": [{}] * stretches},
            "final": {"pe_mm": pe, "iterations": 3, "exec_time_s": time_s, "pe_working_mm": pe - 0.5},
            "recoveries": [{"skill": s, "iteration": 2, "x_range_m": [0.3, 0.4], "reason": "r"} for s in recoveries]}


def test_rows_average_each_arm_over_its_seeds():
    summaries = [summary("a", False, 1, 6.0, 100), summary("a", False, 2, 8.0, 120),
                 summary("a", True, 1, 3.0, 130, recoveries=["cast_aside"]), summary("a", True, 2, 4.0, 150)]
    (row,) = recovery.rows(summaries)
    assert row["baseline"]["pe_mm"] == 7.0 and row["recovery"]["pe_mm"] == 3.5
    assert row["recovery"]["pe_working_mm"] == 3.0 and row["baseline"]["exec_time_s"] == 110
    assert row["recovery"]["recoveries"] == [{"skill": "cast_aside", "iteration": 2, "x_range_m": [0.3, 0.4], "seed": 1}]
    assert "pe_working_mm" not in row["baseline"] and row["pe_floor_mm"] == 1.0


def targets_of(summaries):
    suite = recovery.RecoverySuite(name="t", experiment2="x", tasks=[
        recovery.RecoveryTask(task="cut"), recovery.RecoveryTask(task="held", expect_gain=False)])
    return {c["target"].split(":")[0]: c for c in recovery.targets(recovery.rows(summaries), suite)}


def test_the_targets_are_computed_from_the_rows_and_can_fail():
    exp2 = [summary(f"exp2_{i}", enabled, 1, pe, 100) for i in range(10)
            for enabled, pe in ((False, 9.0), (True, 2.5 if i < 8 else 7.0))]
    mine = [summary("cut", False, 1, 11.0, 100), summary("cut", True, 1, 5.0, 100, recoveries=["cast_aside"]),
            summary("held", False, 1, 3.0, 100), summary("held", True, 1, 3.0, 400, recoveries=["retarget"])]
    checks = targets_of(exp2 + mine)
    assert checks["Experiment 2"]["holds"]  # median 2.5 mm
    near = [c for c in recovery.targets(recovery.rows(exp2 + mine), recovery.RecoverySuite(
        name="t", experiment2="x", tasks=[])) if "within" in c["target"]][0]
    assert near["value"] == 8 and near["holds"]
    assert checks["cut"]["value"] == pytest.approx(4.0 / 10.0) and checks["cut"]["holds"]
    assert "held" not in checks  # no gain expected on the held ramp
    assert checks["median robot time, recovery over baseline (per task)"]["value"] == 1.0
    fired = checks["retarget fired on a task whose profile the declared material holds"]
    assert not fired["holds"] and fired["note"] == "held"


def test_the_report_writes_its_files(tmp_path):
    summaries = [summary("cut", False, 1, 11.0, 100), summary("cut", True, 1, 5.0, 100)]
    suite = tmp_path / "suite.json"
    suite.write_text(json.dumps({"name": "t", "experiment2": "x", "tasks": [{"task": "cut"}]}))
    for s in summaries:
        s["run_dir"] = str(tmp_path / "none")
    report = recovery.report(tmp_path / "out", summaries, 12.0, 2, 1, path=suite)
    text = report.read_text()
    assert "| cut | S1 | 1.00 | 11.00 | 5.00 | 4.50 |" in text and "| target | value |" in text
    rows = json.loads((tmp_path / "out" / "recovery.json").read_text())
    assert rows[0]["task"] == "cut" and rows[0]["baseline"]["stop_reason"] == "no_progress"
    assert json.loads((tmp_path / "out" / "targets.json").read_text())


def test_the_recovery_tasks_are_shipped_and_recover():
    from skillgrade.task import load_task

    suite, folder = recovery.load_recovery_suite(ROOT / "tasks" / "recovery" / "tasks.json")
    paths = recovery.task_paths(suite, folder)
    assert len(paths) == 10 + len(suite.tasks) >= 15 and all(p.is_file() for p in paths)
    assert all(load_task(folder / f"{t.task}.yaml").recovery.entries() for t in suite.tasks)
