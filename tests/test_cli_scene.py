"""`drake-dcg scene` in-process, plus one real subprocess check of the console script."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

from drake_dcg.cli import main


def test_scene_prints_objects_and_robot(capsys):
    assert main(["scene"]) == 0
    out = capsys.readouterr().out
    assert "robot mobile_manipulator" in out
    for name in ("red_box", "blue_crate", "green_box", "yellow_chair"):
        assert name in out


def test_scene_json_to_stdout(capsys):
    assert main(["scene", "default", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [o["name"] for o in data["scene"]["objects"]][0] == "red_box"


def test_malformed_scene_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - {name: a, type: box, pose: [2, 0]}\n")
    assert main(["scene", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'pose'" in err and "Traceback" not in err


def test_console_script_runs_as_a_real_process():
    exe = shutil.which("drake-dcg", path=str(Path(sys.executable).parent)) or shutil.which("drake-dcg")
    assert exe, "drake-dcg console script not installed"
    proc = subprocess.run([exe, "scene"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "red_box" in proc.stdout
    proc = subprocess.run([exe, "scene", "/nonexistent.yaml"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "not found" in proc.stderr


def test_python_dash_m_runs_the_same_command():
    proc = subprocess.run([sys.executable, "-m", "drake_dcg", "scene", "default"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0 and "yellow_chair" in proc.stdout
