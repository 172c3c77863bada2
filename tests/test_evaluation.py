"""End-to-end evaluation (drake_dcg.evaluation): verdicts by SPEC 4 and 8.3, the same on every
engine, a log that survives interruption and resumes without redoing cases, a killed worker."""
import json
import os
import signal
import sys
from pathlib import Path

import pytest

from drake_dcg.evaluation.judge import grounded_sets, grounding_correct
from drake_dcg.evaluation.log import LogError
from drake_dcg.evaluation.runner import Interrupted, RunSettings, run_eval, verdicts
from drake_dcg.symbols import Constraint

DATA = Path(__file__).parent / "data" / "cases"
SCENE = str((DATA / "scenes" / "f_warehouse.yaml").resolve())
OBJECTS = ("red_box", "blue_crate", "green_box", "yellow_chair")


def _set(*explicit):
    return [c.to_dict() for c in explicit] + [Constraint("contact", "robot", n, "path", "inverted").to_dict()
                                             for n in OBJECTS]


GREEN = _set(Constraint("proximity", "base", "green_box"))
RED = _set(Constraint("proximity", "base", "red_box"))
AWAY = _set(Constraint("proximity", "base", "yellow_chair", "terminal", "inverted"))
CASES = [
    {"id": "green", "scene": SCENE, "instruction": "go to the green box", "constraints": GREEN},
    {"id": "unknown-word", "scene": SCENE, "instruction": "go to the zorbly box", "constraints": GREEN},
    {"id": "alternatives", "scene": SCENE, "instruction": "go to the green box", "alternatives": [RED, GREEN]},
    {"id": "away", "scene": SCENE, "instruction": "drive away from the yellow chair", "constraints": AWAY},
]
# (id, exit code, grounding exactly right, motion satisfies an expected set, which one, worker error)
EXPECTED = [("green", 0, True, True, 0, None), ("unknown-word", 2, False, False, None, None),
            ("alternatives", 0, False, True, 1, None), ("away", 0, True, True, 0, None)]


@pytest.fixture(scope="module")
def cases_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cases") / "tiny.jsonl"
    path.write_text("".join(json.dumps(c) + "\n" for c in CASES))
    return path


@pytest.fixture(scope="module")
def serial(cases_file):
    return run_eval(cases_file, progress=False)


@pytest.mark.slow
def test_each_case_is_judged_against_its_expected_sets(serial):
    assert verdicts(serial) == EXPECTED
    by_id = {c["id"]: c for c in serial["cases"]}
    assert "zorbly" in by_id["unknown-word"]["failure"]
    assert by_id["alternatives"]["predicted"] is not None  # a wrong grounding shows what it was
    green = by_id["green"]
    assert set(green["times"]) == {"ground_s", "solve_s", "sim_s", "judge_s", "total_s"}
    assert green["stages"][0]["stage"] == 1 and green["stages"][0]["motion_s"] > 0
    assert serial["n"] == 4 and serial["correct"] == 2 and serial["accuracy"] == 0.5
    assert serial["satisfied"] == 3 and serial["success_rate"] == 0.75
    assert serial["exit_codes"] == {"0": 3, "2": 1}
    assert serial["times"]["total_s"]["median"] <= serial["times"]["total_s"]["p90"]


@pytest.mark.slow
def test_two_local_workers_give_the_same_verdicts_in_input_order(cases_file, serial):
    report = run_eval(cases_file, settings=RunSettings(workers=2), progress=False)
    assert verdicts(report) == verdicts(serial)
    assert [c["index"] for c in report["cases"]] == [0, 1, 2, 3]


@pytest.mark.slow
def test_a_worker_killed_mid_case_costs_nothing_but_a_retry(cases_file, serial, tmp_path):
    killed = []

    def kill_once(kind, index, pid):
        if kind == "start" and index == 2 and not killed:
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)

    log = tmp_path / "run.jsonl"
    report = run_eval(cases_file, settings=RunSettings(workers=2), log=log, progress=False, on_event=kill_once)
    assert killed
    assert verdicts(report) == verdicts(serial)
    assert report["cases"][2]["attempts"] == 2
    assert len(log.read_text().splitlines()) == 1 + 4


