"""How fast end-to-end evaluation runs on each engine (not a test): cases per minute for
1 worker, 2 local worker processes and a local Ray with 2 CPUs, on the same cases in the
same run, as ratios to 1 worker (target on a 2-core machine: >= 1.7x with 2 workers),
and the time per case that Ray adds over local processes.

Each engine runs in a fresh Python process with the same environment (one BLAS/OpenMP
thread per worker, as the engines give their workers), so none inherits another's warm
caches or thread pools. Figures per engine: wall time (start-up included), start-up
(until the first case is handed out: worker processes spawned, model loaded), cases per
minute after start-up, and the dispatch overhead per case: wall after start-up x workers
/ cases, less the mean time a worker spent in a case. Verdicts must agree across engines
(checked; exit 1 if not). The machine's load average is printed beside the figures: on a
shared machine the ratios are what matters.

    drake-dcg bench eval [--cases F] [--n 24] [--no-ray] [--json F]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drake_dcg.cases import copy_cases

# The development and probe cases of a checkout (run from its top folder), or --cases.
DEFAULT_CASES = Path("tests") / "data" / "cases" / "probe.jsonl"
ENGINES = {"1 worker": {"workers": 1}, "2 local workers": {"workers": 2},
           "Ray local, 2 CPUs": {"workers": 2, "ray": "local"}}
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _one(cases: Path, engine: str) -> dict:
    """Run one engine here; the figures as a dict (the parent process reads them as JSON)."""
    from drake_dcg.evaluation.runner import RunSettings, run_eval, verdicts

    first = []
    t0 = time.perf_counter()

    def on_event(kind, index, pid):
        if kind == "start" and not first:
            first.append(time.perf_counter() - t0)

    report = run_eval(cases, settings=RunSettings(**ENGINES[engine]), progress=False, on_event=on_event)
    wall = time.perf_counter() - t0
    startup = first[0] if first else 0.0
    n = report["n"]
    slots = ENGINES[engine]["workers"]
    busy = sum(c["times"]["total_s"] for c in report["cases"] if c.get("times")) / n
    steady = wall - startup
    return {"engine": engine, "n": n, "wall_s": round(wall, 2), "startup_s": round(startup, 2),
            "cases_per_min": round(60.0 * n / wall, 2), "cases_per_min_after_startup": round(60.0 * n / steady, 2),
            "mean_case_s": round(busy, 3), "overhead_per_case_s": round(steady * slots / n - busy, 3),
            "verdicts": [list(v) for v in verdicts(report)]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=Path, default=DEFAULT_CASES, help="cases file to run (default: the shipped benchmark cases)")
    ap.add_argument("--n", type=int, default=24, help="how many cases of the file (default 24)")
    ap.add_argument("--no-ray", action="store_true", help="leave out the Ray engine")
    ap.add_argument("--json", type=Path, default=None, help="write the figures as JSON")
    ap.add_argument("--one", choices=list(ENGINES), help=argparse.SUPPRESS)  # internal: one engine, JSON out
    args = ap.parse_args(argv)
    if not args.cases.exists():
        print(f"cases file not found: {args.cases} (run from a checkout or pass --cases)", file=sys.stderr)
        return 2
    if args.one:
        print(json.dumps(_one(args.cases, args.one)))
        return 0
    engines = [e for e in ENGINES if not (args.no_ray and "Ray" in e)]
    if not args.no_ray:
        try:
            import ray  # noqa: F401
        except ImportError:
            print("ray is not installed (pip install 'drake_dcg[ray]'); use --no-ray", file=sys.stderr)
            return 2
    rows = []
    with tempfile.TemporaryDirectory(prefix="drake_dcg_bench_eval_") as tmp:
        cases = copy_cases(args.cases, Path(tmp) / "cases.jsonl", args.n)
        env = dict(os.environ, **{k: os.environ.get(k, v) for k, v in ONE_THREAD.items()})
        for engine in engines:
            load = os.getloadavg()[0]
            out = subprocess.run([sys.executable, "-m", "drake_dcg.benchmarks.eval", "--cases", str(cases),
                                  "--one", engine], env=env, capture_output=True, text=True, check=False)
            if out.returncode != 0:
                print(out.stderr, file=sys.stderr)
                return 1
            row = json.loads(out.stdout.strip().splitlines()[-1])
            row["load_average_before"] = round(load, 2)
            rows.append(row)
            print(f"{engine:18s} {row['n']} cases in {row['wall_s']:6.1f} s (start-up {row['startup_s']:4.1f} s): "
                  f"{row['cases_per_min']:6.1f} cases/min, {row['cases_per_min_after_startup']:6.1f} after start-up; "
                  f"mean case {row['mean_case_s']:.2f} s, overhead {row['overhead_per_case_s']:+.3f} s/case "
                  f"(load {load:.1f})", flush=True)
    base = rows[0]
    summary = {"n": base["n"], "cases": str(args.cases), "engines": {}}
    for r in rows:
        summary["engines"][r["engine"]] = {
            **{k: r[k] for k in ("wall_s", "startup_s", "cases_per_min", "cases_per_min_after_startup",
                                 "mean_case_s", "overhead_per_case_s", "load_average_before")},
            "ratio_to_1_worker": round(r["cases_per_min"] / base["cases_per_min"], 3),
            "ratio_to_1_worker_after_startup": round(r["cases_per_min_after_startup"]
                                                     / base["cases_per_min_after_startup"], 3)}
    by = {r["engine"]: r for r in rows}
    if "Ray local, 2 CPUs" in by:
        ray_row, local = by["Ray local, 2 CPUs"], by["2 local workers"]
        summary["ray_overhead_per_case_s"] = round(ray_row["overhead_per_case_s"] - local["overhead_per_case_s"], 3)
        summary["ray_extra_startup_s"] = round(ray_row["startup_s"] - local["startup_s"], 2)
    summary["verdicts_agree"] = all(r["verdicts"] == base["verdicts"] for r in rows)
    print(json.dumps(summary, indent=2))
    if args.json:
        args.json.write_text(json.dumps({"summary": summary, "runs": rows}, indent=2) + "\n", encoding="utf-8")
    return 0 if summary["verdicts_agree"] else 1


if __name__ == "__main__":
    sys.exit(main())
