"""Fixtures the test modules share (their helpers that are not fixtures: tests/helpers.py)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from drake_dcg.inference import load_model
from drake_dcg.resources import default_model_dir


@pytest.fixture(scope="module")
def model():
    """The model the tests ground with: the shipped one, or the one DRAKE_DCG_TEST_MODEL names (a
    model a branch trained). Once per module, as each module loaded its own before."""
    return load_model(Path(os.environ.get("DRAKE_DCG_TEST_MODEL") or default_model_dir()))