@pytest.mark.slow
def test_ray_with_two_cpus_matches_and_survives_a_killed_worker(cases_file, serial):
    import ray  # a test dependency: the [test] extra installs it
    from drake_dcg.workers import start_ray, stop_ray

    killed = []

    def kill_once(kind, index, pid):
        if kind == "start" and index == 1 and not killed:
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)

    start_ray("local", 2)
    try:
        report = run_eval(cases_file, settings=RunSettings(workers=2, ray="local"), progress=False,
                          on_event=kill_once)
    finally:
        stop_ray()
    assert not ray.is_initialized()
    assert killed
    assert verdicts(report) == verdicts(serial)
    assert report["cases"][1]["attempts"] == 2


@pytest.mark.slow
def test_interrupted_run_leaves_whole_lines_and_resume_does_only_the_rest(cases_file, serial, tmp_path):
    log = tmp_path / "run.jsonl"

    def stop_after_two(rec):
        if rec["index"] == 1:
            raise KeyboardInterrupt

    with pytest.raises(Interrupted, match=r"after 2 of 4 cases.*--resume"):
        run_eval(cases_file, log=log, progress=False, on_result=stop_after_two)
    lines = log.read_text().splitlines()
    assert len(lines) == 3 and all(json.loads(line) for line in lines)
    with open(log, "a") as f:  # a torn last line, as a killed driver may leave
        f.write('{"index": 2, "id": "altern')
    started = []
    report = run_eval(cases_file, resume=log, progress=False,
                      on_event=lambda kind, index, pid: started.append(index))
    assert started == [2, 3]
    assert verdicts(report) == verdicts(serial)
    assert [json.loads(line)["index"] for line in log.read_text().splitlines()[1:]] == [0, 1, 2, 3]


def test_a_log_is_never_replaced_and_resumes_only_its_own_run(cases_file, tmp_path):
    log = tmp_path / "old.jsonl"
    log.write_text("{}\n")
    with pytest.raises(LogError, match="exists already.*--resume"):
        run_eval(cases_file, log=log, progress=False)
    assert log.read_text() == "{}\n"
    with pytest.raises(LogError, match="not a drake-dcg eval log"):
        run_eval(cases_file, resume=log, progress=False)
    other = tmp_path / "other.jsonl"
    other.write_text(json.dumps(CASES[0]) + "\n")
    from drake_dcg.evaluation.log import RunLog, file_digest, make_header

    RunLog.create(tmp_path / "mine.jsonl", make_header(other, file_digest(other), "m", "x", 1))
    with pytest.raises(LogError, match="another cases file"):
        run_eval(cases_file, resume=tmp_path / "mine.jsonl", progress=False)


@pytest.mark.slow
def test_sigterm_stops_a_run_like_ctrl_c(cases_file, tmp_path):
    log = tmp_path / "run.jsonl"

    def terminate(rec):
        os.kill(os.getpid(), signal.SIGTERM)

    previous = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Interrupted, match="after 1 of 4 cases"):
        run_eval(cases_file, log=log, progress=False, on_result=terminate)
    assert signal.getsignal(signal.SIGTERM) is previous  # the run's handler is gone again
    assert len(log.read_text().splitlines()) == 2


def test_resume_refuses_a_log_whose_scene_files_changed(tmp_path):
    from drake_dcg.evaluation.case_run import ModelSpec
    from drake_dcg.evaluation.log import RunLog, file_digest, make_header
    from drake_dcg.resources import default_model_dir

    (tmp_path / "room.yaml").write_text(Path(SCENE).read_text())
    cases = tmp_path / "c.jsonl"
    cases.write_text(json.dumps(dict(CASES[0], scene="room.yaml")) + "\n")
    model = ModelSpec.from_folder(default_model_dir())
    RunLog.create(tmp_path / "log.jsonl", make_header(cases, file_digest(cases), model.name, model.digest, 1,
                                                      "digest-of-other-scenes"))
    with pytest.raises(LogError, match="another set of scene files"):
        run_eval(cases, resume=tmp_path / "log.jsonl", progress=False)


