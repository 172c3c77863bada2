"""The paper's experiments: each writes a markdown table (with the paper's
number beside ours), the numbers as JSON and PNG plots into an output folder.

`run(name, out_dir, quick=False)` runs one experiment ("all" runs every one
and writes `results.md` joining their tables). `quick` shrinks sizes for
smoke tests. Corpora come from models/corpora (shipped) or are generated.
"""
from __future__ import annotations

import importlib
import time
from pathlib import Path

from drake_dcg.experiments.common import ExperimentError

# name -> module under drake_dcg.experiments (each has run(out_dir, *, quick) -> Path)
REGISTRY = {
    "accuracy": "accuracy",
    "runtime": "runtime",
    "evaluations": "evaluations",
    "conjunction": "conjunction",
    "transfer": "transfer",
    "dynamic": "dynamic",
}

__all__ = ["REGISTRY", "run", "ExperimentError"]


def run(name: str, out_dir: str | Path, *, quick: bool = False) -> Path:
    """Run experiment `name` (or "all") into out_dir; returns the markdown file written."""
    out_dir = Path(out_dir)
    if name == "all":
        return _run_all(out_dir, quick)
    if name not in REGISTRY:
        raise ExperimentError(f"unknown experiment '{name}' (known: {', '.join(REGISTRY)}, all)")
    module = importlib.import_module(f"drake_dcg.experiments.{REGISTRY[name]}")
    out_dir.mkdir(parents=True, exist_ok=True)
    return module.run(out_dir, quick=quick)


def _run_all(out_dir: Path, quick: bool) -> Path:
    """Every experiment; one results.md and one results.json (plots stay beside them)."""
    import json

    parts, timing, numbers = [], [], {}
    for name in REGISTRY:
        t0 = time.perf_counter()
        try:
            md = run(name, out_dir, quick=quick)
            parts.append(md.read_text(encoding="utf-8"))
            md.unlink()
            js = md.with_suffix(".json")
            numbers[name] = json.loads(js.read_text(encoding="utf-8"))
            js.unlink()
        except Exception as e:  # one broken experiment does not hide the others' results
            parts.append(f"## {name}\n\nFailed: {type(e).__name__}: {e}\n")
            numbers[name] = {"error": f"{type(e).__name__}: {e}"}
        timing.append(f"{name} {time.perf_counter() - t0:.0f} s")
    out_dir.mkdir(parents=True, exist_ok=True)
    from drake_dcg.corpus.io import write_json

    write_json(out_dir / "results.json", numbers)
    path = out_dir / "results.md"
    header = ("# Results: drake_dcg against the paper\n\n"
              "Howard, Tellex, Roy, \"A Natural Language Planner Interface for Mobile Manipulators\", "
              "ICRA 2014. Regenerate with `drake_dcg.experiments.run(\"all\", \"docs\")`.\n\n"
              f"Run times: {', '.join(timing)}.\n\n")
    path.write_text(header + "\n\n".join(parts), encoding="utf-8")
    return path
