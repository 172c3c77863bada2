"""Tutorial 10: teach the robot a new manipulation verb from a dozen plain cases (sets alone).

What you will learn:
  - that a pick-up is a grounding the DCG learns like any other: the symbol space holds
    holding(gripper, X) for every object the gripper can take (SPEC 9.8; a table or a chair
    gets no such candidate), so a verb nobody annotated can come to mean it,
  - the two files a user writes: a lexicon extension (tutorials/data/10/snag_words.yaml: the
    verb "snag", grammatically like "touch") and a dozen cases (tutorials/data/10/snag_cases.jsonl)
    saying what the workshop means: "snag X" is "end holding X"; nothing about phrases,
  - training with `drake-dcg train` on those cases joined with a few scenes of corpora B and C
    (so the model also knows "go to" and "put ... on"): the plain lines are learned from their
    sets alone (EM, drake_dcg.inference.latent), the corpus lines from their annotations,
  - the taught verb in a room none of the cases were written in, alone and with the stages of
    SPEC 9.8 around it: "snag the cup and put it on the shelf" (the held cup is "it"),
    "snag the can, then go to the chair" (the can stays held on the way),
  - that "touch", the verb whose grammar "snag" borrows, keeps its own meaning (the factors see
    the verb word beside its class), and that graspability still holds: "snag the table" is refused.

Run it:
    python tutorials/10_teach_a_manipulation_verb.py          # 40 scenes of each corpus
    python tutorials/10_teach_a_manipulation_verb.py --test   # 12 scenes of each (quicker)

It writes, under --out (default ./tutorial_out/10): training.jsonl (the joined training file)
and model/ (the trained model with its training.json).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_dcg.corpus import generate_examples
from drake_dcg.corpus.training import evaluate_cases, train
from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction
from drake_dcg.lexicon import extra_lexicon, load_lexicon
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

DATA = Path(__file__).resolve().parent / "data" / "10"
WORDS = DATA / "snag_words.yaml"
CASES = DATA / "snag_cases.jsonl"
ROOM = DATA / "new_room.yaml"
ROOM_CASES = DATA / "new_room_cases.jsonl"  # for scoring only: never trained on
TRY = ["snag the yellow cup", "snag the red brick", "snag the yellow cup and put it on the white shelf",
       "snag the purple can, then go to the blue chair", "touch the green brick", "snag the red table"]


def explicit(grounding) -> str:
    return "; ".join(c.describe() for c in sorted(grounding.constraint_set, key=lambda c: (c.stage or 0, c.relation))
                     if not c.is_implicit_collision) or "(nothing)"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Teach a new manipulation verb from plain cases, then use it.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (fewer corpus scenes)")
    ap.add_argument("--out", default="tutorial_out/10", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lex = load_lexicon(extra=[WORDS])
    world = WorldModel.from_scene(load_scene(ROOM, lexicon=lex))

    # 1. The shipped model does not know the workshop's verb.
    try:
        ground_instruction(load_model(default_model_dir()), TRY[0], world).answered()
    except ValueError as e:
        print(f"The shipped model on '{TRY[0]}': {type(e).__name__}: {e}")

    # 2. The cases: what the workshop says and what it means, nothing about phrases.
    lines = [json.loads(s) for s in CASES.read_text(encoding="utf-8").splitlines() if s.strip()]
    assert not any("phrases" in d for d in lines)
    print(f"\n{CASES.name}: {len(lines)} plain cases, e.g.")
    for d in lines[:3]:
        goal = [c for c in d["constraints"] if c["parent"] != "robot"]
        print(f"  '{d['instruction']}' -> " + ", ".join(f"{c['relation']}({c['parent']}, {c['child']})" for c in goal))

    # 3. Join them with a few annotated scenes of corpora B (motion) and C (manipulation), and train.
    n = 12 if args.test else 40
    corpus = [r for name in ("B", "C") for r in generate_examples(name, seed=0, n=n, progress=False)
              if "exit" not in r]  # refusal cases teach no grounding
    joined = out / "training.jsonl"
    with joined.open("w", encoding="utf-8") as f:
        for d in lines:  # scene paths are relative to the cases file
            f.write(json.dumps(dict(d, scene=str(DATA / d["scene"]))) + "\n")
        for r in corpus:
            f.write(json.dumps(r) + "\n")
    print(f"\ntraining on {joined}: {len(lines)} plain cases + {len(corpus)} annotated corpus lines")
    with extra_lexicon(WORDS):
        model = train(joined, out / "model", progress=False, log=lambda line: print(f"  {line}"))
    t = model.training_method_
    print(f"learned from sets alone: {t['unaligned']} case(s), {t['aligned']} annotated; "
          f"{t['em_iterations']} EM iteration(s); saved to {out / 'model'}")

    # 4. What "snag" was learned to mean (the E-step's final groundings of the first cases).
    from drake_dcg.inference.latent import describe_groundings

    print("\nLearned groundings per phrase:")
    for case_id, (infos, gold, space) in list(model.latent_groundings_.items())[:2]:
        print(f"  {case_id}:")
        for row in describe_groundings(infos, gold, space):
            print(f"    {row['label']:<3} '{row['text']}' -> {', '.join(row['grounding']) or '(nothing)'}")

    # 5. The saved model (it carries the merged lexicon) in a room the cases never showed.
    model = load_model(out / "model")
    print(f"\nIn {ROOM.name} ({', '.join(world.names)}):")
    for text in TRY:
        try:
            print(f"  '{text}' -> {explicit(ground_instruction(model, text, world).answered())}")
        except ValueError as e:  # "snag the red table": no candidate holds a table (SPEC 9.8)
            print(f"  '{text}' -> refused: {type(e).__name__}: {e}")
    with extra_lexicon(WORDS):
        room = evaluate_cases(model, ROOM_CASES)
    print(f"new-room cases (never trained on): {room['correct']}/{room['n']} correct")


if __name__ == "__main__":
    main()
