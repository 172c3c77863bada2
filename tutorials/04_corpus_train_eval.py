"""Tutorial 4: generate a training corpus, train a DCG, save and reload it, and evaluate it.

What you will learn:
  - `corpus.generate_examples("B", seed=..., n=...)`: seeded, reproducible
    examples (a random scene, a constraint-set template, instructions with
    phrase-level annotations) in the SPEC section 7 shape,
  - what one example looks like (instruction, tree, per-phrase annotations),
  - the train/test split by scene (`corpus.split`), fitting `DCG().fit(examples)`,
    `save(folder)` (JSON + npz, no pickle) and `inference.load_model(folder)`,
  - exact-set accuracy (`inference.evaluate.evaluate`) on the held-out scenes
    and on a small hand-written cases file (SPEC section 7) written here,
    compared with the shipped model.
  `corpus.train(corpus_file, out_dir)` (and `drake-dcg train`) does split, fit,
  held-out evaluation and save in one call.

Run it:
    python tutorials/04_corpus_train_eval.py            # 120 scenes, about 1000 examples
    python tutorials/04_corpus_train_eval.py --test     # 20 scenes, what the test suite runs

It writes, under --out (default ./tutorial_out/04): corpus.jsonl, model/
(model.json + weights.npz), default.yaml and cases.jsonl (the cases file),
eval.json (the `drake-dcg eval --json` report on it).
"""
from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

from drake_dcg.cases import load_cases
from drake_dcg.corpus import corpus_stats, generate_examples, load_examples, split, write_jsonl
from drake_dcg.inference import DCG, load_model
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.resources import default_model_dir, default_scene_path
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import Constraint, with_implicit_constraints

SEED = 0

# Hand-written cases over the default scene: (id, instruction, explicit constraints).
# The implicit collision constraints are added with `with_implicit_constraints`.
CASES = [
    ("t4-01", "head to the yellow chair", [Constraint("proximity", "base", "yellow_chair")]),
    ("t4-02", "poke the blue crate", [Constraint("contact", "gripper", "blue_crate")]),
    ("t4-03", "drive to the right of the green box",
     [Constraint("proximity", "base", "green_box"), Constraint("half_plane_y", "base", "green_box",
                                                               expression="inverted")]),
    ("t4-04", "travel far away from the red box",
     [Constraint("proximity", "base", "red_box", expression="inverted")]),
    ("t4-05", "visit the green box without touching the chair", [Constraint("proximity", "base", "green_box")]),
    ("t4-06", "face the blue crate and approach the red box",
     [Constraint("orientation", "base", "blue_crate"), Constraint("proximity", "base", "red_box")]),
]


def write_cases(out: Path) -> Path:
    """A SPEC section 7 cases file whose scene path is relative to the file."""
    scene_file = out / "default.yaml"
    shutil.copyfile(default_scene_path(), scene_file)
    names = load_scene(scene_file).names
    path = out / "cases.jsonl"
    with open(path, "w", encoding="utf-8") as f:
        for cid, instruction, explicit in CASES:
            full = with_implicit_constraints(explicit, names)
            f.write(json.dumps({"id": cid, "scene": scene_file.name, "instruction": instruction,
                                "constraints": [c.to_dict() for c in full]}) + "\n")
    return path


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Generate a corpus, train a DCG, save/load it, evaluate it.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (20 scenes)")
    ap.add_argument("--out", default="tutorial_out/04", help="folder for the files written")
    ap.add_argument("--scenes", type=int, help="number of corpus scenes (default 120, 20 with --test)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n_scenes = args.scenes or (20 if args.test else 120)

    # 1. Generate: the same seed always gives the same corpus, whatever the number of workers.
    t0 = time.perf_counter()
    records = generate_examples("B", seed=SEED, n=n_scenes, progress=False)
    corpus = write_jsonl(out / "corpus.jsonl", records)
    stats = corpus_stats(records)
    print(f"Generated {len(records)} examples in {n_scenes} scenes ({time.perf_counter() - t0:.1f} s), "
          f"written to {corpus}.")
    print(f"  robots: {stats['robots']}")
    print(f"  phenomena: " + ", ".join(f"{k} {v}" for k, v in stats["phenomena"].items()))
    ex = records[0]
    print(f"One example ({ex['id']}, template {ex.get('template')}):")
    print(f"  instruction: {ex['instruction']}")
    print(f"  tree:        {ex['tree']}")
    explicit = [c for c in ex["constraints"] if not (c["relation"] == "contact" and c["parent"] == "robot")]
    print("  constraints: " + ", ".join(f"{c['relation']}({c['parent']}, {c['child']}, {c['window']}, "
                                       f"{c['expression']})" for c in explicit)
          + f" + {len(ex['constraints']) - len(explicit)} implicit collision constraints")
    print(f"  {len(ex['phrases'])} phrase annotations, e.g. {json.dumps(ex['phrases'][0])}")

    # 2. Split by scene (test scenes are never seen in training), then fit.
    train_recs, test_recs = split(records, "train", seed=SEED), split(records, "test", seed=SEED)
    train_examples = load_examples(corpus, train_recs)
    t0 = time.perf_counter()
    model = DCG().fit(train_examples)
    print(f"\nTrained a DCG on {len(train_examples)} examples in {time.perf_counter() - t0:.1f} s "
          f"({len(test_recs)} examples of unseen scenes held out).")

    # 3. Save and load: a folder of JSON metadata and npz weights; load_model picks the class.
    folder = out / "model"
    model.save(folder)
    reloaded = load_model(folder)
    meta = json.loads((folder / "model.json").read_text(encoding="utf-8"))
    print(f"Saved to {folder} ({', '.join(sorted(p.name for p in folder.iterdir()))}); "
          f"reloaded as {type(reloaded).__name__}, trained on {meta['training']['n_examples']} examples.")

    # 4. Evaluate: exact-set accuracy (the whole set, implicit constraints included, must match).
    held = evaluate(reloaded, load_examples(corpus, test_recs))
    print(f"\nheld-out accuracy: {held['accuracy'] * 100:.1f} % ({held['correct']}/{held['n']})")
    cases_path = write_cases(out)
    cases = load_cases(cases_path)
    report = evaluate(reloaded, cases)
    shipped = evaluate(load_model(default_model_dir()), cases)
    print(f"On {cases_path.name} ({len(cases)} hand-written cases in the default scene):")
    for mine, theirs in zip(report["cases"], shipped["cases"]):
        instruction = next(c.instruction for c in cases if c.id == mine["id"])
        note = f"  ({mine['error']})" if mine.get("error") else ""
        print(f"  {mine['id']}  yours {'ok  ' if mine['correct'] else 'FAIL'}  shipped "
              f"{'ok  ' if theirs['correct'] else 'FAIL'}  '{instruction}'{note}")
    print(f"cases accuracy: yours {report['accuracy'] * 100:.1f} % ({report['correct']}/{report['n']}), "
          f"shipped model {shipped['accuracy'] * 100:.1f} % ({shipped['correct']}/{shipped['n']})")
    (out / "eval.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {out / 'eval.json'} (the `drake-dcg eval {cases_path.name} --model {folder} --json` report)")


if __name__ == "__main__":
    main()
