"""Tutorial 5: teach drake_dcg a new object type and a new verb with a lexicon file.

What you will learn:
  - the lexicon extension format (docs/language.md): a YAML file merged over
    the shipped lexicon, here a new type `bucket` (nouns "bucket" and "pail", a
    default size, a cylinder shape) and a new verb "scoot" meaning go,
  - `load_lexicon(extra=[file])` and passing the lexicon to the parser and
    the scene loader; the shipped lexicon rejects the new words by name,
  - generating a corpus that uses the new words and training a DCG with the
    extended lexicon; the saved model carries its lexicon, so the reloaded
    model understands "scoot to the pail" with no other setting,
  - what the shipped model can do with the new words (nothing, since it
    carries its own lexicon, unless you hand it the extended one: its word-class
    features then carry over),
  - planning and simulating in a scene holding the new type.

Where the library takes the lexicon: `parse(..., lexicon=)`, `parse_scene` /
`load_scene(..., lexicon=)`, `DCG(lexicon=)`, and saved models. The corpus
generator, the corpus/example loaders (their scene check), the scene builder
and the plot read the lexicon named by the environment variable
DRAKE_DCG_LEXICON (every `drake-dcg` command does too), so this tutorial sets
it for those steps and restores it afterwards.

Run it:
    python tutorials/05_extend_vocabulary.py           # 150-scene corpus
    python tutorials/05_extend_vocabulary.py --test    # 25 scenes, what the test suite runs

It writes, under --out (default ./tutorial_out/05): my_words.yaml (the
lexicon extension), bucket_scene.yaml, corpus.jsonl, model/, plot.png.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from drake_dcg.corpus import generate_examples, load_examples, split, write_jsonl
from drake_dcg.execution import run_constraints
from drake_dcg.inference import DCG, load_model
from drake_dcg.inference.evaluate import evaluate
from drake_dcg.language.errors import InstructionError
from drake_dcg.language.parser import parse
from drake_dcg.lexicon import extra_lexicon, load_lexicon
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import SceneError, load_scene
from drake_dcg.viz import plot_run
from drake_dcg.world import WorldModel

MY_WORDS = """\
# A lexicon extension (docs/language.md): merged over the shipped lexicon.
format_version: 1
types:
  bucket:                       # a new object type
    words: [bucket, pail]       # the nouns that name it
    size: [0.35, 0.35, 0.4]     # default size (x, y, z in m) when a scene gives none
    shape: cylinder             # box | cylinder | sphere | table
verbs:
  go: [scoot]                   # a new verb with an existing meaning (go)