def test_bad_case_lines_fail_before_any_work(tmp_path):
    from drake_dcg.cases import CaseFormatError

    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps(CASES[0]) + "\n" + '{"id": "x", "scene": "%s", "instruction": "go"}\n' % SCENE)
    started = []
    with pytest.raises(CaseFormatError, match=r"bad.jsonl:2: field 'constraints' is missing"):
        run_eval(bad, progress=False, log=tmp_path / "log.jsonl", on_event=lambda *a: started.append(a))
    assert not started and not (tmp_path / "log.jsonl").exists()


# -- the judge's alternatives (SPEC 8.3) ------------------------------------------------------

def test_alternatives_compare_as_a_set_of_sets():
    a = [Constraint("proximity", "base", "red_box")]
    b = [Constraint("proximity", "base", "green_box")]
    assert grounding_correct([a, b], [b, a])
    assert not grounding_correct([a], [a, b])
    assert grounding_correct([a + a], [a])  # sets, not lists


def test_grounded_sets_read_alternatives_when_the_grounding_has_them():
    class Plain:
        constraints = ((Constraint("proximity", "base", "red_box"), 0.9),)

    class WithAlternatives(Plain):
        alternatives = [[(Constraint("proximity", "base", "red_box"), 0.9)],
                        [Constraint("proximity", "base", "green_box")]]

    assert grounded_sets(Plain()) == [(Constraint("proximity", "base", "red_box"),)]
    assert [s[0].child for s in grounded_sets(WithAlternatives())] == ["red_box", "green_box"]


def test_cases_with_alternatives_load(cases_file):
    from drake_dcg.cases import load_cases

    cases = load_cases(cases_file)
    assert [len(c.alternatives) for c in cases] == [1, 1, 2, 1]
    assert all(c.constraints == c.alternatives[0] for c in cases)
    assert cases[2].alternatives[1][0] == Constraint("proximity", "base", "green_box")


# -- the end-to-end experiment ------------------------------------------------------------------

@pytest.mark.slow
def test_endtoend_experiment_tables_every_case_file(cases_file, tmp_path, monkeypatch):
    from drake_dcg.experiments import endtoend, run

    monkeypatch.setattr(endtoend, "end_to_end_case_files", lambda: [cases_file])
    md = run("endtoend", tmp_path, quick=True, workers=1).read_text()
    assert "| cases | grounding accuracy | end-to-end success |" in md
    assert "| 3 | 33.33 % | 66.67 % | 0: 2, 2: 1 |" in md  # the quick run: the first 3 cases
    assert "unknown-word (exit 2)" in md
    data = json.loads((tmp_path / "endtoend.json").read_text())
    assert data["total"]["n"] == 3 and data["total"]["satisfied"] == 2
    assert not (tmp_path / "endtoend_logs").exists()  # logs go once every file is done


def test_a_staged_expected_set_against_an_unstaged_motion_is_a_failure_not_a_crash():
    import numpy as np

    from drake_dcg.evaluation.judge import judge_motion
    from drake_dcg.execution import Recording
    from drake_dcg.scene.schema import load_scene

    scene = load_scene(SCENE)
    still = np.zeros((2, 3))
    rec = Recording(t=np.array([0.0, 1.0]), base=still, gripper=np.array([[0.3, 0, 0.9]] * 2),
                    objects={o.name: np.array([o.pose, o.pose]) for o in scene.objects})
    staged = [Constraint("proximity", "base", "red_box", stage=1), Constraint("proximity", "base", "green_box", stage=2)]
    verdict = judge_motion(rec, [staged], scene)
    assert not verdict.satisfied and "stage ends" in verdict.violations[0]


def test_a_cache_written_beside_the_model_does_not_change_its_digest(tmp_path):
    """The first command on a fresh checkout writes models/default/.cache; a log begun before it
    must still resume with the same model (CI found this)."""
    import shutil
    from drake_dcg.evaluation.case_run import ModelSpec
    from drake_dcg.resources import default_model_dir

    folder = tmp_path / "model"
    shutil.copytree(default_model_dir(), folder, ignore=shutil.ignore_patterns(".cache", "__pycache__"))
    before = ModelSpec.from_folder(folder)
    (folder / ".cache").mkdir()
    (folder / ".cache" / "grammar.json").write_text("{}")
    after = ModelSpec.from_folder(folder)
    assert after.digest == before.digest and after.files == before.files
    (folder / "weights.note").write_text("a real change")
    assert ModelSpec.from_folder(folder).digest != before.digest
