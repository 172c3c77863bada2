"""Learning from sets alone (SPEC 8.5): accuracy against the number of training examples.

For N in (50, 100, 300, 1000, all) examples of corpus B's training split (a
seeded sample, the same N for both), a DCG is trained twice: on the phrase
annotations (aligned) and on the constraint sets alone (every annotation and
parse tree removed; hard EM, drake_dcg.inference.latent). Both are scored on
corpus B's held-out scenes and on the people-written dev cases (evaluation
only, never training data); the models trained on all of it also on the probe sets. The paper's Table II setting (corpus A: 96
training examples, 288 test examples in unseen scenes) is repeated with sets
alone too. Targets (issue 12): trained on all of corpus B with sets alone,
within 2 points of aligned on the dev cases and at least 95 % held out.
"""
from __future__ import annotations

import random
import tempfile
import time
from pathlib import Path
from typing import Any

from drake_dcg.corpus.io import read_jsonl, write_jsonl
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.training import evaluate_cases, evaluate_records, train
from drake_dcg.experiments.common import (corpus_path, dev_cases_path, pct, probe_case_files, pyplot, table,
                                          write_report)

SIZES = (50, 100, 300, 1000, None)  # None: the whole training split
QUICK_SIZES = (50, None)
METHODS = (("aligned", False), ("sets alone", True))


def sample(records: list[dict[str, Any]], n: int | None, seed: int = 0) -> list[dict[str, Any]]:
    """n records in corpus order, chosen by a seeded draw (so small sizes still span the templates)."""
    if n is None or n >= len(records):
        return list(records)
    keep = set(random.Random(seed).sample(range(len(records)), n))
    return [r for i, r in enumerate(records) if i in keep]


def _fit(records, sets_alone: bool, tmp: Path):
    path = write_jsonl(tmp / f"train_{len(records)}_{int(sets_alone)}.jsonl", records)
    t0 = time.perf_counter()
    # Sets alone: an example no grounding of its parse explains is left out and counted (the
    # table's "unexplained" column), as `drake-dcg train --skip-unexplained` does, so one corpus line
    # the grammar cannot explain does not stop the whole curve.
    model = train(path, None, split="all", held_out=False, sets_alone=sets_alone, skip_unexplained=sets_alone,
                  progress=False)
    return model, time.perf_counter() - t0


def _score(model, test, corpus, dev, probes) -> dict[str, Any]:
    te = evaluate_records(model, test, corpus)
    dv = evaluate_cases(model, dev)
    return {"held_out": te["accuracy"], "n_held_out": te["n"], "dev": dv["accuracy"], "n_dev": dv["n"],
            "failed_dev": [c["id"] for c in dv["cases"] if not c["correct"]],
            "probes": {f.name: evaluate_cases(model, f)["accuracy"] for f in probes}}


def run(out_dir: Path, *, quick: bool = False) -> Path:
    out_dir = Path(out_dir)
    b_path = corpus_path("B", out_dir, n=60 if quick else None)
    recs = read_jsonl(b_path)
    b_train, b_test = split(recs, "train"), split(recs, "test")
    if quick:
        b_test = sample(b_test, 120)
    dev = dev_cases_path()
    probes = [] if quick else probe_case_files()
    data: dict[str, Any] = {"quick": quick, "corpus_b": {"n_train": len(b_train), "n_test": len(b_test)},
                            "curve": [], "table_ii": {}}
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        for n in (QUICK_SIZES if quick else SIZES):
            subset = sample(b_train, n)
            row: dict[str, Any] = {"n": len(subset), "label": "all" if n is None else str(n)}
            for name, sets_alone in METHODS:
                model, secs = _fit(subset, sets_alone, tmp)
                row[name] = {**_score(model, b_test, b_path, dev, probes if n is None else []),
                             "fit_s": round(secs, 1),
                             "em_iterations": model.training_method_.get("em_iterations", 0),
                             "unexplained": model.training_method_.get("unexplained", 0)}
            data["curve"].append(row)
        a_path = corpus_path("A", out_dir)
        a_recs = read_jsonl(a_path)
        a_train, a_test = split(a_recs, "train"), split(a_recs, "test")
        if quick:
            a_test = sample(a_test, 96)
        for name, sets_alone in METHODS:
            model, secs = _fit(a_train, sets_alone, tmp)
            tr = evaluate_records(model, a_train, a_path)
            te = evaluate_records(model, a_test, a_path)
            data["table_ii"][name] = {"train": tr["accuracy"], "test": te["accuracy"], "n_train": tr["n"],
                                      "n_test": te["n"], "fit_s": round(secs, 1)}
        data["corpus_c"] = _corpus_c(out_dir, b_train, quick, tmp)
    full = data["curve"][-1]
    data["targets"] = {
        "dev_gap_points": round(100 * (full["aligned"]["dev"] - full["sets alone"]["dev"]), 2),
        "dev_within_2_points": full["aligned"]["dev"] - full["sets alone"]["dev"] <= 0.02 + 1e-9,
        "held_out_at_least_95": full["sets alone"]["held_out"] >= 0.95}
    _plot(data, out_dir / "unaligned.png")
    return write_report(out_dir, "unaligned", "Learning from sets alone (SPEC 8.5)", _markdown(data), data)


