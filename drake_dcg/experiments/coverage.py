"""Sets-alone coverage (issue 20): does every kind of case the generators write train from its set alone?

For each generated corpus (B; C when its generator is present), the corpus is
stripped of every phrase annotation and parse tree (each line a plain SPEC
section 7 case, stages, alternatives and stated distances included) and trained
with sets alone (hard EM, drake_dcg.inference.latent, `--skip-unexplained`);
the same training split is trained aligned on its annotations. Reported per
corpus: the training lines left out as unexplained (count, %, and by cause and
template), held-out exact-set accuracy of both models, the gap in points, and
the held-out cases the sets-alone model answers wrongly with a set (exit 0)
where the aligned model is right. Targets: at most 2 % unexplained, within 2
points of aligned, none wrong at exit 0 that aligned gets right.
"""
from __future__ import annotations

import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

from drake_dcg.corpus.io import read_jsonl, write_jsonl
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.training import evaluate_records, strip_annotations, train
from drake_dcg.experiments.common import corpus_path, pct, table, write_report

TARGET_UNEXPLAINED = 0.02
TARGET_GAP_POINTS = 2.0


def corpora() -> list[str]:
    """The generated corpora with instructions to learn: B, and C once its generator exists."""
    names = ["B"]
    try:
        from drake_dcg.corpus.manipulation import MANIPULATION_CORPORA
    except ImportError:  # a checkout before corpus C
        return names
    return names + (["C"] if "C" in MANIPULATION_CORPORA else [])


def cause(reason: str) -> str:
    """A short name for why a case is unexplained (the first clause of latent's reason)."""
    for key, name in (("carries a distance", "stated distance"), ("does not parse", "does not parse"),
                      ("outside the model's symbol space", "outside the symbol space"),
                      ("lacks the implicit collision", "set lacks implicit constraints"),
                      ("gives alternatives", "alternatives only"), ("no grounding of its parse", "no grounding")):
        if key in reason:
            return name
    return reason.split(":")[0][:60]


def measure(path: Path, tmp: Path, test_limit: int | None = None, extra: list[dict[str, Any]] = ()) -> dict[str, Any]:
    """Train aligned and sets alone on one corpus's training split (with `extra` lines, e.g. a
    sample of B beside C, so "go to X", by which the rule layer finds objects, is learned too);
    score both on the corpus's held-out scenes (SPEC 9.7 refusal cases included)."""
    from drake_dcg.corpus.training import evaluate_cases, is_question_or_refusal

    records = read_jsonl(path, validate=False)
    template = {r["id"]: r.get("template") for r in records}
    mine = [r for r in split(records, "train") if not is_question_or_refusal(r)]
    lines = list(extra) + mine
    test = split(records, "test")
    if test_limit is not None:
        test = test[:test_limit]
    test_path = write_jsonl(tmp / f"test_{path.name}", test)
    out: dict[str, Any] = {"corpus": path.name, "n_lines": len(records), "n_test": len(test),
                           "n_train": len(mine), "n_extra": len(extra)}
    models = {}
    for name, recs, kwargs in (("aligned", lines, {}),
                               ("sets alone", [strip_annotations(r) for r in lines], {"skip_unexplained": True})):
        source = write_jsonl(tmp / f"train_{int(bool(kwargs))}_{path.name}", recs)
        t0 = time.perf_counter()
        models[name] = train(source, None, split="all", held_out=False, progress=False, **kwargs)
        out[f"fit_s ({name})"] = round(time.perf_counter() - t0, 1)
    method = models["sets alone"].training_method_
    ids = {r["id"] for r in mine}
    reasons = [u for u in getattr(models["sets alone"], "unexplained_", []) if u.id in ids]
    out.update(unexplained=len(reasons), unexplained_fraction=len(reasons) / max(1, len(mine)),
               em_iterations=method.get("em_iterations", 0))
    out["causes"] = Counter(f"{cause(u.reason)} | {template.get(u.id)}" for u in reasons).most_common()
    out["unexplained_cases"] = [{"id": u.id, "template": template.get(u.id), "reason": u.reason} for u in reasons]
    scored = {name: evaluate_cases(m, test_path) for name, m in models.items()}
    for name, rep in scored.items():
        out[f"held_out ({name})"] = rep["accuracy"]
    right = {c["id"] for c in scored["aligned"]["cases"] if c["correct"]}
    out["wrong_exit0_aligned_right"] = [c["id"] for c in scored["sets alone"]["cases"]
                                        if not c["correct"] and c.get("error") is None and c["id"] in right]
    out["refused_aligned_right"] = [c["id"] for c in scored["sets alone"]["cases"]
                                    if not c["correct"] and c.get("error") is not None and c["id"] in right]
    instruction = {r["id"]: r["instruction"] for r in test}
    out["misses"] = [{"id": c["id"], "instruction": instruction.get(c["id"]), "error": c.get("error"),
                      "predicted": c.get("predicted"), "template": template.get(c["id"])}
                     for c in scored["sets alone"]["cases"] if not c["correct"] and c["id"] in right]
    out["gap_points"] = round(100 * (out["held_out (aligned)"] - out["held_out (sets alone)"]), 2)
    return out


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.experiments.unaligned import sample

    out_dir = Path(out_dir)
    data: dict[str, Any] = {"quick": quick, "corpora": {}}
    with tempfile.TemporaryDirectory() as tmp_name:
        b_path = corpus_path("B", out_dir, n=40 if quick else None)
        data["corpora"]["B"] = measure(b_path, Path(tmp_name), 120 if quick else None)
        if "C" in corpora():
            b_sample = sample(split(read_jsonl(b_path, validate=False), "train"), 50 if quick else 300)
            c_path = corpus_path("C", out_dir, n=24 if quick else None)
            data["corpora"]["C"] = measure(c_path, Path(tmp_name), 120 if quick else None, extra=b_sample)
    return write_report(out_dir, "coverage", "Sets-alone coverage (issue 20)", _markdown(data), data)


