"""How cost grows with the scene (not a test): large sampled scenes, 50 to 2,000 objects.

For each size, in a fresh process (so peak memory is that size's own), on
`sampler.sample_large_scene` (a jittered grid, the robot at the origin, the
red box and the blue barrel 4 m ahead) and the instruction "move near the red
box and the blue barrel":

- load: reading and validating the scene file (`scene.schema.load_scene`);
- inference: grounding alone, the fastest of 3 runs with cold scene caches;
- plan: `planner.plan`, its planning-plant Build time alone beside it;
- no-sim run: inference + plan + the sampled recording + the judge
  (`drake-dcg run --no-sim` without process start-up);
- sim: `execution.simulate`, and the simulation diagram's Build alone;
- run: inference + plan + sim + judge (`drake-dcg run`);
- peak memory of the process (ru_maxrss).

Every figure is also printed as a ratio to the 50-object case of the same
run. Targets (issue 15): no-sim run at 400 within 2x of 50; run at 400 under
15 s; inference at 2,000 <= 100 ms; load at 2,000 <= 1 s.

    drake-dcg bench scale [--sizes 50,150,400,1000,2000] [--json FILE] [--plot FILE.png]
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

INSTRUCTION = "move near the red box and the blue barrel"
SIZES = (50, 150, 400, 1000, 2000)
COLUMNS = (("load_s", "load"), ("inference_ms", "inference"), ("plan_s", "plan"), ("plan_build_s", "plan Build"),
           ("nosim_run_s", "no-sim run"), ("sim_s", "sim"), ("sim_build_s", "sim Build"), ("run_s", "run"),
           ("peak_mb", "peak MB"))


def measure(n: int, seed: int = 0) -> dict:
    """Every figure of one size, in this process."""
    import yaml

    from drake_dcg.execution import judge, recording_from_plan, simulate
    from drake_dcg.inference import load_model
    from drake_dcg.planning import relevance
    from drake_dcg.planning.planner import plan
    from drake_dcg.resources import default_model_dir
    from drake_dcg.scene import build
    from drake_dcg.scene.sampler import sample_large_scene
    from drake_dcg.scene.schema import load_scene
    from drake_dcg.world import WorldModel

    out: dict = {"objects": n}
    sampled = sample_large_scene(seed, n)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.yaml"
        path.write_text(yaml.safe_dump(sampled.to_dict(), sort_keys=False), encoding="utf-8")
        t = time.perf_counter()
        scene = load_scene(path)
        out["load_s"] = time.perf_counter() - t
    world = WorldModel.from_scene(scene)
    model = load_model(default_model_dir())
    model.ground(INSTRUCTION, WorldModel.from_scene(sample_large_scene(seed, 4)))  # warm the model, not the scene
    times = []
    for _ in range(3):
        model.__dict__.pop("_scene_cache", None)
        t = time.perf_counter()
        grounding = model.ground(INSTRUCTION, world)
        times.append(time.perf_counter() - t)
    inference_s = min(times)
    out["inference_ms"] = 1e3 * inference_s
    constraints = [c for c, _ in grounding.constraints]
    out["constraints"] = len(constraints)
    build.clear_planning_cache()
    b0 = build.BUILD_STATS["planning_build_s"]
    t = time.perf_counter()
    result = plan(world, constraints)
    out["plan_s"] = time.perf_counter() - t
    out["plan_build_s"] = build.BUILD_STATS["planning_build_s"] - b0
    out["plan_ok"] = bool(result.success)
    if not result.success:
        out["message"] = result.message
        out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        return out
    t = time.perf_counter()
    verdict = judge(recording_from_plan(scene, result), constraints, scene)
    out["nosim_run_s"] = inference_s + out["plan_s"] + time.perf_counter() - t
    out["nosim_satisfied"] = bool(verdict.satisfied)
    t = time.perf_counter()
    recording = simulate(scene, result)
    out["sim_s"] = time.perf_counter() - t
    t = time.perf_counter()
    verdict = judge(recording, constraints, scene)
    out["run_s"] = inference_s + out["plan_s"] + out["sim_s"] + time.perf_counter() - t
    out["satisfied"] = bool(verdict.satisfied)
    far = relevance.anchored_for_simulation(scene, result)
    out["simulated_objects"] = n - len(far)
    from pydrake.systems.framework import DiagramBuilder

    t = time.perf_counter()
    builder = DiagramBuilder()
    parts = build.add_scene_to_builder(builder, scene, unreachable=far)
    build.hold_robot_still(builder, parts)
    builder.Build().CreateDefaultContext()
    out["sim_build_s"] = time.perf_counter() - t
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return out


def _child(n: int, seed: int) -> dict:
    """measure(n) in a fresh interpreter (its own peak memory, no caches from other sizes)."""
    cmd = [sys.executable, "-m", "drake_dcg.benchmarks.scale", "--one", str(n), "--seed", str(seed)]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    if proc.returncode != 0:
        return {"objects": n, "error": (proc.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def table(rows: list[dict]) -> str:
    """Markdown: each figure, and its ratio to the smallest size of the run."""
    base = rows[0]
    head = "| objects | " + " | ".join(label for _, label in COLUMNS) + " |"
    lines = [head, "|" + "---:|" * (len(COLUMNS) + 1)]
    for r in rows:
        cells = []
        for key, _ in COLUMNS:
            v, b = r.get(key), base.get(key)
            if v is None:
                cells.append("-")
                continue
            ratio = f" ({v / b:.1f}x)" if b and r is not base else ""
            cells.append(f"{v:.0f}{ratio}" if key in ("inference_ms", "peak_mb") else f"{v:.2f}{ratio}")
        lines.append(f"| {r['objects']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def targets(rows: list[dict]) -> list[str]:
    """Issue 15's targets, each met or not, with the figures."""
    by = {r["objects"]: r for r in rows}
    out = []

    def check(label, ok, text):
        out.append(f"- {'met' if ok else 'NOT met'}: {label} ({text})")

    if 50 in by and 400 in by and by[50].get("nosim_run_s") and by[400].get("nosim_run_s"):
        ratio = by[400]["nosim_run_s"] / by[50]["nosim_run_s"]
        check("no-sim run at 400 within 2x of 50", ratio <= 2.0, f"{ratio:.2f}x")
    if 400 in by and by[400].get("run_s"):
        check("run at 400 under 15 s", by[400]["run_s"] < 15.0, f"{by[400]['run_s']:.1f} s")
    if 2000 in by and by[2000].get("inference_ms") is not None:
        check("inference at 2,000 <= 100 ms", by[2000]["inference_ms"] <= 100.0, f"{by[2000]['inference_ms']:.0f} ms")
    if 2000 in by and by[2000].get("load_s") is not None:
        check("load at 2,000 <= 1 s", by[2000]["load_s"] <= 1.0, f"{by[2000]['load_s']:.2f} s")
    return out


