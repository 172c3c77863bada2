"""The paper's experiments: each writes a markdown table (with the paper's
number beside ours), the numbers as JSON and PNG plots into an output folder.

`run(name, out_dir, quick=False)` runs one experiment ("all" runs every one
and writes `results.md` joining their tables). `quick` shrinks sizes for
smoke tests; `workers` / `ray` say where corpus generation and end-to-end
runs go (drake_dcg.workers: local processes or a Ray address). Corpora come from models/corpora (shipped) or are generated.
"""
from __future__ import annotations

import importlib
import time
from pathlib import Path

from drake_dcg.experiments.common import ExperimentError, scale

# name -> module under drake_dcg.experiments (each has run(out_dir, *, quick) -> Path)
REGISTRY = {
    "corpora": "corpora",
    "accuracy": "accuracy",
    "runtime": "runtime",
    "evaluations": "evaluations",
    "conjunction": "conjunction",
    "transfer": "transfer",
    "dynamic": "dynamic",
    "sequences": "sequences",
    "endtoend": "endtoend",
    "unaligned": "unaligned",
    "coverage": "coverage",  # issue 20: every generated case learned from its set alone
    "unions": "unions",  # issue 10: k alternatives, DCG against G3's power set
    "pickplace": "pickplace",  # issue 19: sampled schema-3 scenes, friction grasps, judged
}

__all__ = ["REGISTRY", "run", "ExperimentError"]


def run(name: str, out_dir: str | Path, *, quick: bool = False, workers: int | None = 2,
        ray: str | None = None) -> Path:
    """Run experiment `name` (or "all") into out_dir; returns the markdown file written."""
    with scale(workers, ray):
        return _run(name, Path(out_dir), quick)


def _run(name: str, out_dir: Path, quick: bool) -> Path:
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
            md = _run(name, out_dir, quick)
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
    path.write_text(header + "\n\n".join(parts) + "\n\n" + DIFFERENCES, encoding="utf-8")
    return path


DIFFERENCES = """## Where we differ from the paper, and why

- **Accuracy above the paper's (Tables II, III).** Our corpora and the people-written dev cases
  share one lexicon and grammar (SPEC section 3), and the generator's grammar was written to cover
  the constructions people use (it does not copy the dev sentences), so every dev sentence parses
  and its words were seen in training. We cannot say how much of the paper's gap on its people's
  instructions came from words or constructions outside its grammar; ours has no such cases. Our
  17 dev cases are few (one case is 5.9 points); the maintainers' larger probe sets (76, 197,
  313 and 432 cases, the last two written by testers who never saw the generator, over new
  scenes) give the same 100 % for DCG. Corpus B's held-out test split (unseen scenes) comes from
  the same grammar, so 100 % there measures generalisation to new worlds and new word
  combinations, not to new phrasings.
- **G3 below the paper on corpus A's training split.** See the accuracy section: G3 scores whole
  end poses, which often fit several objects equally ("away from", "face"); the per-constraint
  factors of DCG do not have this problem.
- **Runtime.** Our factors are vectorised numpy over all candidate groundings of a phrase, so a DCG
  grounding costs about a millisecond whatever n (1..12), and G3's scoring of 2^n pre-built
  candidates stays cheap until n ~ 9. We take the paper's 88 % saving at n = 6 to include G3's
  per-trajectory work; with our candidates built per instruction (an end pose per subset of the constraints) the
  saving at n = 6 is above 95 %. The paper's absolute times come from other hardware and a
  different implementation; compare shapes, not values.
- **Conjunction in 50 objects.** A few ms against the paper's ~25 ms, for the same reason.
- **Table I.** Our counts are for our symbol spaces (the paper's small space and the full SPEC
  space). We do not reproduce the paper's absolute counts, which depend on its own space and
  world; the comparison is how the counts grow per phrase (DCG: candidates of one phrase given its
  children; the hybrid and G3: products over the children's alternatives).
"""
