"""Train a grounding model on a generated corpus and save it with its metadata.

The models themselves (DCG, HybridG3DCG, G3) belong to drake_dcg.inference;
this module picks the split, fits, measures held-out accuracy (the test
split of the same corpus, unseen scenes) and optionally the dev cases, and
records where the model came from in `training.json` beside the model files.
"""
from __future__ import annotations

import hashlib
import importlib
import time
from pathlib import Path
from typing import Any

from drake_dcg.corpus.io import load_examples, read_jsonl, write_json
from drake_dcg.corpus.splits import filter_robot, split as split_records

# kind -> (module, class) in the grounding layer
MODEL_KINDS = {
    "dcg": ("drake_dcg.inference.dcg", "DCG"),
    "hybrid": ("drake_dcg.inference.hybrid", "HybridG3DCG"),
    "g3": ("drake_dcg.inference.g3", "G3"),
}
TRAINING_FILE = "training.json"


class TrainingError(ValueError):
    """A training request that cannot be honoured (unknown kind, empty split)."""


def model_class(kind: str):
    if kind not in MODEL_KINDS:
        raise TrainingError(f"unknown model kind '{kind}' (known: {', '.join(MODEL_KINDS)})")
    module, name = MODEL_KINDS[kind]
    inference = importlib.import_module("drake_dcg.inference")
    if hasattr(inference, name):
        return getattr(inference, name)
    return getattr(importlib.import_module(module), name)


def _evaluate(model, cases) -> dict[str, Any]:
    from drake_dcg.inference.evaluate import evaluate

    return as_report(evaluate(model, cases))


def evaluate_records(model, records: list[dict[str, Any]], corpus_path: str | Path = ".") -> dict[str, Any]:
    """Exact-set accuracy of `model` on corpus records (SPEC eval JSON shape)."""
    return _evaluate(model, load_examples(Path(corpus_path), records))


def evaluate_cases(model, cases_path: str | Path) -> dict[str, Any]:
    """Exact-set accuracy on a SPEC section 7 cases file."""
    from drake_dcg.cases import load_cases

    return _evaluate(model, load_cases(cases_path))


def as_report(result: Any) -> dict[str, Any]:
    """The SPEC `eval --json` shape from whatever evaluate returns (a dict or an object)."""
    if isinstance(result, dict):
        return result
    if hasattr(result, "to_dict"):
        return result.to_dict()
    return {k: getattr(result, k) for k in ("accuracy", "n", "correct", "cases") if hasattr(result, k)}


def file_digest(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def train(corpus_path: str | Path, out_dir: str | Path | None = None, *, kind: str = "dcg", seed: int = 0,
          split: str = "train", test_fraction: float = 0.2, exclude_robot: str | None = None,
          held_out: bool = True, dev_cases: str | Path | None = None, model_kwargs: dict | None = None,
          progress: bool = True, extra_cases: tuple[str | Path, ...] = ()):
    """Fit a `kind` model on the `split` part of a corpus; save it to `out_dir` (if given).

    Returns the fitted model. `held_out` measures accuracy on the corpus's
    test split (scenes never seen in training); `dev_cases` also evaluates a
    SPEC section 7 cases file, `extra_cases` more such files. All go into `out_dir/training.json`.
    """
    corpus_path = Path(corpus_path)
    records = read_jsonl(corpus_path)
    train_recs = split_records(records, split, test_fraction=test_fraction, seed=seed)
    if exclude_robot:
        train_recs = filter_robot(train_recs, exclude=exclude_robot)
    if not train_recs:
        raise TrainingError(f"{corpus_path}: the '{split}' split is empty")
    examples = load_examples(corpus_path, train_recs)
    cls = model_class(kind)
    kwargs = dict(model_kwargs or {})
    model = cls(**kwargs)
    t0 = time.perf_counter()
    model.fit(examples)
    fit_s = time.perf_counter() - t0
    meta0 = records[0].get("meta") or {}
    info: dict[str, Any] = {
        "kind": kind, "corpus": corpus_path.name, "corpus_sha256": file_digest(corpus_path),
        "corpus_name": meta0.get("corpus"), "corpus_seed": meta0.get("corpus_seed"),
        "corpus_examples": len(records),
        "regenerate": (f"drake_dcg.corpus.generate({meta0.get('corpus')!r}, out, seed={meta0.get('corpus_seed')})"
                       if meta0.get("corpus") else None),
        "split": split, "test_fraction": test_fraction, "seed": seed, "exclude_robot": exclude_robot,
        "n_train": len(train_recs), "fit_s": round(fit_s, 3), "model_kwargs": kwargs,
    }
    if held_out and split == "train":
        test_recs = split_records(records, "test", test_fraction=test_fraction, seed=seed)
        if test_recs:
            rep = evaluate_records(model, test_recs, corpus_path)
            info["held_out"] = {"n": rep.get("n"), "correct": rep.get("correct"), "accuracy": rep.get("accuracy")}
    if dev_cases is not None:
        rep = evaluate_cases(model, dev_cases)
        info["dev_cases"] = {"file": Path(dev_cases).name, "n": rep.get("n"), "correct": rep.get("correct"),
                             "accuracy": rep.get("accuracy"),
                             "failed": [c.get("id") for c in rep.get("cases", []) if not c.get("correct")]}
    for extra in extra_cases:
        rep = evaluate_cases(model, extra)
        info.setdefault("extra_cases", []).append(
            {"file": Path(extra).name, "n": rep.get("n"), "correct": rep.get("correct"),
             "accuracy": rep.get("accuracy"),
             "failed": [c.get("id") for c in rep.get("cases", []) if not c.get("correct")]})
    model.training_info_ = info
    if out_dir is not None:
        out_dir = Path(out_dir)
        held = info.get("held_out", {}).get("accuracy")
        try:
            model.save(out_dir, held_out_score=held)
        except TypeError:  # a model whose save takes no score
            model.save(out_dir)
        write_json(out_dir / TRAINING_FILE, info)
    return model


def build_default_model(out_dir: str | Path, *, corpus_out: str | Path | None = None, seed: int = 0,
                        workers: int = 2, dev_cases: str | Path | None = None, progress: bool = True,
                        extra_cases: tuple[str | Path, ...] = ()):
    """Rebuild the shipped default model: corpus B (seed) -> DCG -> out_dir (models/default).

    The corpus is written to `corpus_out` (default: beside the model's parent, not shipped).
    """
    from drake_dcg.corpus.generator import generate

    out_dir = Path(out_dir)
    corpus_out = Path(corpus_out) if corpus_out else out_dir.parent / ".corpus_b.jsonl"
    path = generate("B", corpus_out, seed=seed, workers=workers, progress=progress)
    return train(path, out_dir, kind="dcg", seed=seed, dev_cases=dev_cases, extra_cases=extra_cases)
