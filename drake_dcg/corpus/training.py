"""Train a grounding model on a corpus or a cases file and save it with its metadata.

The models themselves (DCG, HybridG3DCG, G3) belong to drake_dcg.inference;
this module reads the file (annotated corpus lines and plain SPEC section 7
cases alike: plain ones are learned from their sets by drake_dcg.inference.latent),
picks the split, fits, warns about what the data never showed, measures held-out accuracy (the test
split of the same corpus, unseen scenes) and optionally the dev cases, and
records where the model came from in `training.json` beside the model files.
"""
from __future__ import annotations

import hashlib
import importlib
import re
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from drake_dcg.corpus.io import load_examples, write_json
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


def read_numbered(path: Path, progress: bool = False) -> list[tuple[int, dict[str, Any]]]:
    """(line number, validated record) of every line of a corpus or cases file."""
    from drake_dcg.corpus.io import CorpusFormatError, validate_record
    from drake_dcg.jsonio import iter_json_lines

    lines = iter_json_lines(path, CorpusFormatError, "corpus file")
    if progress:
        with open(path, "rb") as f:
            total = sum(1 for _ in f)
        lines = _tqdm(lines, total, f"read {Path(path).name}", "line")
    out, asked = [], 0
    for n, d in lines:
        if is_question_or_refusal(d):  # no set to learn from (SPEC 9.7): the grounding asks or refuses
            asked += 1
            continue
        d = _dcg_labelled(d)
        out.append((n, d if is_alternatives(d) else validate_record(d, f"{path}:{n}")))
    if asked:
        import warnings

        warnings.warn(f"{path}: {asked} case(s) expecting a question or a refusal are not training examples; "
                      f"left out", stacklevel=2)
    return out


def _dcg_labelled(record: Any) -> Any:
    """SPEC 9.1's sides in a case, as the half-plane variables the DCG's factors learn."""
    from drake_dcg.inference.places import as_dcg_labels

    if not isinstance(record, dict):
        return record
    if isinstance(record.get("constraints"), list):
        record = dict(record, constraints=as_dcg_labels(record["constraints"]))
    if isinstance(record.get("alternatives"), list):
        record = dict(record, alternatives=[as_dcg_labels(a) if isinstance(a, list) else a
                                            for a in record["alternatives"]])
    return record


def is_question_or_refusal(record: Any) -> bool:
    """A SPEC 9.7 case whose answer is a question (`question`) or a refusal (`exit`: 2), not a set."""
    return isinstance(record, dict) and "constraints" not in record and "alternatives" not in record and (
        "question" in record or "exit" in record)


def is_alternatives(record: Any) -> bool:
    """A SPEC 8.3 case giving `alternatives` (several sets) instead of `constraints`."""
    return isinstance(record, dict) and "alternatives" in record and "constraints" not in record


def _tqdm(items, total, desc, unit="example"):
    """A progress bar on stderr with the time left (tqdm's estimate)."""
    from tqdm import tqdm

    return tqdm(items, total=total, desc=desc, unit=unit, leave=False, dynamic_ncols=True)


def _bar_fn(progress: bool):
    if not progress:
        return None
    return lambda items, desc: _tqdm(items, len(items) if hasattr(items, "__len__") else None, desc)


def is_plain(record: dict[str, Any]) -> bool:
    """A SPEC section 7 case without phrase annotations: its groundings are learned from its set."""
    return not record.get("phrases")


def strip_annotations(record: dict[str, Any]) -> dict[str, Any]:
    """The record as a plain case: no phrase annotations, no parse tree (sets-alone experiments)."""
    return {k: v for k, v in record.items() if k not in ("phrases", "tree")}


def has_split(records: list[dict[str, Any]]) -> bool:
    return all("scene_index" in (r.get("meta") or {}) for r in records)


