"""Issue 23's data-loss and crash items (8-11, 13, 14): what a hostile tester found in round 2.

8  `train` writes the model folder whole (a temporary folder, then a rename): a failed write
   exits 5 naming the file and the old model still loads.
9  `eval --run --log` whose log cannot be written: exit 5 naming the log, --json written,
   no empty log left.
10 a lone surrogate escape in a case: exit 2 naming the case, the field and the character.
11 a 400-digit integer distance: exit 2 naming the field (eval, train, run --constraints).
13 a Ray node lost under --ray: a message saying so and that --resume continues (exit 6).
14 a Latin-1 cases file: the file, line, column and byte offset of the first bad byte.
"""
from __future__ import annotations

import errno
import json
import resource
import subprocess
import sys
from pathlib import Path

import pytest

from drake_dcg.cli import main

REPO = Path(__file__).resolve().parents[1]
FREEFORM = REPO / "tests" / "data" / "cases" / "freeform.jsonl"


@pytest.fixture(scope="module")
def cases2(tmp_path_factory) -> Path:
    """The first two people-written cases, their scenes inline (readable from any folder)."""
    from drake_dcg.cases import copy_cases

    return copy_cases(FREEFORM, tmp_path_factory.mktemp("cases") / "two.jsonl", n=2)


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]


def _write_lines(path: Path, records: list[dict]) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


# -- 8: train never leaves a half-written model ---------------------------------------------------
@pytest.fixture(scope="module")
def trained(tmp_path_factory, cases2) -> Path:
    out = tmp_path_factory.mktemp("models") / "mine"
    assert main(["train", str(FREEFORM), "--out", str(out), "-q"]) == 0
    return out


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _loads(folder: Path) -> None:
    from drake_dcg.inference import load_model

    load_model(folder)


def test_train_on_a_full_disk_exits_5_naming_the_file_and_keeps_the_old_model(trained, tmp_path, capsys,
                                                                            monkeypatch):
    import numpy as np

    before = _snapshot(trained)
    capsys.readouterr()

    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez_compressed", full_disk)
    rc = main(["train", str(FREEFORM), "--out", str(trained), "-q"])
    err = capsys.readouterr().err
    assert rc == 5, err
    assert f"{trained / 'weights.npz'}" in err and "No space left on device" in err and "unchanged" in err
    assert "Traceback" not in err
    assert _snapshot(trained) == before
    assert [p.name for p in trained.parent.iterdir()] == ["mine"]  # no temporary folder left beside it
    monkeypatch.undo()
    _loads(trained)


