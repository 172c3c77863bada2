"""Tutorial 8: teach a new verb and a new object word from a dozen plain cases (sets alone).

What you will learn:
  - that a plain case file (SPEC section 7: scene, instruction, constraint set; no
    phrase annotations) is training data: `drake-dcg train my_cases.jsonl --out DIR`
    learns every phrase's grounding from the sets alone (hard EM over the DCG's own
    factors, drake_dcg.inference.latent; docs/training.md),
  - the two files a user writes: a lexicon extension (tutorials/data/08/lab_words.yaml:
    a new object type "bucket"/"pail" and a verb "dock") and a dozen cases
    (tutorials/data/08/lab_cases.jsonl) saying what the lab means: "dock at X" is
    "end near X, facing it",
  - what training says: EM iterations, objective, and warnings about what the cases
    never showed (here: no touching, no leaving, no side of an object),
  - the learned grounding of every phrase of the cases (nobody annotated them),
  - grounding and running instructions with the new words in a room none of the cases
    were written in, and how many cases the words take (a small learning curve).

Run it:
    python tutorials/08_learn_from_sets.py          # everything, the learning curve included
    python tutorials/08_learn_from_sets.py --test   # no learning curve, plan without simulating

It writes, under --out (default ./tutorial_out/08): model/ (the trained model, its
training.json) and, without --test, curve.json.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from drake_dcg.corpus.training import evaluate_cases, train
from drake_dcg.execution import run_constraints
from drake_dcg.inference import load_model
from drake_dcg.inference.latent import describe_groundings
from drake_dcg.language.errors import InstructionError
from drake_dcg.lexicon import extra_lexicon, load_lexicon
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.world import WorldModel

DATA = Path(__file__).resolve().parent / "data" / "08"
WORDS = DATA / "lab_words.yaml"
CASES = DATA / "lab_cases.jsonl"
ROOM = DATA / "new_room.yaml"
ROOM_CASES = DATA / "new_room_cases.jsonl"  # for scoring only: never trained on
TRY = ["dock at the blue pail", "face the green bucket", "go to the red box", "dock at the bucket"]


def explicit(grounding) -> str:
    return "; ".join(f"{c.describe()} (p={p:.2f})" for c, p in grounding.constraints
                     if not c.is_implicit_collision) or "(nothing)"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Learn a new verb and object word from plain cases, then use them.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (no learning curve)")
    ap.add_argument("--out", default="tutorial_out/08", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lex = load_lexicon(extra=[WORDS])
    room = load_scene(ROOM, lexicon=lex)
    world = WorldModel.from_scene(room)

    # 1. The shipped model carries its own lexicon: it does not know the lab's words.
    try:
        load_model(default_model_dir()).ground(TRY[0], world)
    except InstructionError as e:
        print(f"The shipped model on '{TRY[0]}': {type(e).__name__}: {e}")

    # 2. The cases: what the lab says and what it means, nothing about phrases.
    lines = [json.loads(s) for s in CASES.read_text(encoding="utf-8").splitlines() if s.strip()]
    assert not any("phrases" in d for d in lines)
    print(f"\n{CASES.name}: {len(lines)} plain cases, e.g.")
    for d in lines[:3]:
        goal = [c for c in d["constraints"] if c["parent"] != "robot"]
        print(f"  '{d['instruction']}' -> " + ", ".join(f"{c['relation']}({c['parent']}, {c['child']})" for c in goal))

    # 3. Train from the sets alone (the cases' scenes hold buckets: the loader needs the lexicon).
    with extra_lexicon(WORDS):
        model = train(CASES, out / "model", progress=False, log=lambda line: print(f"  {line}"))
    t = model.training_method_
    print(f"\nTrained on {t['unaligned']} plain cases: {t['em_iterations']} EM iteration(s), "
          f"objective {t['objective']:.2f}, converged: {t['converged']}; saved to {out / 'model'}")

    # 4. What each phrase was learned to mean (the E-step's final groundings).
    print("\nLearned groundings per phrase:")
    for case_id, (infos, gold, space) in list(model.latent_groundings_.items())[: 4 if args.test else None]:
        print(f"  {case_id}:")
        for row in describe_groundings(infos, gold, space):
            print(f"    {row['label']:<3} '{row['text']}' -> {', '.join(row['grounding']) or '(nothing)'}")

    # 5. The saved model (it carries the merged lexicon) in a room the cases never showed.
    model = load_model(out / "model")
    print(f"\nIn {ROOM.name} ({', '.join(world.names)}):")
    for text in TRY:
        try:
            print(f"  '{text}' -> {explicit(model.ground(text, world))}")
        except Exception as e:  # noqa: BLE001 - the tutorial shows the refusal ("the bucket": which one?)
            print(f"  '{text}' -> {type(e).__name__}: {e}")
    with extra_lexicon(WORDS):
        room_score = evaluate_cases(model, ROOM_CASES)
    print(f"new-room cases (never trained on): {room_score['correct']}/{room_score['n']} correct")

    # 6. Plan (and, without --test, simulate) the first one.
    grounding = model.ground(TRY[0], world)
    with extra_lexicon(WORDS):
        outcome = run_constraints(room, [c for c, _ in grounding.constraints], simulate_motion=not args.test)
    print(f"\n'{TRY[0]}': a {outcome.plan.duration_s:.2f} s motion; every constraint satisfied: "
          f"{'yes' if outcome.satisfied else 'no'}")

    # 7. How many cases do the words take? Train on the first k cases, score the new room.
    if not args.test:
        curve = []
        for k in (3, 6, 9, 12):
            part = out / f"cases_{k}.jsonl"
            part.write_text("".join(json.dumps(dict(d, scene=str(DATA / d["scene"]))) + "\n" for d in lines[:k]),
                            encoding="utf-8")  # scene paths are relative to the cases file
            with extra_lexicon(WORDS):
                m = train(part, None, progress=False)
                rep = evaluate_cases(m, ROOM_CASES)
            part.unlink()
            curve.append({"cases": k, "correct": rep["correct"], "n": rep["n"]})
            print(f"  trained on {k:>2} cases: {rep['correct']}/{rep['n']} new-room cases correct")
        (out / "curve.json").write_text(json.dumps(curve, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
