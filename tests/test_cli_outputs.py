"""Outputs of the command line (issue 14, Data loss): an output that names an input
(also through a symbolic or hard link) is refused before any work; every output is
written atomically, the JSON record first, and one that cannot be written costs none
of the others."""
from __future__ import annotations

import errno
import json
import os
import shutil

import pytest

from drake_dcg.cli import main
from drake_dcg.resources import default_model_dir, default_scene_path

RED_BOX_SET = [{"relation": "proximity", "parent": "base", "child": "red_box", "window": "terminal",
                "expression": "active"}]


def refused(capsys, argv, *words) -> str:
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, f"exit {rc}: {err}"
    assert "Traceback" not in err
    for w in words:
        assert w in err, f"{w!r} not in {err!r}"
    return err


@pytest.fixture
def files(tmp_path):
    scene = tmp_path / "scene.yaml"
    shutil.copy(default_scene_path(), scene)
    constraints = tmp_path / "set.json"
    constraints.write_text(json.dumps(RED_BOX_SET))
    cases = tmp_path / "cases.jsonl"
    cases.write_text(json.dumps({"id": "c1", "scene": "scene.yaml", "instruction": "go to the red box",
                                 "constraints": RED_BOX_SET}) + "\n")
    return {"scene": scene, "constraints": constraints, "cases": cases}


def _link(kind, target, tmp_path):
    if kind == "same":
        return target
    link = tmp_path / f"{kind}-{target.name}"
    (os.symlink if kind == "symlink" else os.link)(target, link)
    return link


@pytest.mark.parametrize("link", ["same", "symlink", "hardlink"])
@pytest.mark.parametrize("command", ["scene", "ground", "run-scene", "run-constraints", "eval", "eval-scene"])
def test_an_output_that_is_an_input_is_refused_before_any_work(files, tmp_path, capsys, command, link):
    s, c, k = str(files["scene"]), str(files["constraints"]), str(files["cases"])
    target = {"scene": files["scene"], "ground": files["scene"], "run-scene": files["scene"],
              "run-constraints": files["constraints"], "eval": files["cases"], "eval-scene": files["scene"]}[command]
    dest = str(_link(link, target, tmp_path))
    argv = {"scene": ["scene", s, "--json", dest],
            "ground": ["ground", "go to the red box", "--scene", s, "--json", dest],
            "run-scene": ["run", "go to the red box", "--scene", s, "--no-sim", "--json", dest],
            "run-constraints": ["run", "--constraints", c, "--scene", s, "--no-sim", "--json", dest],
            "eval": ["eval", k, "--json", dest],
            "eval-scene": ["eval", k, "--json", dest]}[command]
    before = {p: p.read_bytes() for p in files.values()}
    refused(capsys, argv, dest, "itself", "destroy")
    assert {p: p.read_bytes() for p in files.values()} == before


def test_an_output_into_the_model_folder_is_refused(tmp_path, capsys):
    model = tmp_path / "model"
    shutil.copytree(default_model_dir(), model)
    before = (model / "model.json").read_bytes()
    refused(capsys, ["ground", "go to the red box", "--model", str(model), "--json", str(model / "model.json")],
            "model file")
    assert (model / "model.json").read_bytes() == before


def test_a_shipped_scene_named_by_name_is_an_input_too(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    os.symlink(default_scene_path(), "mine.yaml")
    refused(capsys, ["scene", "default", "--json", "mine.yaml"], "scene file")


def test_two_outputs_on_one_file_are_refused(tmp_path, capsys):
    dest = str(tmp_path / "out.html")
    refused(capsys, ["run", "go to the red box", "--json", dest, "--html", dest], "--html", "--json")


def test_train_refuses_a_corpus_out_that_is_the_dev_cases(files, tmp_path, capsys):
    before = files["cases"].read_bytes()
    refused(capsys, ["train", "--out", str(tmp_path / "m"), "--corpus-out", str(files["cases"]),
                     "--dev-cases", str(files["cases"]), "-q"], "--corpus-out", "cases file")
    assert files["cases"].read_bytes() == before


def test_a_lexicon_file_is_an_input(tmp_path, capsys, monkeypatch):
    lex = tmp_path / "words.yaml"
    lex.write_text("format_version: 1\n")
    monkeypatch.setenv("DRAKE_DCG_LEXICON", str(lex))
    refused(capsys, ["scene", "--json", str(lex)], "lexicon file")
    assert lex.read_text() == "format_version: 1\n"


def test_json_written_through_a_symbolic_link_keeps_the_link(tmp_path, capsys):
    real = tmp_path / "real.json"
    real.write_text("{}")
    link = tmp_path / "link.json"
    os.symlink(real, link)
    assert main(["scene", "--json", str(link)]) == 0
    assert link.is_symlink() and json.loads(real.read_text())["scene"]["objects"]


def _disk_full_for(monkeypatch, suffix: str) -> None:
    """Writes of files ending in SUFFIX fail half-way with ENOSPC, as on a full disk."""
    import drake_dcg.jsonio as jsonio

    real = jsonio.os.fsync

    def fsync(fd):
        name = os.path.basename(os.readlink(f"/proc/self/fd/{fd}"))  # .plot.png.XXXXXX.tmp
        if name.endswith(".tmp") and f"{suffix}." in name:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd)

    monkeypatch.setattr(jsonio.os, "fsync", fsync)


@pytest.mark.slow
def test_a_plot_that_cannot_be_written_costs_neither_the_record_nor_a_partial_file(tmp_path, capsys,
                                                                                  monkeypatch):
    _disk_full_for(monkeypatch, ".png")
    record, plot = tmp_path / "run.json", tmp_path / "plot.png"
    rc = main(["run", "go to the red box", "--no-sim", "--json", str(record), "--plot", str(plot), "-q"])
    err = capsys.readouterr().err
    assert rc == 5, err
    assert json.loads(record.read_text())["plan"]["success"]  # the record is whole
    assert not plot.exists() and not list(tmp_path.glob(".*.tmp"))  # no half-written PNG, no temporary
    assert f"could not write --plot {plot}: No space left on device" in err and "bad input" not in err
    assert "Traceback" not in err


@pytest.mark.slow
def test_a_record_that_cannot_be_written_still_leaves_the_plot(tmp_path, capsys, monkeypatch):
    _disk_full_for(monkeypatch, ".json")
    record, plot = tmp_path / "run.json", tmp_path / "plot.png"
    rc = main(["run", "go to the red box", "--no-sim", "--json", str(record), "--plot", str(plot), "-q"])
    err = capsys.readouterr().err
    assert rc == 5 and f"could not write --json {record}" in err
    assert not record.exists() and plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_a_replay_that_cannot_be_written_is_written_after_the_record(tmp_path, capsys, monkeypatch):
    _disk_full_for(monkeypatch, ".html")
    record, replay = tmp_path / "run.json", tmp_path / "replay.html"
    rc = main(["run", "go to the green box", "--json", str(record), "--html", str(replay), "-q"])
    err = capsys.readouterr().err
    assert rc == 5 and f"could not write --html {replay}" in err
    assert json.loads(record.read_text())["satisfied"] is True and not replay.exists()