def plot(rows: list[dict], path: str | Path) -> None:
    """Time of each stage against the number of objects (log-log), with the linear reference."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ns = [r["objects"] for r in rows]
    for key, label in COLUMNS:
        if key == "peak_mb":
            continue
        pts = [(r["objects"], r[key] / (1e3 if key == "inference_ms" else 1.0)) for r in rows if r.get(key)]
        if pts:
            ax.plot(*zip(*pts), marker="o", label=label)
    ref = rows[0].get("nosim_run_s")
    if ref:
        ax.plot(ns, [ref * n / ns[0] for n in ns], "k:", label="linear from 50 (no-sim run)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("objects in the scene")
    ax.set_ylabel("seconds")
    ax.set_title(f'"{INSTRUCTION}"')
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default=",".join(map(str, SIZES)), help="object counts (the first is the baseline)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the generated scenes (default 0)")
    ap.add_argument("--json", help="write the figures to this JSON file")
    ap.add_argument("--plot", help="write a PNG plot of time against objects")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)  # child process: one size, JSON on stdout
    args = ap.parse_args(argv)
    if args.one is not None:
        print(json.dumps(measure(args.one, args.seed)))
        return 0
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    rows = []
    for n in sizes:
        r = _child(n, args.seed)
        rows.append(r)
        print(f"{n} objects: " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                                           for k, v in r.items() if k != "objects"), flush=True)
    ok = [r for r in rows if "error" not in r]
    if ok:
        print()
        print(table(ok))
        print()
        print("\n".join(targets(ok)))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2), encoding="utf-8")
    if args.plot and ok:
        plot(ok, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
