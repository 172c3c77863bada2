"""Accuracy (paper Tables II and III): exact-set accuracy of DCG, Hybrid and G3.

Table II: trained on corpus A's 96 training examples (4 scenes), scored on
those and on the 288 test examples (12 unseen scenes). Table III: trained on
corpus B's training split, scored on it and on the people-written dev cases. Corpus C (SPEC 9.8's
manipulation, no paper counterpart): trained on B + C, scored on C's held-out scenes.
"""
from __future__ import annotations

import random
import time
from pathlib import Path
from typing import Any

from drake_dcg.corpus.io import read_jsonl
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.training import evaluate_cases, evaluate_records, train
from drake_dcg.experiments.common import (corpus_path, dev_cases_path, model_available, pct, probe_case_files,
                                          pyplot, table, write_report)

# Paper numbers (percent): Table II (corpus A: train / test), Table III (corpus B: train / people's test).
PAPER_II = {"hybrid": (100.0, 88.54), "g3": (94.79, 75.69)}
# Table III's two rows; which row is which model is our reading of the paper (DCG first, G3 second).
PAPER_III = {"dcg": (90.91, 76.74), "g3": (81.81, 65.11)}
KINDS = ("dcg", "hybrid", "g3")
NAMES = {"dcg": "DCG", "hybrid": "Hybrid G3/DCG", "g3": "G3"}


def _subsample(records: list[dict[str, Any]], n: int | None, seed: int = 0) -> list[dict[str, Any]]:
    if n is None or len(records) <= n:
        return records
    return random.Random(seed).sample(records, n)


def run(out_dir: Path, *, quick: bool = False) -> Path:
    out_dir = Path(out_dir)
    data: dict[str, Any] = {"table_ii": {}, "table_iii": {}, "quick": quick}
    a_path = corpus_path("A", out_dir)
    a_recs = read_jsonl(a_path)
    a_train, a_test = split(a_recs, "train"), split(a_recs, "test")
    def score_a(model) -> dict[str, Any]:
        tr = evaluate_records(model, a_train, a_path)
        te = evaluate_records(model, _subsample(a_test, 96 if quick else None), a_path)
        return {"train": tr["accuracy"], "test": te["accuracy"], "n_train": tr["n"], "n_test": te["n"],
                "failed_test": [c["id"] for c in te["cases"] if not c["correct"]][:20]}

    data["table_ii"] = _per_kind(a_path, score_a)
    b_path = corpus_path("B", out_dir, n=60 if quick else None)
    b_recs = read_jsonl(b_path)
    b_train = split(b_recs, "train")
    dev = dev_cases_path()

    def score_b(model) -> dict[str, Any]:
        tr = evaluate_records(model, _subsample(b_train, 150 if quick else 600), b_path)
        dv = evaluate_cases(model, dev)
        return {"train": tr["accuracy"], "dev": dv["accuracy"], "n_train_scored": tr["n"], "n_dev": dv["n"],
                "probes": {f.name: evaluate_cases(model, f)["accuracy"] for f in probe_case_files()},
                "failed_dev": [c["id"] for c in dv["cases"] if not c["correct"]]}

    data["table_iii"] = _per_kind(b_path, score_b)
    data["table_c"] = _corpus_c(out_dir, b_path, quick)
    _plot(data, out_dir / "accuracy.png")
    return write_report(out_dir, "accuracy", "Accuracy (paper Tables II and III)", _markdown(data, len(b_train)),
                        data)


def joined_corpus(paths: list[Path], out: Path) -> Path:
    """One training file of several corpora (their lines one after the other), written once."""
    if not out.exists():
        from drake_dcg.jsonio import atomic_write

        atomic_write(out, lambda f: [f.write(Path(p).read_bytes()) for p in paths])
    return out