def _markdown(data: dict[str, Any]) -> str:
    rows, causes = [], []
    for name, d in data["corpora"].items():
        name = name + (f" (+{d['n_extra']} B lines)" if d.get("n_extra") else "")
        ok = (d["unexplained_fraction"] <= TARGET_UNEXPLAINED and d["gap_points"] <= TARGET_GAP_POINTS
              and not d["wrong_exit0_aligned_right"])
        rows.append([name, d["n_train"], f"{d['unexplained']} ({100 * d['unexplained_fraction']:.2f} %)",
                     pct(d["held_out (aligned)"]), pct(d["held_out (sets alone)"]), f"{d['gap_points']:.2f}",
                     len(d["wrong_exit0_aligned_right"]), len(d["refused_aligned_right"]),
                     f"{d['fit_s (aligned)']:.0f} / {d['fit_s (sets alone)']:.0f}", d["em_iterations"],
                     "yes" if ok else "NO"])
        causes += [[name, c.split(" | ")[0], c.split(" | ")[1], n] for c, n in d["causes"]]
    main = table(["corpus", "training lines", "unexplained (left out)", "held-out (aligned)",
                  "held-out (sets alone)", "gap (points)", "wrong at exit 0 (aligned right)",
                  "refused (aligned right)", "fit s (aligned / sets)", "EM iterations", "targets met"], rows)
    by_cause = table(["corpus", "cause", "template", "cases"], causes) if causes else "No case was unexplained."
    quick = "\n\n_Quick run: small corpora; numbers are indicative only._" if data["quick"] else ""
    return f"""Every training line of each generated corpus (corpus C beside a sample of B's) stripped of its phrase annotations and parse tree (a plain
case: stages, alternatives and stated distances included) and trained from its set alone (hard EM,
`drake_dcg.inference.latent`, as `train --skip-unexplained`), against the same training split trained
on its annotations (aligned). Held out: the corpus's test split (scenes never seen in training).
Targets: at most {100 * TARGET_UNEXPLAINED:.0f} % unexplained, within {TARGET_GAP_POINTS:.0f} points of aligned,
none answered wrongly with exit 0 where aligned is right.

{main}

Unexplained training lines by cause:

{by_cause}{quick}
"""