def test_train_under_a_file_size_limit_exits_5_and_the_old_model_still_loads(trained):
    """The tester's `ulimit -f 30`: model.json (about 40 kB) cannot be written whole."""
    before = _snapshot(trained)
    assert len(before["model.json"]) > 30 * 1024

    def limit_file_size():
        resource.setrlimit(resource.RLIMIT_FSIZE, (30 * 1024, 30 * 1024))

    proc = subprocess.run([sys.executable, "-m", "drake_dcg", "train", str(FREEFORM), "--out", str(trained), "-q"],
                          preexec_fn=limit_file_size, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 5, proc.stderr
    assert f"could not write {trained / 'model.json'}: File too large" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert _snapshot(trained) == before
    _loads(trained)


def test_train_replaces_a_model_folder_whole_and_keeps_the_users_other_files(trained, tmp_path, capsys):
    import shutil

    folder = tmp_path / "m"
    shutil.copytree(trained, folder)
    (folder / "NOTES.txt").write_text("trained on the dev cases\n")
    (folder / "weights.npz").write_bytes(b"old weights")  # replaced, not merged
    assert main(["train", str(FREEFORM), "--out", str(folder), "-q"]) == 0
    assert (folder / "NOTES.txt").read_text() == "trained on the dev cases\n"
    assert (folder / "weights.npz").read_bytes() == (trained / "weights.npz").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m"]
    _loads(folder)


# -- 9: a log that cannot be written --------------------------------------------------------------
def test_eval_run_with_an_unwritable_log_writes_the_report_and_exits_5_naming_the_log(cases2, tmp_path, capsys,
                                                                                    monkeypatch):
    from drake_dcg.evaluation import log as runlog

    def full_disk(f, obj):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(runlog, "_write_line", full_disk)
    log, report = tmp_path / "run.jsonl", tmp_path / "report.json"
    rc = main(["eval", str(cases2), "--run", "--log", str(log), "--json", str(report), "-q"])
    err = capsys.readouterr().err
    assert rc == 5, err
    assert f"could not write --log {log}: No space left on device" in err
    assert "cannot write standard output" not in err
    assert not log.exists()  # no empty log for --resume or a new --log to refuse
    data = json.loads(report.read_text())
    assert data["n"] == 2 and len(data["cases"]) == 2 and data["log"] is None
    assert "No space left on device" in data["log_error"]
    monkeypatch.undo()
    assert main(["eval", str(cases2), "--run", "--log", str(log), "-q"]) == 0  # the same --log works afterwards


def test_a_log_that_fills_up_midway_keeps_its_whole_lines_and_says_resume_continues(cases2, tmp_path, capsys,
                                                                                   monkeypatch):
    from drake_dcg.evaluation import log as runlog

    real, calls = runlog._write_line, []

    def fills_up(f, obj):
        calls.append(obj)
        if len(calls) > 2:  # the header and the first case fit
            raise OSError(errno.ENOSPC, "No space left on device")
        real(f, obj)

    monkeypatch.setattr(runlog, "_write_line", fills_up)
    log, report = tmp_path / "run.jsonl", tmp_path / "report.json"
    rc = main(["eval", str(cases2), "--run", "--log", str(log), "--json", str(report), "-q"])
    err = capsys.readouterr().err
    assert rc == 5, err
    assert f"could not write --log {log}" in err and "the first 1 finished case(s)" in err
    assert len(json.loads(report.read_text())["cases"]) == 2
    assert len(_lines(log)) == 2  # header + case 0


# -- 10, 11, 14: inputs that must be refused, naming where ------------------------------------------
def test_a_lone_surrogate_in_an_instruction_is_refused_naming_case_field_and_character(cases2, tmp_path, capsys):
    recs = _lines(cases2)
    recs[1]["instruction"] = "move near the red box \ud800 and the blue crate"
    bad = _write_lines(tmp_path / "bad.jsonl", recs)
    for argv in (["eval", str(bad)], ["eval", str(bad), "--run"], ["train", str(bad), "--out", str(tmp_path / "m")]):
        rc = main(argv)
        err = capsys.readouterr().err
        assert rc == 2, err
        assert f"{bad}:2 (id '{recs[1]['id']}'): field 'instruction' holds \\ud800" in err
        assert "Traceback" not in err
    assert not (tmp_path / "m").exists()


def test_a_surrogate_pair_is_a_character_and_is_accepted(cases2, tmp_path, capsys):
    recs = _lines(cases2)[:1]
    recs[0]["id"] = "smile \U0001F600"  # json.dumps writes it as the pair \ud83d\ude00
    good = _write_lines(tmp_path / "good.jsonl", recs)
    assert "\\ud83d\\ude00" in good.read_text()
    assert main(["eval", str(good)]) == 0
    assert "smile \U0001F600" in capsys.readouterr().out


def test_the_cli_prints_what_the_terminal_cannot_encode_as_escapes(capsys):
    """An undecodable byte in an argument arrives as a surrogate (\\udcff): printed escaped."""
    rc = main(["parse", "go to the red box \udcff"])
    err = capsys.readouterr().err
    assert rc == 2 and "\\udcff" in err


HUGE = int("9" * 400)


def test_a_400_digit_distance_is_refused_naming_the_field(cases2, tmp_path, capsys):
    recs = _lines(cases2)[:1]
    recs[0]["constraints"][0]["distance"] = HUGE
    bad = _write_lines(tmp_path / "huge.jsonl", recs)
    constraints = tmp_path / "set.json"
    constraints.write_text(json.dumps(recs[0]["constraints"]))
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(recs[0]["scene"]))
    for argv in (["eval", str(bad)], ["train", str(bad), "--out", str(tmp_path / "m"), "-q"],
                 ["run", "--constraints", str(constraints), "--scene", str(scene), "--no-sim"]):
        rc = main(argv)
        err = capsys.readouterr().err
        assert rc == 2, (argv, err)
        assert "field 'distance' is a whole number of 400 digits, outside [0.05, 20] m" in err
        assert "Traceback" not in err and "999999" not in err