def corpus_c_scores(model, c_recs: list[dict[str, Any]], quick: bool) -> dict[str, Any]:
    """A model's exact-set accuracy on corpus C's held-out scenes (SPEC 9.7 refusal cases included,
    scored by their message) and on a sample of its training scenes."""
    import json
    import tempfile

    out: dict[str, Any] = {}
    for part, recs in (("train", _subsample(split(c_recs, "train"), 80 if quick else 400)),
                       ("test", split(c_recs, "test"))):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"c_{part}.jsonl"
            path.write_text("".join(json.dumps(r) + "\n" for r in recs), encoding="utf-8")
            rep = evaluate_cases(model, path)
        out[part], out[f"n_{part}"] = rep["accuracy"], rep["n"]
        if part == "test":
            out["failed_test"] = [c["id"] for c in rep["cases"] if not c["correct"]][:20]
    return out


def _corpus_c(out_dir: Path, b_path: Path, quick: bool) -> dict[str, Any]:
    """Corpus C (SPEC 9.8's manipulation): each kind trained on corpora B and C's training
    scenes, scored on C's held-out scenes (the manipulation stages are read by
    inference.manipulation_language around each kind's grounding of its phrases)."""
    c_path = corpus_path("C", out_dir, n=24 if quick else None)
    c_recs = read_jsonl(c_path, validate=False)
    joined = joined_corpus([b_path, c_path], c_path.with_name(f"{b_path.stem}+{c_path.stem}.jsonl"))
    return _per_kind(joined, lambda model: corpus_c_scores(model, c_recs, quick))


def _per_kind(corpus, score) -> dict[str, Any]:
    """Train each model kind on `corpus` and score it; a kind that fails is reported, not hidden."""
    out: dict[str, Any] = {}
    for kind in KINDS:
        why = model_available(kind)
        if why:
            out[kind] = {"error": why}
            continue
        t0 = time.perf_counter()
        try:
            entry = score(train(corpus, None, kind=kind, held_out=False))
        except Exception as e:  # report, do not hide: the table says what failed
            out[kind] = {"error": f"{type(e).__name__}: {e}"}
            continue
        out[kind] = {**entry, "seconds": round(time.perf_counter() - t0, 1)}
    return out


def _cell(d: dict, key: str) -> str:
    return pct(d.get(key)) if "error" not in d else "not run"


def _paper_table(results: dict[str, Any], paper: dict, second: str, second_headers: list[str]) -> str:
    """Train and `second` accuracy per model, each with the paper's figure beside it."""
    rows = []
    for kind in KINDS:
        d = results.get(kind, {})
        p = paper.get(kind)
        rows.append([NAMES[kind], _cell(d, "train"), f"{p[0]:.2f} %" if p else "-", _cell(d, second),
                     f"{p[1]:.2f} %" if p else "-"])
    return table(["model", "train (ours)", "train (paper)", *second_headers], rows)