def coverage_warnings(model, examples) -> list[str]:
    """What the training data never showed the model: phrase classes, verb meanings, relations.

    A model trained on too little data grounds the missing ones to nothing (e.g. trained on one
    example, "the green box fits no object"); say so at training time."""
    from drake_dcg.lexicon import VERB_MEANINGS
    from drake_dcg.symbols import RELATION_PARENTS, implicit_collision_constraints

    out = []
    names = {"NP": "noun phrase", "PP": "prepositional phrase", "VP": "verb phrase"}
    weights = getattr(model, "weights_", {})
    for kind, what in names.items():
        if kind in weights and not np.any(weights[kind]):
            out.append(f"no {what} ({kind}) had a training example: the model cannot ground one")
    vocab = getattr(model, "vocab_", {})
    if vocab.get("VP") is not None:
        seen = {f[2:] for f in vocab["VP"].to_list() if f.startswith("v=") and "&" not in f}
        missing = [m for m in VERB_MEANINGS if m not in seen]
        if missing:
            out.append(f"no example of the verb meaning(s) {', '.join(missing)}: grounding refuses "
                       f"instructions using them (exit 2 naming them)")
    if all(k in vocab for k in names):  # word classes, places, distances, negation, clauses (model_check)
        from drake_dcg.inference.model_check import meaning_features

        catalogue = meaning_features(model._lexicon())
        for kind, what in (("NP", "word class(es)"), ("PP", "place(s) and distance(s)"),
                           ("VP", "negation and clause(s)")):
            seen = set(vocab[kind].to_list())
            never = [w for f, w in catalogue[kind].items() if not f.startswith("v=")
                     and not (any(s.startswith(f[:-1]) for s in seen) if f.endswith("=*") else f in seen)]
            never = list(dict.fromkeys(re.sub(r' \("[^"]*"\)|\(\"[^)]*\)', "", w).strip() for w in never))
            if never:
                out.append(f"no example of the {what} {'; '.join(never)}: grounding refuses instructions "
                           f"using them (exit 2 naming them)")
    seen_rel = set()
    for ex in examples:
        touched = {c.child for c in ex.constraints if c.relation == "contact" and c.expression == "active"}
        implicit = set(implicit_collision_constraints(ex.scene.names, touched))
        seen_rel |= {c.relation for c in ex.constraints if c not in implicit}
    missing = [r for r in RELATION_PARENTS if r not in seen_rel]
    if missing:
        out.append(f"no example of the relation(s) {', '.join(missing)}: the model will never ground to them")
    return out


