"""Tutorial 6: a model trained only on the mobile manipulator commands the youbot.

What you will learn:
  - that groundings are robot-independent symbols (the `base` and `gripper`
    frames, objects, regions), so a DCG trained without a single youbot
    example grounds instructions for the youbot unchanged,
  - `corpus.train(corpus, out_dir, exclude_robot="youbot")`: the one-call
    training (split, fit, held-out accuracy, save with training.json),
  - that a scene picks its robot with one line (`robot: youbot`); the planner
    and the simulation then use the youbot's own model, footprint, reach and
    limits.

Run it:
    python tutorials/06_transfer_to_youbot.py           # 150-scene corpus, three instructions
    python tutorials/06_transfer_to_youbot.py --test    # 40 scenes, one instruction

It writes, under --out (default ./tutorial_out/06): corpus.jsonl, model/
(with training.json), youbot_scene.yaml, plot_<n>.png per instruction, and
(without --test) replay_1.html.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import yaml

from drake_dcg.corpus import generate, read_jsonl, train
from drake_dcg.corpus.splits import filter_robot, split
from drake_dcg.execution import run_constraints
from drake_dcg.inference import load_model
from drake_dcg.resources import default_model_dir, default_scene_path
from drake_dcg.scene.schema import ROBOT_FOOTPRINTS, load_scene
from drake_dcg.symbols import canonical
from drake_dcg.viz import plot_run
from drake_dcg.world import WorldModel

INSTRUCTIONS = ["go to the left of the green box", "touch the red box",
                "move near the red box and the blue crate"]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Ground and execute on the youbot with a mobile-manipulator model.")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (small corpus, one instruction)")
    ap.add_argument("--out", default="tutorial_out/06", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n_scenes = 40 if args.test else 150
    instructions = INSTRUCTIONS[:1] if args.test else INSTRUCTIONS

    # 1. Train on the mobile manipulator's examples only.
    corpus = generate("B", out / "corpus.jsonl", seed=0, n=n_scenes, progress=False)
    records = read_jsonl(corpus)
    kept = filter_robot(split(records, "train"), exclude="youbot")
    n_youbot = sum(r["scene"]["robot"] == "youbot" for r in kept)
    model = train(corpus, out / "model", exclude_robot="youbot", progress=False)
    info = json.loads((out / "model" / "training.json").read_text(encoding="utf-8"))
    print(f"Corpus: {len(records)} examples, {sum(r['scene']['robot'] == 'youbot' for r in records)} of them "
          f"with the youbot.")
    print(f"Trained on {info['n_train']} training examples with exclude_robot='youbot': "
          f"{n_youbot} youbot examples in training.")
    if "held_out" in info:
        h = info["held_out"]
        print(f"  held-out accuracy (unseen scenes, both robots): {h['accuracy'] * 100:.1f} % "
              f"({h['correct']}/{h['n']})")

    # 2. The default scene with the youbot: one line of the scene file changes.
    data = yaml.safe_load(default_scene_path().read_text(encoding="utf-8"))
    data["robot"] = "youbot"
    scene_file = out / "youbot_scene.yaml"
    scene_file.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    scene = load_scene(scene_file)
    world = WorldModel.from_scene(scene)
    mm, yb = ROBOT_FOOTPRINTS["mobile_manipulator"], ROBOT_FOOTPRINTS["youbot"]
    print(f"\nScene {scene_file.name}: robot {scene.robot} (footprint {yb[0]} x {yb[1]} m; "
          f"the mobile manipulator's is {mm[0]} x {mm[1]} m).")
    shipped = load_model(default_model_dir())

    # 3. Ground with the mobile-manipulator model, execute on the youbot.
    for i, instruction in enumerate(instructions, 1):
        g = model.ground(instruction, world)
        same = canonical(g.constraint_set) == canonical(shipped.ground(instruction, world).constraint_set)
        constraints = [c for c, _ in g.constraints]
        print(f"\n[{i}] '{instruction}'")
        for c in g.explicit:
            print(f"    grounded: {c.describe()}")
        print(f"    (+ {len(constraints) - len(g.explicit)} implicit collision constraints); "
              f"same set as the shipped model: {same}")
        html = out / f"replay_{i}.html" if (not args.test and i == 1) else None
        outcome = run_constraints(scene, constraints, html=html)
        if not outcome.plan.success:
            print(f"    no admissible plan for the youbot: {outcome.plan.message}")
            continue
        js = outcome.to_json()
        x, y, yaw = js["trajectory"]["base"][-1]
        print(f"    youbot motion: {outcome.plan.duration_s:.2f} s (solved in {outcome.plan.solve_s:.2f} s), "
              f"base ended at ({x:.2f}, {y:.2f}), yaw {yaw:.2f}")
        for v in outcome.judgement.verdicts:
            if not v.constraint.is_implicit_collision:
                print(f"    {'holds' if v.holds else 'BROKEN'} (margin {v.margin:+.3f}): {v.constraint.describe()}")
        print(f"    satisfied: {outcome.satisfied}")
        for line in outcome.violations:
            print(f"    broken: {line}")
        png = plot_run(scene, constraints, js["trajectory"], out / f"plot_{i}.png", title=f"youbot: '{instruction}'")
        print(f"    wrote {png}" + (f" and {html}" if html else ""))


if __name__ == "__main__":
    main()
