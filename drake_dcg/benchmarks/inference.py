"""How long grounding takes (not a test): DCG beside the HybridG3DCG and G3 baselines.

Prints, for each model, the median inference time (ms, grounding alone, parse
excluded, a fresh world snapshot each call so per-scene features are
included) over the development cases (shipped as drake_dcg/data/bench/cases.jsonl) and
over instructions in a synthetic 50-object scene; then the fitted slope of
time against the number of candidate groundings (scenes of 4..50 objects)
and the baselines' times and slopes as ratios of the DCG's (comparable
across machines). Targets: DCG median <= 5 ms on the dev cases, <= 15 ms at
50 objects.

    drake-dcg bench inference [--repeats N] [--g3-scenes N] [--sizes 4,8,16,32,50] [--baseline CHECKOUT]

The DCG is the shipped default model (trained if absent); the hybrid shares
its factors; G3 is trained on a small generated corpus B. With `--baseline
CHECKOUT` (another revision's top folder; round 1: `git worktree add /tmp/r1
a4a4e20`), the DCG's dev-case median is also measured against that revision's
code and shipped model, the two timed in worker processes taking turns
(baseline.py); target: a ratio of at most 1.0.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from drake_dcg.benchmarks import baseline as baseline_module
from drake_dcg.cases import load_cases
from drake_dcg.inference import DCG, load_model
from drake_dcg.inference.g3 import G3
from drake_dcg.inference.hybrid import HybridG3DCG
from drake_dcg.language.parser import parse_scored
from drake_dcg.lexicon import load_lexicon
from drake_dcg.resources import bench_cases_path, default_model_dir
from drake_dcg.scene.schema import parse_scene
from drake_dcg.world import WorldModel

# The development cases, found through the package (any working folder), or --cases.
CASES = bench_cases_path()


def synthetic_scene(n: int):
    """n objects on a 2.4 m grid around the robot, each a distinct (colour, type) pair."""
    lex = load_lexicon()
    types = [t for t in lex.types]
    colors = list(lex.colors)
    pairs = [(c, t) for t in types for c in colors][: max(n, 1)]
    spots = [(x, y) for r in range(1, 8) for x in range(-r, r + 1) for y in range(-r, r + 1)
             if max(abs(x), abs(y)) == r]
    objects = []
    for i, (c, t) in enumerate(pairs[:n]):
        x, y = spots[i]
        objects.append({"name": f"{c}_{t}_{i}", "type": t, "color": c, "pose": [2.4 * x, 2.4 * y, 0.0]})
    scene = parse_scene({"workspace": [-20, 20, -20, 20], "objects": objects}, f"synthetic {n}")
    words = {t: lex.types[t].words[0] for t in types}
    o = scene.objects
    say = lambda k: f"the {o[k].color} {words[o[k].type]}"
    instructions = [f"go to {say(0)}", f"face {say(1 % n)}", f"move near {say(0)} and {say(2 % n)}",
                    f"go to the left of {say(3 % n)}", f"touch {say(1 % n)}",
                    f"go near {say(0)} while staying away from {say(n - 1)}"]
    return scene, instructions


def placing_items(scene, world, n_items: int = 4):
    """SPEC 9.8 put clauses in a synthetic scene, each with its parse given (the parser refuses a put
    verb with an object: inference.manipulation_language finds those clauses) and, beside each, "go
    to" the same object in the same scene: the DCG's object-parent variables timed against the
    navigation grounding they sit beside."""
    from drake_dcg.inference.examples import phrase_from_bracketed
    from drake_dcg.scene.graspability import graspable_names

    lex = load_lexicon()
    can = graspable_names(world)
    objs = list(scene.objects)
    movable = [o for o in objs if o.name in can]
    surfaces = [o for o in objs if o.is_surface and o.name not in can]
    word = lambda o: lex.types[o.type].words[0]
    np_ = lambda o: f"(NP (DT the) (JJ {o.color}) (NN {word(o)}))"
    put, go = [], []
    for k in range(min(n_items, len(movable), len(surfaces))):
        x, y = movable[k], surfaces[k % len(surfaces)]
        prep = "(IN on)" if k % 2 == 0 else "(JJ next) (TO to)"
        tree = phrase_from_bracketed(f"(S (VP (VB put) {np_(x)} (PP {prep} {np_(y)})))")
        put.append((f"put the {x.color} {word(x)} on the {y.color} {word(y)}", world, [(tree, 0.0)]))
        text = f"go to the {x.color} {word(x)}"
        go.append((text, world, parse_scored(text, k=5)))
    return put, go


FAILURES: dict[str, int] = {}


def time_model(model, items, repeats: int) -> tuple[float, int]:
    """Median over items of the fastest of `repeats` runs (the machine is shared: the minimum is
    the least disturbed), each run with cold scene caches. Groundings that raise (an error is an
    answer too) are counted in FAILURES, not timed."""
    per_item, evals = [], []
    for instruction, world, parses in items:
        best = None
        for _ in range(repeats):
            model.__dict__.pop("_scene_cache", None)
            model.__dict__.pop("_traj_cache", None)
            try:
                g = model.ground(instruction, world, parses=parses)
            except ValueError:
                FAILURES[model.kind] = FAILURES.get(model.kind, 0) + 1
                break
            best = g.inference_ms if best is None else min(best, g.inference_ms)
            evals.append(g.total_factor_evaluations)
        if best is not None:
            per_item.append(best)
    return (statistics.median(per_item) if per_item else float("nan")), int(np.median(evals) if evals else 0)


def g3_model(n_scenes: int) -> G3:
    from drake_dcg.corpus import generate_examples
    from drake_dcg.corpus.io import load_examples

    records = generate_examples("B", seed=1, n=n_scenes, progress=False)
    examples = load_examples(Path("."), records)
    return G3().fit(examples)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs per case (default 5; the fastest counts: the machine is shared)")
    ap.add_argument("--g3-scenes", type=int, default=30, help="scenes of corpus B to train G3 on")
    ap.add_argument("--sizes", default="4,8,16,32,50",
                    help="object counts of the scaling scenes, comma-separated (default 4,8,16,32,50)")
    ap.add_argument("--cases", type=Path, default=CASES, help="a cases file to time (default: the shipped development cases)")
    ap.add_argument("--baseline", type=Path, metavar="CHECKOUT",
                    help="also time this checkout's DCG on the dev cases, taking turns (e.g. round 1: "
                         "git worktree add /tmp/r1 a4a4e20)")
    ap.add_argument("--baseline-only", action="store_true", help="with --baseline: only that comparison")
    args = ap.parse_args(argv)
    if args.baseline is not None:
        compare(args.baseline, args.cases, max(5, args.repeats))
        if args.baseline_only:
            return 0

    try:
        dcg = load_model(default_model_dir())
    except ValueError as e:
        print(f"no shipped model ({e}); train one with drake_dcg.corpus.train", file=sys.stderr)
        return 1
    hybrid = HybridG3DCG.from_dcg(dcg)
    t0 = time.perf_counter()
    g3 = g3_model(args.g3_scenes)
    print(f"G3 trained on {g3.n_examples_} generated examples in {time.perf_counter() - t0:.1f} s")
    models = {"dcg": dcg, "hybrid": hybrid, "g3": g3}

    if not args.cases.exists():
        print(f"cases file not found: {args.cases}", file=sys.stderr)
        return 2
    cases = load_cases(args.cases)
    dev = [(c.instruction, WorldModel.from_scene(c.scene), parse_scored(c.instruction, k=dcg.k_parses))
           for c in cases]
    print(f"\ndev cases ({len(dev)}): median inference ms (median factor evaluations incl. beam)")
    base = None
    for name, m in models.items():
        ms, ev = time_model(m, dev, args.repeats)
        base = base or ms
        print(f"  {name:7s} {ms:8.2f} ms  x{ms / base:6.1f}  ({ev} factors)")

    sizes = [int(s) for s in args.sizes.split(",")]
    per_size = {name: [] for name in models}
    cand = []
    for n in sizes:
        scene, instructions = synthetic_scene(n)
        world = WorldModel.from_scene(scene)
        items = [(s, world, parse_scored(s, k=dcg.k_parses)) for s in instructions]
        cand.append(n + 2 + 6 * n + 16 * n)  # objects + parts, regions, constraint variables (holding: 2 n)
        for name, m in models.items():
            reps = args.repeats if name != "g3" or n <= 16 else 1
            per_size[name].append(time_model(m, items, reps)[0])
    print(f"\nsynthetic scenes: median inference ms by number of objects {sizes}")
    for name in models:
        print(f"  {name:7s} " + "  ".join(f"{t:9.2f}" for t in per_size[name]))
    n50 = sizes.index(50) if 50 in sizes else len(sizes) - 1
    print(f"\nDCG at {sizes[n50]} objects: {per_size['dcg'][n50]:.2f} ms (target <= 15 ms)")
    scene, _ = synthetic_scene(sizes[-1])
    world = WorldModel.from_scene(scene)
    put, go = placing_items(scene, world)
    if put:  # SPEC 9.8's object-parent variables (on, proximity of an object placed), same run
        put_ms, go_ms = time_model(dcg, put, args.repeats)[0], time_model(dcg, go, args.repeats)[0]
        print(f"DCG put clauses at {sizes[-1]} objects: {put_ms:.2f} ms, 'go to' the same objects {go_ms:.2f} ms, "
              f"ratio {put_ms / go_ms:.2f}x (target <= 15 ms)")
    if FAILURES:
        print(f"groundings that raised (not timed): {FAILURES}")
    slopes = {name: float(np.polyfit(cand, per_size[name], 1)[0]) for name in models}
    print("fitted slope of time vs candidates (ms per candidate), and as a ratio of the DCG's:")
    for name, s in slopes.items():
        ratio = f"x{s / slopes['dcg']:8.1f}" if slopes["dcg"] > 0 else "(DCG slope within noise)"
        print(f"  {name:7s} {s:10.5f}  {ratio}")
    print(f"time at {sizes[n50]} objects as a ratio of the DCG's: "
          + ", ".join(f"{name} x{per_size[name][n50] / per_size['dcg'][n50]:.1f}" for name in models))
    return 0


def compare(checkout: Path, cases: Path, rounds: int) -> None:
    """The DCG's dev-case median, this package's and `checkout`'s, timed taking turns."""
    workers = [baseline_module.Worker(None), baseline_module.Worker(checkout)]
    try:
        (this, fail), (base, base_fail) = baseline_module.ground_medians(workers, cases.resolve(), rounds)
    finally:
        for w in workers:
            w.close()
    print(f"dev cases against {checkout} ({workers[1].package}), same run, taking turns, fastest of {rounds}:")
    print(f"  dcg     this {this:6.2f} ms  baseline {base:6.2f} ms  ratio {this / base:5.2f}x"
          + (f"  (raised: {fail} here, {base_fail} there)" if fail or base_fail else ""))
    print()


if __name__ == "__main__":
    sys.exit(main())
