"""Benchmarks find their data through the package (issue 14): `bench inference`
and `bench planning` default to cases shipped inside drake_dcg, so they work in
any working folder and from an installed wheel."""
from __future__ import annotations

import fnmatch
import tomllib
from pathlib import Path

import drake_dcg
from drake_dcg.cases import load_cases
from drake_dcg.resources import bench_cases_path, data_dir

PACKAGE = Path(drake_dcg.__file__).parent


def test_the_default_cases_are_package_data(monkeypatch, tmp_path):
    from drake_dcg.benchmarks import inference, planning

    monkeypatch.chdir(tmp_path)  # no tests/ folder here
    for path in (inference.CASES, planning.DEFAULT_CASES, bench_cases_path()):
        assert Path(path).is_absolute() and Path(path).is_relative_to(data_dir())
    assert len(load_cases(bench_cases_path())) >= 10  # and every scene they name is shipped beside them


def test_the_wheel_carries_them():
    patterns = tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["drake_dcg.data"]
    for f in (PACKAGE / "data" / "bench").rglob("*"):
        if f.is_file():
            rel = f.relative_to(PACKAGE / "data").as_posix()
            assert any(fnmatch.fnmatch(rel, p) for p in patterns), rel