ing_forms: {scoot: scooting}    # optional; regular -ing forms are derived
"""

SCENE = {
    "robot": "mobile_manipulator",
    "robot_pose": [0.0, 0.0, 0.0],
    "objects": [
        {"name": "red_bucket", "type": "bucket", "color": "red", "pose": [2.2, 1.0, 0.0]},  # default size
        {"name": "blue_box", "type": "box", "color": "blue", "pose": [2.0, -1.2, 0.0]},
        {"name": "green_chair", "type": "chair", "color": "green", "pose": [-1.5, 1.5, 0.0]},
    ],
}

INSTRUCTION = "scoot to the pail"


def mentions(record: dict, words: set[str]) -> bool:
    return bool(words & set(record["instruction"].split()))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Add an object type and a verb with a lexicon file, retrain, ground.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (25-scene corpus)")
    ap.add_argument("--out", default="tutorial_out/05", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n_scenes = 25 if args.test else 150

    # 1. The lexicon file and the merged lexicon.
    words_file = out / "my_words.yaml"
    words_file.write_text(MY_WORDS, encoding="utf-8")
    lex = load_lexicon(extra=[words_file])
    bucket = lex.types["bucket"]
    print(f"Wrote {words_file}. The merged lexicon has {len(lex.types)} object types; the new one:")
    print(f"  type bucket: nouns {list(bucket.words)}, default size {list(bucket.size)}, shape {bucket.shape}")
    print(f"  verb 'scoot' means '{lex.verb_meaning('scoot')}', its -ing form is '{lex.ing_form('scoot')}'")

    # 2. Parsing: the shipped lexicon names the unknown word; the extended one parses it.
    try:
        parse(INSTRUCTION)
    except InstructionError as e:
        print(f"\nWith the shipped lexicon: {type(e).__name__}: {e}")
    tree = parse(INSTRUCTION, lexicon=lex)[0]
    print(f"With my_words.yaml: {tree.bracketed()}")

    # 3. A scene with the new type (the size comes from the lexicon).
    scene_file = out / "bucket_scene.yaml"
    scene_file.write_text(yaml.safe_dump(SCENE, sort_keys=False), encoding="utf-8")
    try:
        load_scene(scene_file)
    except SceneError as e:
        print(f"\nLoading the scene with the shipped lexicon: {e}")
    scene = load_scene(scene_file, lexicon=lex)
    world = WorldModel.from_scene(scene)
    print(f"Loaded with my_words.yaml: red_bucket has size {list(scene.object('red_bucket').size)} "
          f"(the lexicon default).")

    # 4. A corpus that uses the new words, and a DCG trained with the extended lexicon.
    # The generator and the example loader (its scene validation) read the lexicon from the environment.
    with extra_lexicon(words_file):
        records = generate_examples("B", seed=0, n=n_scenes, progress=False)
        corpus = write_jsonl(out / "corpus.jsonl", records)
        train_examples = load_examples(corpus, split(records, "train"))
        test_examples = load_examples(corpus, split(records, "test"))
    n_type = sum(mentions(r, set(bucket.words)) for r in records)
    n_verb = sum(mentions(r, {"scoot", "scooting"}) for r in records)
    print(f"\nGenerated {len(records)} examples ({n_scenes} scenes) with the extended lexicon: "
          f"{n_type} name a bucket, {n_verb} use 'scoot'.")
    example = next((r for r in records if mentions(r, set(bucket.words))), None)
    if example is not None:
        print(f"  e.g. '{example['instruction']}'")
    model = DCG(lexicon=lex).fit(train_examples)
    model.save(out / "model")
    model = load_model(out / "model")  # model.json holds the merged lexicon
    held = evaluate(model, test_examples)
    print(f"Trained, saved to {out / 'model'} and reloaded; held-out accuracy "
          f"{held['accuracy'] * 100:.1f} % ({held['correct']}/{held['n']}).")

    # 5. Ground the new words with the retrained model.
    grounding = model.ground(INSTRUCTION, world)
    print(f"\nThe retrained model grounds '{INSTRUCTION}' in {scene_file.name} to:")
    for c, p in grounding.constraints:
        print(f"  p={p:.3f}  {c.describe()}")
    target = grounding.explicit[0].child if grounding.explicit else None
    print(f"new words grounded: {target == 'red_bucket'} ('the pail' is {target})")
    if not args.test:
        more = "scoot behind the red bucket while staying away from the blue box"
        g = model.ground(more, world)
        print(f"'{more}' -> " + "; ".join(c.describe() for c in g.explicit))

    # 6. The shipped model carries its own lexicon, so it rejects the new verb ...
    shipped = load_model(default_model_dir())
    try:
        shipped.ground(INSTRUCTION, world)
    except InstructionError as e:
        print(f"\nThe shipped model: {type(e).__name__}: {e}")
    # ... but its features are word classes (verb meaning, noun type), so with the extended
    # lexicon swapped in (a workaround: there is no public API for it yet) it grounds the words.
    shipped.lexicon_ = lex
    g = shipped.ground(INSTRUCTION, world)
    print("The shipped model with the extended lexicon swapped in: "
          + "; ".join(f"{c.describe()} (p={p:.3f})" for c, p in g.constraints if not c.is_implicit_collision))

    # 7. Plan and simulate in the scene with the bucket (the builder reads the lexicon from the environment).
    constraints = [c for c, _ in grounding.constraints]
    with extra_lexicon(words_file):
        outcome = run_constraints(scene, constraints)
        js = outcome.to_json()
        png = plot_run(scene, constraints, js.get("trajectory"), out / "plot.png", title=f"'{INSTRUCTION}'")
    print(f"\nPlanned a {outcome.plan.duration_s:.2f} s motion to the bucket (a {bucket.shape} in the simulation); "
          f"satisfied: {outcome.satisfied}")
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