def _corpus_c(out_dir: Path, b_train: list[dict[str, Any]], quick: bool, tmp: Path) -> dict[str, Any]:
    """Corpus C (SPEC 9.8's manipulation) learned aligned and from its sets alone: C's training
    scenes joined with a sample of B's (so "go to X", by which the rule layer finds objects, is
    learned too), every annotation and tree removed for sets alone; scored on C's held-out scenes,
    refusal cases included. With sets alone, a pick-and-place line is learned through the rule
    layer's "go to NP" readings (drake_dcg.inference.latent_manipulation); a line no reading
    explains is left out and counted."""
    from drake_dcg.corpus.training import is_question_or_refusal, strip_annotations
    from drake_dcg.experiments.accuracy import corpus_c_scores

    c_path = corpus_path("C", out_dir, n=24 if quick else None)
    c_recs = read_jsonl(c_path, validate=False)
    lines = sample(b_train, 50 if quick else 300) + [r for r in split(c_recs, "train")
                                                      if not is_question_or_refusal(r)]
    out: dict[str, Any] = {"n_train": len(lines)}
    for name, sets_alone in METHODS:
        recs = [strip_annotations(r) for r in lines] if sets_alone else lines
        path = write_jsonl(tmp / f"train_c_{int(sets_alone)}.jsonl", recs)
        t0 = time.perf_counter()
        model = train(path, None, split="all", held_out=False, skip_unexplained=True, progress=False)
        out[name] = {**corpus_c_scores(model, c_recs, quick), "fit_s": round(time.perf_counter() - t0, 1),
                     "unexplained": model.training_method_.get("unexplained", 0)}
    return out


def _markdown(data: dict[str, Any]) -> str:
    rows = []
    for r in data["curve"]:
        a, s = r["aligned"], r["sets alone"]
        rows.append([r["label"] if r["label"] != "all" else f"all ({r['n']})", pct(a["held_out"]), pct(s["held_out"]),
                     pct(a["dev"]), pct(s["dev"]), f"{a['fit_s']:.1f} / {s['fit_s']:.1f}", s["em_iterations"], s["unexplained"]])
    curve = table(["training examples", "held-out (aligned)", "held-out (sets alone)", "dev (aligned)",
                   "dev (sets alone)", "fit s (aligned / sets)", "EM iterations",
                   "unexplained (left out)"], rows)
    t2 = data["table_ii"]
    t2_rows = [[name, pct(t2[name]["train"]), pct(t2[name]["test"])] for name, _ in METHODS]
    t2_table = table(["DCG trained on", "corpus A train (96)", "corpus A test (288 unseen-scene)"], t2_rows)
    full = data["curve"][-1]
    probe_names = sorted(full["aligned"]["probes"])
    probes = ""
    if probe_names:
        prow = [[name] + [pct(full[name]["probes"][p]) for p in probe_names] for name, _ in METHODS]
        probes = ("\n\nTrained on all of corpus B, on the maintainers' people-style probe sets (never "
                  "trained on):\n\n" + table(["training"] + probe_names, prow))
    c = data.get("corpus_c") or {}
    c_n = next((c[name].get("n_test") for name, _ in METHODS if name in c), "?")
    c_table = table(["DCG trained on", "corpus C held-out", "unexplained (left out)", "fit s"],
                    [[name, pct(c[name]["test"]), c[name]["unexplained"], f"{c[name]['fit_s']:.1f}"]
                     for name, _ in METHODS if name in c])
    tg = data["targets"]
    quick = "\n\n_Quick run: small corpus B and test samples; numbers are indicative only._" if data["quick"] else ""
    return f"""The same DCG, trained on the same examples of corpus B's training split
({data['corpus_b']['n_train']} in all), once on its phrase annotations (aligned) and once on the
constraint sets alone (annotations and parse trees removed; hard EM over the latent phrase
groundings, `drake_dcg.inference.latent`). Held-out: corpus B's test split ({data['corpus_b']['n_test']}
examples in scenes never seen in training). Dev: the {full['aligned']['n_dev']} people-written cases
(evaluation only, never trained on). Unexplained: training examples whose set no grounding of
their parse gives, left out of the sets-alone training (as `train --skip-unexplained` does).

{curve}

Targets, trained on all of corpus B with sets alone: dev cases within 2 points of aligned:
{'yes' if tg['dev_within_2_points'] else 'NO'} (gap {tg['dev_gap_points']:.2f} points); held-out at least 95 %:
{'yes' if tg['held_out_at_least_95'] else 'NO'} ({pct(full['sets alone']['held_out'])}).

**Table II setting with sets alone** (corpus A, 96 training examples in 4 scenes):

{t2_table}{probes}

**Corpus C** (SPEC 9.8's manipulation), {c.get('n_train', '?')} training lines (C's training scenes
and a sample of B's), scored on C's {c_n} held-out lines (refusal cases included). With sets alone,
a pick-and-place line is learned through the rule layer's "go to NP" readings
(`drake_dcg.inference.latent_manipulation`); lines no reading explains are left out and counted:

{c_table}

![accuracy against training examples](unaligned.png){quick}
"""


def _plot(data: dict[str, Any], out: Path) -> None:
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    ns = [r["n"] for r in data["curve"]]
    for ax, key, title in ((axes[0], "held_out", "corpus B, held-out scenes"),
                           (axes[1], "dev", "people-written dev cases")):
        for (name, _), style in zip(METHODS, ({"marker": "o", "linestyle": "-"},
                                              {"marker": "s", "linestyle": "--", "markerfacecolor": "none",
                                               "markersize": 9})):
            ax.plot(ns, [100 * r[name][key] for r in data["curve"]], label=name, **style)
        ax.set_xscale("log")
        ax.set_xlabel("training examples")
        ax.set_ylabel("exact-set accuracy [%]")
        ax.set_ylim(0, 105)
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
