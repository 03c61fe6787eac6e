import json
import re
from pathlib import Path

from skillgrade.cli import main

TASKS = Path(__file__).resolve().parents[1] / "tasks"


def test_validate_exits_0_for_valid_files(capsys):
    assert main(["validate", str(TASKS / "default.yaml")]) == 0
    assert "valid" in capsys.readouterr().out


def test_validate_exits_2_with_one_line_per_problem(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    text = (TASKS / "default.yaml").read_text().replace("seed: 1", "sed: 1").replace("30 N", "30 mm")
    bad.write_text(text)
    assert main(["validate", str(TASKS / "default.yaml"), str(bad)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"{bad}:") and "sed: unknown key; did you mean 'seed'?" in lines[0]
    assert "skills[0].grading.insertion.force_limit" in lines[1]


def test_schema_prints_json_schema(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["$schema"].startswith("https://json-schema.org/")


def test_skills_lists_parameters(capsys):
    assert main(["skills"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("grading:") and "insertion.force_limit = 30.0" in out
    sections = {block.split(":")[0]: block for block in re.split(r"\n(?=\S)", out)}
    for skill in ("grading", "smoothing", "plastering"):
        assert "\n  yaw = 0.0  # plate yaw about the vertical (rad)" in sections[skill]
        assert "\n  cast_side = 'left'  # where the cut material goes" in sections[skill]


def test_preview_writes_plot_and_profiles(tmp_path, capsys):
    assert main(["preview", str(TASKS / "default.yaml"), "--out", str(tmp_path / "run")]) == 0
    data = json.loads((tmp_path / "run" / "profiles_initial.json").read_text())
    assert abs(data["initial_pe_mm"] - 55.0) < 1e-6
    assert (tmp_path / "run" / "profiles_initial.png").read_bytes()[:4] == b"\x89PNG"


def test_preview_of_an_invalid_task_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\n")
    assert main(["preview", str(bad), "--out", str(tmp_path / "run")]) == 2
    assert not (tmp_path / "run").exists()


def test_module_entry_point_runs(tmp_path):
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-m", "skillgrade", "validate", str(TASKS / "default.yaml")],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_tree_prints_the_loop_and_writes_dot(tmp_path, capsys):
    assert main(["tree", str(TASKS / "default.yaml"), "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for node in ("iterate until done", "observe", "monitors", "assess", "insertion rule", "angle rule"):
        assert node in out
    assert (tmp_path / "tree.dot").read_text().startswith(("digraph", "strict digraph"))
