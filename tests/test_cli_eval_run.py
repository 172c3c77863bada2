"""`drake-dcg eval --run` on the command line: Ray optional (exit 2 with the hint), Ctrl-C leaves
a consistent log and no report file, `--resume` finishes, `--ray local` agrees with one worker."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from drake_dcg.cli import main

DATA = Path(__file__).parent / "data" / "cases"
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture()
def cases(tmp_path):
    """Five dev cases (their scenes beside them, as in tests/data/cases)."""
    lines = (DATA / "freeform.jsonl").read_text().splitlines()[:5]
    path = tmp_path / "five.jsonl"
    path.write_text("\n".join(lines) + "\n")
    (tmp_path / "scenes").symlink_to(DATA / "scenes")
    return path


def _verdicts(report):
    return [(c["id"], c["exit_code"], c["correct"], c["satisfied"], c["alternative"]) for c in report["cases"]]


def test_ray_not_installed_exits_2_with_the_install_hint(cases, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if the [ray] extra were not installed
    assert main(["eval", str(cases), "--run", "--ray", "local", "-q"]) == 2
    err = capsys.readouterr().err
    assert "pip install 'drake_dcg[ray]'" in err and "Traceback" not in err


def test_options_of_a_run_need_run(cases, capsys):
    assert main(["eval", str(cases), "--workers", "2"]) == 2
    assert "add --run" in capsys.readouterr().err
    assert main(["eval", str(cases), "--run", "--log", str(cases)]) == 2
    assert "is the cases file" in capsys.readouterr().err


@pytest.mark.slow
def test_ctrl_c_leaves_whole_log_lines_and_no_report_then_resume_finishes(cases, tmp_path):
    log, report = tmp_path / "run.jsonl", tmp_path / "report.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT), DRAKE_DCG_RESOURCE_ROOT=str(ROOT))
    cmd = [sys.executable, "-m", "drake_dcg", "eval", str(cases), "--run", "--workers", "2",
           "--log", str(log), "--json", str(report), "-q"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and len(log.read_text().splitlines()) >= 2:  # the header and one case
            break
        time.sleep(0.1)
    assert proc.poll() is None, proc.communicate()
    os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole process group
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err and "Traceback" not in err
    lines = log.read_text().splitlines()
    assert 2 <= len(lines) <= 6 and all(isinstance(json.loads(line), dict) for line in lines)
    done_before = {json.loads(line)["index"] for line in lines[1:]}
    assert not report.exists()
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary files left

    cmd = [sys.executable, "-m", "drake_dcg", "eval", str(cases), "--run", "--resume", str(log),
           "--json", str(report), "-q"]
    subprocess.run(cmd, env=env, check=True, timeout=300)
    out = json.loads(report.read_text())
    assert [c["index"] for c in out["cases"]] == [0, 1, 2, 3, 4]
    assert out["cases_run"] == 5 - len(done_before)
    assert all(c["satisfied"] for c in out["cases"])


@pytest.mark.slow
def test_ray_local_gives_the_verdicts_of_one_worker(cases, tmp_path):
    import ray  # noqa: F401  (a test dependency: the [test] extra installs it)
    three = tmp_path / "three.jsonl"
    three.write_text("".join(cases.read_text().splitlines(keepends=True)[:3]))
    cases = three
    one, ray = tmp_path / "one.json", tmp_path / "ray.json"
    assert main(["eval", str(cases), "--run", "--json", str(one), "-q"]) == 0
    assert main(["eval", str(cases), "--run", "--ray", "local", "--workers", "2", "--json", str(ray), "-q"]) == 0
    a, b = json.loads(one.read_text()), json.loads(ray.read_text())
    assert _verdicts(a) == _verdicts(b)
    assert all(v[3] for v in _verdicts(b))
    assert b["engine"]["name"] == "ray:local"
    import ray as ray_module

    assert not ray_module.is_initialized()  # --ray local stops the Ray it started


def test_corpus_and_experiment_take_the_same_ray_option(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)
    assert main(["corpus", "generate", "A", "--out", str(tmp_path / "a.jsonl"), "--scenes", "2",
                 "--ray", "local", "-q"]) == 2
    assert "pip install 'drake_dcg[ray]'" in capsys.readouterr().err
    assert not (tmp_path / "a.jsonl").exists()
    assert main(["experiment", "endtoend", "--out", str(tmp_path / "exp"), "--ray", "local", "-q"]) == 2
    assert "pip install 'drake_dcg[ray]'" in capsys.readouterr().err