def train(corpus_path: str | Path, out_dir: str | Path | None = None, *, kind: str = "dcg", seed: int = 0,
          split: str = "train", test_fraction: float = 0.2, exclude_robot: str | None = None,
          held_out: bool = True, dev_cases: str | Path | None = None, model_kwargs: dict | None = None,
          progress: bool = False, extra_cases: tuple[str | Path, ...] = (), skip_unexplained: bool = False,
          sets_alone: bool = False, em_iterations: int = 8, limit: int | None = None,
          log: Callable[[str], None] | None = None):
    """Fit a `kind` model on the `split` part of a corpus; save it to `out_dir` (if given).

    Returns the fitted model. Lines without `phrases` (SPEC section 7 cases) are learned from
    their sets alone (drake_dcg.inference.latent, DCG only); `sets_alone` treats every line so
    (annotations and trees dropped). A plain line whose set no grounding of its parse gives raises
    TrainingError naming every such line, unless `skip_unexplained` (they are then left out and
    counted). `held_out` measures accuracy on the corpus's test split (scenes never seen in
    training; only for generated corpora, whose lines carry meta.scene_index); `dev_cases` also
    evaluates a SPEC section 7 cases file, `extra_cases` more such files. `limit` keeps the first
    N training lines (learning curves). `progress` shows bars on stderr with the time left (the
    CLI's default); notes and warnings (what the data never showed) go to `log`.
    All of it goes into `out_dir/training.json` and the model's metadata.
    """
    corpus_path = Path(corpus_path)
    say = log or (lambda _m: None)
    numbered = read_numbered(corpus_path, progress)
    from drake_dcg.inference.latent import Unexplained, UnexplainedError  # the grounding layer, when training

    refused = [Unexplained(str(r.get("id")), f"{corpus_path}:{n}", "it gives alternatives (several sets); training "
                           "learns from one set per case: list one of them as 'constraints', or drop the line")
               for n, r in numbered if is_alternatives(r)]
    records = [r for _, r in numbered if not is_alternatives(r)]
    line_of = {id(r): n for n, r in numbered}
    if not records:
        if refused and not skip_unexplained:
            raise TrainingError(str(UnexplainedError(refused)))
        raise TrainingError(f"{corpus_path}: no examples" + (" to train on" if refused else ""))
    effective_split = split
    if split != "all" and not has_split(records):
        if split == "test":
            raise TrainingError(f"{corpus_path}: not a generated corpus (no meta.scene_index): no test split")
        effective_split = "all"  # a hand-written cases file: train on every line, no held-out scenes
    train_recs = split_records(records, effective_split, test_fraction=test_fraction, seed=seed)
    if exclude_robot:
        train_recs = filter_robot(train_recs, exclude=exclude_robot)
    if limit is not None:
        train_recs = train_recs[: max(0, int(limit))]
    if not train_recs:
        raise TrainingError(f"{corpus_path}: the '{split}' split is empty")
    if sets_alone:
        # Every line as a plain case: stages, alternatives (learned from all their sets at once, or
        # from the first), stated distances, plurals, pronouns and conjunctions are learned from
        # the sets (drake_dcg.inference.latent)
        stripped = [strip_annotations(r) for r in train_recs]
        for r, s in zip(train_recs, stripped):
            line_of[id(s)] = line_of[id(r)]
        train_recs = stripped
    plain_recs = [r for r in train_recs if is_plain(r)]
    cls = model_class(kind)
    kwargs = dict(model_kwargs or {})
    model = cls(**kwargs)
    t0 = time.perf_counter()
    examples = load_examples(corpus_path, train_recs)
    if kind == "dcg":
        from drake_dcg.factors import digest_json
        from drake_dcg.inference.latent import fit_unaligned

        plain_ids = {id(r) for r in plain_recs}
        aligned = [e for r, e in zip(train_recs, examples) if id(r) not in plain_ids]
        plain = [(e, f"{corpus_path}:{line_of.get(id(r), '?')}") for r, e in zip(train_recs, examples)
                 if id(r) in plain_ids]
        try:
            report = fit_unaligned(model, aligned, plain, iterations=em_iterations, progress=_bar_fn(progress),
                                   log=say, strict=not skip_unexplained, unexplained=refused)
        except UnexplainedError as e:
            raise TrainingError(str(e)) from None
        model.n_examples_ = len(examples) - len(report.unexplained)
        model.unexplained_ = list(report.unexplained)  # with their reasons (experiments.coverage); not saved
        model.training_digest_ = digest_json([e.to_dict() for e in examples])
        model.fit_seconds_ = report.seconds
        method = report.to_dict()
        if report.unexplained:
            method["unexplained_ids"] = [u.id for u in report.unexplained]
            say(f"left out {len(report.unexplained)} unexplained case(s) (--skip-unexplained): "
                + "; ".join(u.message() for u in report.unexplained[:5])
                + (" ..." if len(report.unexplained) > 5 else ""))
    else:
        if refused and not skip_unexplained:
            raise TrainingError(str(UnexplainedError(refused)))
        if plain_recs:
            raise TrainingError(f"{corpus_path}:{line_of.get(id(plain_recs[0]), '?')}: a line without phrase "
                                f"annotations ({len(plain_recs)} in all) is learned from its set alone, which "
                                f"only the dcg kind does (use --kind dcg)")
        model.fit(examples)
        method = {"method": "aligned", "aligned": len(examples), "unaligned": 0}
    fit_s = time.perf_counter() - t0
    warnings = coverage_warnings(model, examples)
    for w in warnings:
        say(f"warning: {w}")
    method["warnings"] = warnings
    model.training_method_ = method
    meta0 = records[0].get("meta") or {}
    info: dict[str, Any] = {
        "kind": kind, "corpus": corpus_path.name, "corpus_sha256": file_digest(corpus_path),
        "corpus_name": meta0.get("corpus"), "corpus_seed": meta0.get("corpus_seed"),
        "corpus_examples": len(records),
        "regenerate": (f"drake_dcg.corpus.generate({meta0.get('corpus')!r}, out, seed={meta0.get('corpus_seed')})"
                       if meta0.get("corpus") else None),
        "split": effective_split, "test_fraction": test_fraction, "seed": seed, "exclude_robot": exclude_robot,
        "n_train": len(train_recs), "fit_s": round(fit_s, 3), "model_kwargs": kwargs,
        "training": method, "sets_alone": sets_alone, "limit": limit,
    }
    say(f"fitted in {fit_s:.1f} s")
    if held_out and effective_split == "train":
        test_recs = split_records(records, "test", test_fraction=test_fraction, seed=seed)
        if test_recs:
            say(f"scoring {len(test_recs)} held-out examples (scenes never seen in training)")
            rep = evaluate_records(model, test_recs, corpus_path)
            info["held_out"] = {"n": rep.get("n"), "correct": rep.get("correct"), "accuracy": rep.get("accuracy")}
    if dev_cases is not None:
        info["dev_cases"] = _case_summary(model, dev_cases)
    for extra in extra_cases:
        info.setdefault("extra_cases", []).append(_case_summary(model, extra))
    model.training_info_ = info
    if out_dir is not None:
        from drake_dcg.jsonio import atomic_folder

        held = info.get("held_out", {}).get("accuracy")
        # The whole folder at once: a full disk or a file-size limit leaves the old model loadable
        # (WriteError names the file), never a cut model.json beside new weights (issue 23 item 8).
        with atomic_folder(out_dir) as folder:
            try:
                model.save(folder, held_out_score=held)
            except TypeError:  # a model whose save takes no score
                model.save(folder)
            write_json(folder / TRAINING_FILE, info)
    return model


