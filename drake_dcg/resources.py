"""Find the data shipped with the package, and register `package://drake_dcg`.

Everything is located through the installed package (wheel or editable), never
the working directory. `DRAKE_DCG_RESOURCE_ROOT` may point at a checkout's top
folder to override (useful when developing data files).
"""
from __future__ import annotations

import functools
import os
from pathlib import Path

PACKAGE_NAME = "drake_dcg"


def _package_dir(subpackage: str) -> Path:
    override = os.environ.get("DRAKE_DCG_RESOURCE_ROOT")
    if override:
        top = {"drake_dcg.sdf": "sdf", "drake_dcg.models": "models"}.get(subpackage)
        if top:
            return Path(override) / top
    return _installed(subpackage)


@functools.lru_cache(maxsize=None)
def _installed(subpackage: str) -> Path:
    """Where an installed subpackage lives (asked once: importlib.resources takes ~0.1 ms a call,
    and the lexicon is looked up on every parse). A package in a folder (a wheel or editable
    install) is found by its import spec, without importing importlib.resources (a tenth of
    the lexicon's load); anything else (a zip) through importlib.resources."""
    import importlib.util

    spec = importlib.util.find_spec(subpackage)
    locations = list(spec.submodule_search_locations or ()) if spec is not None else []
    if len(locations) == 1 and Path(locations[0]).is_dir():
        return Path(locations[0])
    import importlib.resources

    return Path(str(importlib.resources.files(subpackage)))


def sdf_dir() -> Path:
    """Folder holding package.xml, robots/ and scenes/."""
    return _package_dir("drake_dcg.sdf")


def models_dir() -> Path:
    """Folder holding the shipped trained models."""
    return _package_dir("drake_dcg.models")


def data_dir() -> Path:
    """Folder holding the lexicon and other package data."""
    return _installed("drake_dcg.data")


def bench_cases_path() -> Path:
    """The cases the benchmarks time by default (a copy of the development cases and their
    scenes, shipped so `drake-dcg bench` works outside a checkout)."""
    return data_dir() / "bench" / "cases.jsonl"


def find_resource(relative: str) -> Path:
    """A file under sdf/ (e.g. 'robots/mobile_manipulator.sdf'); raises if missing."""
    path = sdf_dir() / relative
    if not path.exists():
        raise FileNotFoundError(f"drake_dcg resource not found: {relative} (looked in {sdf_dir()})")
    return path


def default_scene_path() -> Path:
    return find_resource("scenes/default.yaml")


def default_model_dir() -> Path:
    return models_dir() / "default"


def scene_path(name: str) -> Path:
    """A scene by file path, or by the name of a shipped scene ('kitchen', 'default.yaml')."""
    p = Path(name)
    if p.exists():
        return p
    for candidate in (name, f"{name}.yaml"):
        shipped = sdf_dir() / "scenes" / candidate
        if shipped.exists():
            return shipped
    return p  # let the loader report the missing file by its given name


def package_url(relative: str) -> str:
    return f"package://{PACKAGE_NAME}/{relative}"


def register_package(package_map) -> None:
    """Make `package://drake_dcg/...` resolve to the shipped sdf/ folder."""
    if not package_map.Contains(PACKAGE_NAME):
        package_map.AddPackageXml(str(sdf_dir() / "package.xml"))