def _markdown(data: dict[str, Any], n_b_train: int) -> str:
    t2 = _paper_table(data["table_ii"], PAPER_II, "test", ["test (ours)", "test (paper)"])
    t3 = _paper_table(data["table_iii"], PAPER_III, "dev",
                      ["people's instructions (ours)", "people's instructions (paper)"])
    probe_names = sorted({n for d in data["table_iii"].values() for n in d.get("probes", {})})
    if probe_names:
        prow = [[NAMES[k]] + [pct(data["table_iii"].get(k, {}).get("probes", {}).get(n)) for n in probe_names]
                for k in KINDS if "probes" in data["table_iii"].get(k, {})]
        t3 += ("\n\nThe same models on the maintainers' people-style probe sets (tests/data/cases, also never "
               "trained on; no paper counterpart):\n\n" + table(["model"] + probe_names, prow))
    tc = data.get("table_c") or {}
    t_c = table(["model", "corpus C train", "corpus C held-out scenes"],
                [[NAMES[k], _cell(tc.get(k, {}), "train"), _cell(tc.get(k, {}), "test")] for k in KINDS])
    n_c = next((d.get("n_test") for d in tc.values() if "n_test" in d), "?")
    errors = [f"- {NAMES[k]} ({t}): {d['error']}" for t in ("table_ii", "table_iii", "table_c")
              for k, d in data.get(t, {}).items() if "error" in d]
    notes = "\n".join(errors)
    quick = "\n\n_Quick run: subsampled test sets and a small corpus B; numbers are indicative only._" \
        if data["quick"] else ""
    worse = _worse(data)
    return f"""Exact-set accuracy: an instruction is correct when the grounded constraint set (implicit
collision constraints included) equals the annotated set.

**Table II** - trained on corpus A's 96 training examples (4 scenes x 8 templates x 3 instructions),
scored on them and on the 288 test examples of 12 unseen scenes.

{t2}

**Table III** - trained on corpus B's training split ({n_b_train} examples, unseen scenes held out),
train accuracy scored on a sample of it; "people's instructions" are the people-written dev cases
(tests/data/cases/freeform.jsonl, never trained on); there are 17 of them, so one case is 5.9 points.

{t3}

The paper's Table III numbers sit beside DCG (90.91 / 76.74) and G3 (81.81 / 65.11) as we read its
two rows.

**Corpus C** (SPEC 9.8's manipulation: picking up, putting, bringing, the refusals; no paper
counterpart) - each model trained on corpora B and C's training scenes, scored on a sample of C's
training lines and on C's {n_c} held-out lines (scenes never seen in training; a refusal case is
right when the instruction exits 2 with a message naming the expected word). The pick-up and put
stages are read by the rule layer around each model's grounding of the noun phrases and motions.

{t_c}
{worse}
{quick}
{notes}
"""


def _worse(data: dict[str, Any]) -> str:
    """Where ours is below the paper, and why."""
    lines = []
    for key, paper, cols in (("table_ii", PAPER_II, ("train", "test")), ("table_iii", PAPER_III, ("train", "dev"))):
        for kind, p in paper.items():
            d = data[key].get(kind, {})
            for j, col in enumerate(cols):
                if col in d and 100 * d[col] < p[j] - 1e-6:
                    lines.append(f"- {NAMES[kind]}, {'Table II' if key == 'table_ii' else 'Table III'} {col}: "
                                 f"{100 * d[col]:.2f} % against {p[j]:.2f} %.")
    if not lines:
        return "\nOurs is at or above every paper number here."
    return ("\nBelow the paper:\n" + "\n".join(lines) + "\n\nWhy (measured on corpus A's training split): G3's "
            "misses are 'away from X' and 'face X' groundings that pick another object. G3 scores whole "
            "candidate end poses; an end pose 2 m from the ball is usually also 2 m from the fridge, and "
            "a pose facing the fridge may face the couch behind it, so the trajectory features often "
            "cannot tell which object the phrase meant, and 96 examples do not teach the language "
            "weights to break the tie. What would fix it: features that tie a candidate to the object it "
            "was planned for (its constraint set crossed with the NP's grounding), or DCG's per-constraint "
            "factors, which is the paper's point.")


def _plot(data: dict[str, Any], out: Path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, key, cols, paper, title in (
            (axes[0], "table_ii", ("train", "test"), PAPER_II, "corpus A (Table II)"),
            (axes[1], "table_iii", ("train", "dev"), PAPER_III, "corpus B (Table III)")):
        labels, ours, theirs = [], [], []
        for kind in KINDS:
            d = data[key].get(kind, {})
            for j, col in enumerate(cols):
                labels.append(f"{NAMES[kind]}\n{col}")
                ours.append(100 * d[col] if col in d else 0.0)
                p = paper.get(kind)
                theirs.append(p[j] if p else 0.0)
        x = range(len(labels))
        ax.bar([i - 0.2 for i in x], ours, 0.4, label="ours")
        ax.bar([i + 0.2 for i in x], theirs, 0.4, label="paper")
        ax.set_xticks(list(x))
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_ylim(0, 105)
        ax.set_ylabel("accuracy [%]")
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