def _case_summary(model, path: str | Path) -> dict[str, Any]:
    rep = evaluate_cases(model, path)
    return {"file": Path(path).name, "n": rep.get("n"), "correct": rep.get("correct"),
            "accuracy": rep.get("accuracy"),
            "failed": [c.get("id") for c in rep.get("cases", []) if not c.get("correct")]}


DEFAULT_CORPORA = ("A", "B", "C")  # the shipped model's corpora (C: SPEC 9.8's manipulation, issue 20)


def build_default_model(out_dir: str | Path, *, corpus_out: str | Path | None = None, seed: int = 0,
                        workers: int = 2, dev_cases: str | Path | None = None, progress: bool = True,
                        extra_cases: tuple[str | Path, ...] = (), log: Callable[[str], None] | None = None):
    """Rebuild the shipped default model: corpora A + B + C (seed) -> DCG -> out_dir (models/default).

    The corpora are generated from `seed` and written one after the other to `corpus_out`
    (default: beside the model's parent, not shipped); training.json records each corpus's
    digest and line count and the held-out accuracy per corpus (each corpus's scenes never seen
    in training; corpus C's refusal cases included, as SPEC 9.7 cases).
    """
    from drake_dcg.corpus.generator import generate
    from drake_dcg.corpus.io import read_jsonl

    out_dir = Path(out_dir)
    corpus_out = Path(corpus_out) if corpus_out else out_dir.parent / ".corpus_abc.jsonl"
    parts, sources = [], []
    for name in DEFAULT_CORPORA:
        part = corpus_out.with_name(f"{corpus_out.name}.{name}.part")
        generate(name, part, seed=seed, workers=workers, progress=progress)
        parts.append(part)
        sources.append({"corpus": name, "seed": seed, "sha256": file_digest(part),
                        "lines": sum(1 for _ in open(part, "rb")),
                        "regenerate": f"drake_dcg.corpus.generate({name!r}, out, seed={seed})"})
    from drake_dcg.jsonio import atomic_write

    atomic_write(corpus_out, lambda f: [f.write(p.read_bytes()) for p in parts])
    for p in parts:
        p.unlink()
    import warnings

    with warnings.catch_warnings():  # corpus C's refusal cases are scored below, not trained on
        warnings.simplefilter("ignore")
        model = train(corpus_out, out_dir, kind="dcg", seed=seed, dev_cases=dev_cases, extra_cases=extra_cases,
                      progress=progress, log=log)
    records = read_jsonl(corpus_out, validate=False)
    by_corpus = held_out_by_corpus(model, records, corpus_out, seed=seed)
    info = dict(model.training_info_, corpora=sources, held_out_by_corpus=by_corpus)
    model.training_info_ = info
    write_json(out_dir / TRAINING_FILE, info)
    return model


def held_out_by_corpus(model, records: list[dict[str, Any]], corpus_path: str | Path, *, seed: int = 0,
                       test_fraction: float = 0.2) -> dict[str, Any]:
    """Exact-set accuracy of `model` on each corpus's held-out scenes, refusal cases included."""
    import json
    import tempfile

    out: dict[str, Any] = {}
    names = sorted({(r.get("meta") or {}).get("corpus") for r in records} - {None})
    for name in names:
        test = split_records([r for r in records if (r.get("meta") or {}).get("corpus") == name], "test",
                             test_fraction=test_fraction, seed=seed)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"held_out_{name}.jsonl"
            path.write_text("".join(json.dumps(r) + "\n" for r in test), encoding="utf-8")
            rep = evaluate_cases(model, path)
        out[name] = {"n": rep.get("n"), "correct": rep.get("correct"), "accuracy": rep.get("accuracy"),
                     "failed": [c.get("id") for c in rep.get("cases", []) if not c.get("correct")]}
    return out
