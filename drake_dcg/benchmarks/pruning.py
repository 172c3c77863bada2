"""The pruning's effect on accuracy (inference/pruning.py): every case file, pruning off and on.

For each case the model grounds the instruction twice (DCG.prune False, then
True); the table gives exact-set accuracy both ways, how many predictions
changed, and the inference time both ways. A case with `alternatives`
(schema 2, SPEC 8.3) is correct when the set equals any one of them. Lines
that this checkout cannot read (a field it does not know yet) are counted as
skipped, never guessed.

    drake-dcg bench pruning [--cases FILE ...]
"""
from __future__ import annotations

import argparse
import glob
import json
import time
from pathlib import Path

from drake_dcg.inference import load_model
from drake_dcg.inference.alternatives import ground_instruction  # stages and "or" as the CLI grounds them
from drake_dcg.resources import default_model_dir
from drake_dcg.scene.schema import load_scene
from drake_dcg.symbols import canonical, constraints_from_json
from drake_dcg.world import WorldModel

DEFAULT_CASES = ("/work/shared/cases/*.jsonl", "tests/data/cases/*.jsonl")


def read_cases(path: str | Path) -> tuple[list[tuple[str, WorldModel, str, list]], int]:
    """(id, world, instruction, [expected sets]) of every readable line, and how many were skipped."""
    path = Path(path)
    out, skipped, scenes = [], 0, {}
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.strip():
            continue
        try:
            d = json.loads(line)
            scene_path = (path.parent / d["scene"]).resolve()
            if scene_path not in scenes:
                scenes[scene_path] = WorldModel.from_scene(load_scene(scene_path))
            sets = [d["constraints"]] if "constraints" in d else list(d["alternatives"])
            expected = [canonical(constraints_from_json(s, "constraints")) for s in sets]
            out.append((str(d["id"]), scenes[scene_path], str(d["instruction"]), expected))
        except (ValueError, KeyError, TypeError):
            skipped += 1
    return out, skipped


def compare(model, cases) -> dict:
    """Accuracy and time with pruning off and on, and the ids whose prediction changed."""
    preds, res = {}, {}
    for _, world, instruction, _ in cases[:3]:  # warm the model's caches outside the timing
        try:
            ground_instruction(model, instruction, world)
        except ValueError:
            pass
    for prune in (False, True):
        model.prune = prune
        correct, t_total, p = 0, 0.0, []
        for cid, world, instruction, expected in cases:
            t = time.perf_counter()
            try:
                got = canonical(ground_instruction(model, instruction, world).constraint_set)
            except ValueError as e:
                got = f"error: {type(e).__name__}"
            t_total += time.perf_counter() - t
            correct += got in expected
            p.append(got)
        preds[prune] = p
        res[prune] = (correct, t_total)
    model.prune = True
    changed = [c[0] for c, a, b in zip(cases, preds[False], preds[True]) if a != b]
    return {"n": len(cases), "correct_off": res[False][0], "correct_on": res[True][0],
            "time_off_s": res[False][1], "time_on_s": res[True][1], "changed": changed}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="*", help="case files (default: the shared and the test case files)")
    ap.add_argument("--json", help="also write the figures to this JSON file")
    args = ap.parse_args(argv)
    files = args.cases or sorted(f for pattern in DEFAULT_CASES for f in glob.glob(pattern))
    model = load_model(default_model_dir())
    rows = {}
    print("| case file | cases | skipped | correct, pruning off | correct, pruning on | changed | time on / off |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for f in files:
        cases, skipped = read_cases(f)
        r = compare(model, cases)
        r["skipped"] = skipped
        rows[f] = r
        ratio = r["time_on_s"] / r["time_off_s"] if r["time_off_s"] else float("nan")
        print(f"| {f} | {r['n']} | {skipped} | {r['correct_off']} | {r['correct_on']} | {len(r['changed'])} "
              f"| {ratio:.2f} |")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2), encoding="utf-8")
    return 0