def test_a_400_digit_pose_in_an_inline_scene_is_refused_naming_the_field(cases2, tmp_path, capsys):
    recs = _lines(cases2)[:1]
    recs[0]["scene"]["objects"][0]["pose"][0] = HUGE
    bad = _write_lines(tmp_path / "huge.jsonl", recs)
    assert main(["eval", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "field 'pose'" in err and "400 digits" in err


def test_a_latin1_cases_file_names_the_line_column_and_byte_offset(cases2, tmp_path, capsys):
    recs = _lines(cases2)
    recs[1]["instruction"] = "move near the red b\u00f6x and the blue crate"
    text = "".join(json.dumps(r, ensure_ascii=False) + "\n" for r in recs)
    bad = tmp_path / "latin1.jsonl"
    bad.write_bytes(text.encode("latin-1"))
    line1 = len(text.splitlines(keepends=True)[0].encode("latin-1"))
    column = text.splitlines()[1].index("\u00f6") + 1
    for argv in (["eval", str(bad)], ["eval", str(bad), "--run"], ["train", str(bad), "--out", str(tmp_path / "m")]):
        rc = main(argv)
        err = capsys.readouterr().err
        assert rc == 2, err
        assert (f"{bad}:2: not UTF-8 text: byte 0xf6 at column {column} (byte offset {line1 + column - 1} "
                f"of the file)") in err, err
        assert "iconv -f latin1 -t utf-8" in err and "no cases" not in err


def test_a_latin1_scene_file_names_line_and_column(tmp_path, capsys):
    scene = tmp_path / "s.yaml"
    scene.write_bytes("robot: mobile_manipulator\nobjects:\n  - {name: caf\u00e9, type: box, pose: [2, 1, 0]}\n"
                      .encode("latin-1"))
    assert main(["scene", str(scene)]) == 2
    assert f"{scene}:3: not UTF-8 text: byte 0xe9 at column 15" in capsys.readouterr().err


def test_the_train_error_starts_a_line_of_its_own_after_a_progress_bar(tmp_path, capsys):
    bad = tmp_path / "latin1.jsonl"
    bad.write_bytes('{"id": "caf\u00e9"}\n'.encode("latin-1"))
    assert main(["train", str(bad), "--out", str(tmp_path / "m")]) == 2
    err = capsys.readouterr().err
    assert "\ndrake-dcg train: error: " in err or err.startswith("drake-dcg train: error: ")


# -- 13: a lost Ray node ----------------------------------------------------------------------------
def test_a_lost_ray_node_says_what_happened_and_that_resume_continues(cases2, tmp_path, capsys, monkeypatch):
    """The worker layer raises what Ray raises when a node dies; the finished case is kept."""
    import ray.exceptions

    from drake_dcg.evaluation import runner

    real = runner.run_tasks

    def node_dies_after_one(fn, tasks, **kwargs):
        for k, outcome in enumerate(real(fn, tasks, **{**kwargs, "workers": 1, "ray": None})):
            if k == 1:
                raise ray.exceptions.NodeDiedError("node 10.0.0.7 was marked dead: missed too many heartbeats")
            yield outcome

    monkeypatch.setattr(runner, "run_tasks", node_dies_after_one)
    log, report = tmp_path / "run.jsonl", tmp_path / "report.json"
    rc = main(["eval", str(cases2), "--run", "--ray", "local", "--log", str(log), "--json", str(report), "-q"])
    err = capsys.readouterr().err
    assert rc == 6, err
    assert "NodeDiedError" in err and "node 10.0.0.7 was marked dead" in err
    assert f"after 1 of 2 cases" in err and f"--resume {log}" in err
    assert "Traceback" not in err and not report.exists()
    monkeypatch.undo()
    assert main(["eval", str(cases2), "--run", "--resume", str(log), "--json", str(report), "-q"]) == 0
    data = json.loads(report.read_text())
    assert data["n"] == 2 and data["cases_run"] == 1


class _StubRay:
    """Just enough of the ray module for _RayEngine.wait: Ray's own exception types."""

    def __init__(self, wait_error=None, get_error=None):
        import ray.exceptions

        self.exceptions = ray.exceptions
        self._wait_error, self._get_error = wait_error, get_error

    def wait(self, refs, num_returns=1, timeout=None):
        if self._wait_error is not None:
            raise self._wait_error
        return list(refs), []

    def get(self, ref):
        raise self._get_error


def _engine(stub):
    from drake_dcg.workers import _RayEngine

    engine = _RayEngine.__new__(_RayEngine)
    engine._ray, engine._refs, engine._pids = stub, {0: "ref-0"}, [4242]
    return engine


@pytest.mark.parametrize("name", ["NodeDiedError", "WorkerCrashedError", "ActorDiedError", "LocalRayletDiedError"])
def test_a_task_lost_with_its_ray_worker_or_node_is_retried_not_counted_as_its_failure(name):
    import ray.exceptions

    error = getattr(ray.exceptions, name)("node gone") if name == "NodeDiedError" else getattr(ray.exceptions, name)()
    events = _engine(_StubRay(get_error=error)).wait([0], timeout=0.1)
    assert len(events) == 1 and events[0][1] == "died" and name in events[0][2]


def test_ray_losing_its_own_raylet_ends_the_run_with_engine_lost():
    import ray.exceptions

    from drake_dcg.workers import EngineLost, engine_failure

    with pytest.raises(EngineLost, match="LocalRayletDiedError") as info:
        _engine(_StubRay(wait_error=ray.exceptions.LocalRayletDiedError())).wait([0], timeout=0.1)
    assert engine_failure(info.value) and engine_failure(ValueError("a task's own")) is None


def test_a_lost_worker_that_cannot_be_replaced_ends_the_run_with_engine_lost():
    from drake_dcg.workers import EngineLost, WorkerStartError, _Engine, _schedule

    class Dying(_Engine):
        slots = 1

        def submit(self, slot, index, task):
            pass

        def pid(self, slot):
            return 1

        def wait(self, busy, timeout):
            return [(busy[0], "died", "worker process 1 ended (exit code -9)")]

        def restart(self, slot):
            raise WorkerStartError("Ray workers keep dying while starting: node gone")

    with pytest.raises(EngineLost, match="none could replace it"):
        list(_schedule(Dying(), iter([(0, "task")]), retries=1, on_event=None))


SITECUSTOMIZE = '''
import os
if os.environ.get("DRAKE_DCG_EVAL_WATCHED"):  # the child process eval --run --ray runs the cases in
    from drake_dcg.evaluation import runner

    real = runner.run_tasks

    def dies_after_one(fn, tasks, **kwargs):
        for k, outcome in enumerate(real(fn, tasks, **{**kwargs, "workers": 1, "ray": None})):
            if k == 1:
                os._exit(1)  # what Ray's own code does to its driver when the node is lost
            yield outcome

    runner.run_tasks = dies_after_one
'''


def test_a_driver_ray_ends_outright_is_explained_by_the_cli_and_resume_continues(cases2, tmp_path):
    """Killing a local Ray's dashboard agent makes Ray end the driver with exit 1 and nothing on
    standard error ("connection to the plasma store is failed. Terminate the process"): no handler
    in that process runs. The CLI runs such a run in a child process and explains its end."""
    import os

    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(SITECUSTOMIZE)
    log = tmp_path / "run.jsonl"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(hook), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-m", "drake_dcg", "eval", str(cases2), "--run", "--ray", "local",
                           "--log", str(log), "-q"], env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 6, proc.stderr
    assert "the run ended abruptly (exit 1) while Ray ran its cases" in proc.stderr
    assert f"the 1 finished case(s) are in {log}; continue with --resume {log}" in proc.stderr
    assert len(_lines(log)) == 2
    # the user's next command, a new process (as the message says), without the dying hook
    resumed = subprocess.run([sys.executable, "-m", "drake_dcg", "eval", str(cases2), "--run", "--resume", str(log),
                              "-q"], capture_output=True, text=True, timeout=900)
    assert resumed.returncode == 0, resumed.stderr
    assert len(_lines(log)) == 3


def test_ground_json_that_cannot_be_written_exits_5_naming_the_file(capsys):
    """Second hunt: `ground --json /dev/full` exited 2 blaming standard output."""
    assert main(["ground", "go to the red box", "--json", "/dev/full", "-q"]) == 5
    err = capsys.readouterr().err
    assert "/dev/full" in err and "standard output" not in err and "Traceback" not in err
