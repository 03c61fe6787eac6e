"""What numba's compilation costs a run: the first run on a cold cache against the same run warm.

Runs the first iteration of ``tasks/default.yaml`` (observe, assess, one grading pass, observe
again: every kernel of the simulator, the camera and the control cycle) in a fresh child process
three times: after deleting every numba cache file of the package (cold: each kernel compiles and
writes its cache), then twice with that cache (warm: each kernel is loaded). Prints the wall times;
the difference between cold and warm is what a first run on a new machine pays once. Last line: a
JSON object with ``cold_run_s``, ``warm_run_s`` and ``cold_extra_s``.

    .venv/bin/python benchmarks/bench_jit.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_suite import clear_numba_cache  # noqa: E402

ONE_ITERATION = """
import tempfile
from pathlib import Path
from skillgrade.run.runner import Runner
from skillgrade.simulation import Simulation
from skillgrade.task import load_task
path = Path("tasks/default.yaml")
task = load_task(path)
task = task.model_copy(update={"termination": task.termination.model_copy(update={"max_iterations": 1})})
simulation = Simulation(task)
with tempfile.TemporaryDirectory() as out:
    Runner(task, path.read_text(), simulation.backend(), Path(out), truth=simulation).run()
"""


def timed_child() -> float:
    began = time.perf_counter()
    subprocess.run([sys.executable, "-c", ONE_ITERATION], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - began


def main() -> None:
    deleted = clear_numba_cache()
    cold = timed_child()
    warm = min(timed_child(), timed_child())
    print(f"first iteration of tasks/default.yaml: cold numba cache ({deleted} files deleted) {cold:.1f} s, "
          f"warm {warm:.1f} s: compiling costs {cold - warm:.1f} s once per machine")
    print(json.dumps({"cold_run_s": round(cold, 2), "warm_run_s": round(warm, 2), "cold_extra_s": round(cold - warm, 2)}))


if __name__ == "__main__":
    main()
