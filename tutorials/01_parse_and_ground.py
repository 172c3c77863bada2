"""Tutorial 1: parse an instruction and ground it with the shipped model.

What you will learn:
  - how `parse_scored` turns an English instruction into its k most probable
    parse trees (an ambiguous sentence gives several),
  - how the shipped Distributed Correspondence Graph (DCG) grounds a tree in a
    world: every phrase gets symbols (objects, regions, constraints) with
    probabilities, bottom-up,
  - what the resulting constraint set means in words (implicit collision
    constraints included), and how errors name the offending word.

Run it:
    python tutorials/01_parse_and_ground.py
    python tutorials/01_parse_and_ground.py "face the green box" --out /tmp/t1
    python tutorials/01_parse_and_ground.py --test     # what the test suite runs

It writes, under --out (default ./tutorial_out/01): scene_ambiguous.yaml (a
small scene made in part 1) and ground.json (the `drake-dcg ground --json`
object of part 2).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import yaml

from drake_dcg.inference import load_model
from drake_dcg.language.errors import InstructionError
from drake_dcg.language.parser import parse_scored
from drake_dcg.resources import default_model_dir, default_scene_path
from drake_dcg.scene.schema import load_scene, parse_scene
from drake_dcg.world import WorldModel

DEFAULT_INSTRUCTION = "move near the red box and the blue crate"

# Two boxes and a table: "the box near the table" picks one box, "the box" alone would not.
AMBIGUOUS_SCENE = {
    "robot": "mobile_manipulator",
    "robot_pose": [0.0, 0.0, 0.0],
    "objects": [
        {"name": "red_box", "type": "box", "color": "red", "pose": [2.0, 1.0, 0.0]},
        {"name": "blue_box", "type": "box", "color": "blue", "pose": [1.0, -2.0, 0.0]},
        {"name": "table", "type": "table", "pose": [2.0, 2.0, 0.0]},
    ],
}


def symbol_text(symbol) -> str:
    """A phrase's grounding symbol in words: an object, a region or a constraint."""
    if hasattr(symbol, "expression"):
        return symbol.describe()
    if hasattr(symbol, "relation"):
        return f"region '{symbol.relation}' of {symbol.child}"
    return f"object {symbol.name}"


def show_grounding(grounding) -> None:
    print(f"  the grounder tried {grounding.parses_tried} parse(s) and kept:")
    print(f"    {grounding.parse.bracketed()}")
    print("  each phrase's grounding (the factor graph's answers, children before parents):")
    for pg in grounding.phrases:
        answers = ", ".join(f"{symbol_text(s)} (p={p:.3f})" for s, p in pg.symbols) or "nothing"
        print(f"    {pg.label:3s} '{pg.text}' -> {answers}   [{pg.factor_evaluations} factors evaluated]")
    print("  the constraint set the planner receives:")
    for c, p in grounding.constraints:
        origin = "implicit (added by rule)" if c.is_implicit_collision else "inferred"
        print(f"    p={p:.3f}  {c.describe():55s} {origin}")
    if grounding.conflicts:
        print("  these constraints cannot hold together:")
        for group in grounding.conflicts:
            print("    " + " / ".join(c.describe() for c in group))
    print(f"  parsing took {grounding.parse_ms:.1f} ms, inference {grounding.inference_ms:.1f} ms")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Parse an instruction and ground it with the shipped model.")
    ap.add_argument("instruction", nargs="?", default=DEFAULT_INSTRUCTION,
                    help=f"instruction to ground in the default scene (default: '{DEFAULT_INSTRUCTION}')")
    ap.add_argument("--test", action="store_true", help="short run for the test suite (fewer parses shown)")
    ap.add_argument("--out", default="tutorial_out/01", help="folder for the files written")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    k = 3 if args.test else 5

    model = load_model(default_model_dir())
    print(f"Loaded the shipped {model.kind.upper()} model from {default_model_dir()}")

    # -- Part 1: an ambiguous sentence has several parses; grounding picks one --------------
    print("\n== Part 1: k-best parses of an ambiguous instruction ==")
    ambiguous = "go to the box near the table"
    for i, (tree, logp) in enumerate(parse_scored(ambiguous, k=k), 1):
        print(f"  parse {i} (log-probability {logp:.2f}): {tree.bracketed()}")
    print("  Parse 1 reads 'the box near the table' as one thing; parse 2 attaches 'near the table'"
          " to the verb.")
    scene_file = out / "scene_ambiguous.yaml"
    scene_file.write_text(yaml.safe_dump(AMBIGUOUS_SCENE, sort_keys=False), encoding="utf-8")
    scene = parse_scene(AMBIGUOUS_SCENE, str(scene_file))
    world = WorldModel.from_scene(scene)
    print(f"  Grounding it in {scene_file.name} (two boxes, one table):")
    grounding = model.ground(ambiguous, world)
    show_grounding(grounding)
    target = next(c.child for c in grounding.explicit)
    print(f"  In words: the robot should drive to {target}, the box next to the table. 'the box' alone fits"
          " both boxes, so parse 2 (where 'the box' is the whole referring expression) is dropped as"
          " ambiguous: the robot does not guess.")

    # -- Part 2: the instruction given on the command line, in the default scene -------------
    print(f"\n== Part 2: '{args.instruction}' in the default scene ==")
    scene = load_scene(default_scene_path())
    world = WorldModel.from_scene(scene)
    print("  objects: " + ", ".join(f"{o.name} at ({o.pose[0]:.1f}, {o.pose[1]:.1f})" for o in scene.objects))
    for i, (tree, logp) in enumerate(parse_scored(args.instruction, k=k), 1):
        print(f"  parse {i} (log-probability {logp:.2f}): {tree.bracketed()}")
    grounding = model.ground(args.instruction, world)
    show_grounding(grounding)
    explicit = ", ".join(c.describe() for c in grounding.explicit) or "nothing beyond avoiding collisions"
    print(f"  In words: {explicit}; and never touch any of the {len(scene.objects)} objects.")
    json_file = out / "ground.json"
    json_file.write_text(json.dumps(grounding.to_json(world), indent=2) + "\n", encoding="utf-8")
    print(f"  wrote {json_file} (the same object as `drake-dcg ground --json`)")

    # -- Part 3: bad input is a typed error that names the problem ---------------------------
    print("\n== Part 3: what a word outside the lexicon gives ==")
    try:
        model.ground("go to the purple elephant", world)
    except InstructionError as e:
        print(f"  {type(e).__name__}: {e}")


if __name__ == "__main__":
    main()
