"""Wall time of the paper suite: ``skillgrade experiments paper --jobs 2 --seeds 1`` (24 runs).

Runs the suite's command in a child process into a temporary folder, as a user would, and prints
its wall time, the number of runs in its report and the findings' PASS/FAIL line (so that a
speed-up that changed a finding shows at once). With ``--cold`` the child first deletes every
numba cache file of the package, so the figure includes the kernels' compilation; the default
measures a warm cache (compiled once on this machine). Last line: a JSON object with
``paper_suite_wall_s`` and ``runs``.

    .venv/bin/python benchmarks/bench_suite.py [--jobs 2] [--seeds 1] [--cold]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def clear_numba_cache() -> int:
    """Delete the package's numba cache files (index and data); returns how many went."""
    files = [*ROOT.joinpath("skillgrade").rglob("*.nbi"), *ROOT.joinpath("skillgrade").rglob("*.nbc")]
    for f in files:
        f.unlink()
    return len(files)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--cold", action="store_true", help="delete the numba cache first")
    args = parser.parse_args()
    if args.cold:
        print(f"cold numba cache: {clear_numba_cache()} cache files deleted")
    with tempfile.TemporaryDirectory() as out:
        command = [sys.executable, "-m", "skillgrade.cli", "experiments", "paper", "--out", out,
                   "--jobs", str(args.jobs), "--seeds", str(args.seeds)]
        began = time.perf_counter()
        subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - began
        runs = len(json.loads((Path(out) / "summaries.json").read_text()))
        report = (Path(out) / "report.md").read_text().splitlines()
    marks = [line.split("**")[1] for line in report if line.startswith("- **")]
    print(f"paper suite, --jobs {args.jobs} --seeds {args.seeds}: {wall:.1f} s wall, {runs} runs")
    print(f"findings: {' '.join(marks)} ({marks.count('PASS')} of {len(marks)} PASS)")
    print(json.dumps({"paper_suite_wall_s": round(wall, 1), "runs": runs}))


if __name__ == "__main__":
    main()
