"""Saved models whose metadata inference cannot use (issue 14): each is refused at
load with the field named (exit 2 from the CLI), never loaded to ground to nothing
or to the wrong referent with exit 0."""
from __future__ import annotations

import hashlib
import io
import json
import shutil

import numpy as np
import pytest

from drake_dcg.cli import main
from drake_dcg.inference import load_model
from drake_dcg.factors import ModelFormatError
from drake_dcg.resources import default_model_dir


@pytest.fixture
def model(tmp_path):
    folder = tmp_path / "model"
    shutil.copytree(default_model_dir(), folder)
    return folder


def edit(folder, change):
    path = folder / "model.json"
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))


def _rename_template(doc):
    doc["templates"]["NP"][1] = doc["templates"]["NP"][1] + "_renamed"


def _integers(doc):
    doc["vocabulary"]["NP"] = list(range(len(doc["vocabulary"]["NP"])))


EDITS = {
    "kind_list": (lambda d: d.update(kind=["dcg"]), "'kind'"),
    "k_parses_0": (lambda d: d["hyperparameters"].update(k_parses=0), "'hyperparameters.k_parses'"),
    "beam_width_text": (lambda d: d["hyperparameters"].update(beam_width="4"), "'hyperparameters.beam_width'"),
    "renamed_template": (_rename_template, "'templates.NP'"),
    "vocabulary_of_integers": (_integers, "'vocabulary.NP'"),
    "empty_relation_space": (lambda d: d["space"].update(relation_parents={}), "'space.relation_parents'"),
    "windows_emptied": (lambda d: d["space"].update(windows=[]), "'space.windows'"),
    "unknown_parent": (lambda d: d["space"]["relation_parents"]["proximity"].append("elbow"), "'elbow'"),
    "unknown_region": (lambda d: d["space"]["region_relations"].append("inside"), "'inside'"),
}


@pytest.mark.parametrize("name", sorted(EDITS))
def test_damaged_metadata_is_refused_naming_the_field(model, capsys, name):
    change, field = EDITS[name]
    edit(model, change)
    with pytest.raises(ModelFormatError) as e:
        load_model(model)
    assert field in str(e.value) and "model.json" in str(e.value)
    assert main(["ground", "go to the red box", "--model", str(model), "-q"]) == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err


def test_integer_weights_are_refused(model, capsys):
    with np.load(model / "weights.npz") as z:
        arrays = {k: z[k] for k in z.files}
    arrays["W_NP"] = arrays["W_NP"].astype(np.int8)
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    (model / "weights.npz").write_bytes(buf.getvalue())
    edit(model, lambda d: d.update(weights_sha256=hashlib.sha256(buf.getvalue()).hexdigest()))
    assert main(["ground", "go to the red box", "--model", str(model), "-q"]) == 2
    err = capsys.readouterr().err
    assert "W_NP" in err and "int8" in err


def test_the_shipped_model_passes_the_checks(model):
    load_model(model)  # the fixture's copy, unchanged
