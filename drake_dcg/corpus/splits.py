"""Train/test splits by scene, so test worlds are never seen in training.

Corpus A follows the paper: 96 training and 288 test examples (4 of the 16
scenes train). Other corpora hold out a fixed fraction of scenes, chosen by a
seeded hash of the scene index (stable whatever the corpus size).
"""
from __future__ import annotations

from typing import Any

from drake_dcg.corpus.generator import derive_seed

CORPUS_A_TRAIN_SCENES = 4  # 4 scenes x 8 templates x 3 instructions = 96


class SplitError(ValueError):
    """A split name or record that cannot be split."""


def scene_index(record: dict[str, Any]) -> int:
    meta = record.get("meta") or {}
    if "scene_index" not in meta:
        raise SplitError(f"example '{record.get('id')}': field 'meta.scene_index' is missing (not a generated corpus?)")
    return int(meta["scene_index"])


def is_test(record: dict[str, Any], *, test_fraction: float = 0.2, seed: int = 0) -> bool:
    meta = record.get("meta") or {}
    idx = scene_index(record)
    if meta.get("corpus") == "A":
        return idx >= CORPUS_A_TRAIN_SCENES
    u = (derive_seed("split", seed, idx) % 10_000) / 10_000
    return u < test_fraction


def split(records: list[dict[str, Any]], which: str = "train", *, test_fraction: float = 0.2,
          seed: int = 0) -> list[dict[str, Any]]:
    """The 'train', 'test' or 'all' part of a generated corpus."""
    if which == "all":
        return list(records)
    if which not in ("train", "test"):
        raise SplitError(f"unknown split '{which}' (known: train, test, all)")
    want_test = which == "test"
    return [r for r in records if is_test(r, test_fraction=test_fraction, seed=seed) == want_test]


def filter_robot(records: list[dict[str, Any]], robot: str | None = None, *,
                 exclude: str | None = None) -> list[dict[str, Any]]:
    """Examples of one robot, or all but one (the transfer experiment trains without youbot)."""
    out = []
    for r in records:
        rb = r["scene"].get("robot", "mobile_manipulator") if isinstance(r["scene"], dict) else None
        if robot is not None and rb != robot:
            continue
        if exclude is not None and rb == exclude:
            continue
        out.append(r)
    return out
