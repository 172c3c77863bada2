"""Shared pieces of the experiments: corpora on demand, model classes, timing, tables, plots."""
from __future__ import annotations

import contextlib
import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from drake_dcg.corpus.generator import generate
from drake_dcg.corpus.io import write_json
from drake_dcg.resources import models_dir

DEV_CASES = "tests/data/cases/freeform.jsonl"


class ExperimentError(ValueError):
    """An experiment that cannot run (unknown name, a missing model kind)."""


# Where the experiments' expensive per-item work runs (corpus generation, end-to-end runs):
# drake_dcg.workers' `workers` / `ray`, set for one `experiments.run` by `scale(...)`.
SCALE: dict[str, Any] = {"workers": 2, "ray": None}


@contextlib.contextmanager
def scale(workers: int | None = 2, ray: str | None = None):
    """Run the experiments inside on `workers` local processes or on Ray (`ray` address)."""
    saved = dict(SCALE)
    SCALE.update(workers=workers, ray=ray)
    try:
        yield
    finally:
        SCALE.clear()
        SCALE.update(saved)


def shipped_corpus(name: str) -> Path:
    return models_dir() / "corpora" / f"corpus_{name.lower()}.jsonl"


def cache_dir() -> Path:
    """Where generated corpora are kept between runs (DRAKE_DCG_CACHE, else the temp folder)."""
    return Path(os.environ.get("DRAKE_DCG_CACHE") or Path(tempfile.gettempdir()) / "drake_dcg_cache")


def generator_digest() -> str:
    """A short hash of the generator's code and the lexicon: a cached corpus is reused only if both match."""
    import hashlib
    import json

    from drake_dcg.lexicon import load_lexicon

    h = hashlib.sha256()
    for f in sorted((Path(__file__).resolve().parents[1] / "corpus").glob("*.py")):
        h.update(f.read_bytes())
    h.update(json.dumps(load_lexicon().raw, sort_keys=True, default=str).encode())
    return h.hexdigest()[:10]


def corpus_path(name: str, out_dir: Path | None = None, *, n: int | None = None, workers: int | None = None,
                seed: int = 0) -> Path:
    """The shipped corpus file if there is one (full size), else generate it once into the cache.

    Generation is deterministic, so a cached file is the same corpus; it is rewritten atomically.
    """
    shipped = shipped_corpus(name)
    if n is None and seed == 0 and shipped.exists():
        return shipped
    path = cache_dir() / (f"corpus_{name.lower()}_seed{seed}" + ("" if n is None else f"_n{n}")
                          + f"_{generator_digest()}.jsonl")
    if not path.exists():
        generate(name, path, workers=SCALE["workers"] if workers is None else workers, ray=SCALE["ray"],
                 n=n, seed=seed, progress=False)
    return path


def dev_cases_path() -> Path:
    """The people-written dev cases (tests/data of a checkout)."""
    here = Path(__file__).resolve().parents[2] / DEV_CASES
    return here if here.exists() else Path(DEV_CASES)


def end_to_end_case_files() -> list[Path]:
    """Every case file the end-to-end experiment runs: tests/data/cases/*.jsonl of the checkout,
    the shared cases beside it (../shared/cases), and the folders in DRAKE_DCG_CASES_DIRS;
    smallest file first."""
    folders = [dev_cases_path().parent, Path(__file__).resolve().parents[3] / "shared" / "cases"]
    folders += [Path(d) for d in os.environ.get("DRAKE_DCG_CASES_DIRS", "").split(os.pathsep) if d]
    files: dict[Path, None] = {}
    for folder in folders:
        for f in sorted(folder.glob("*.jsonl")) if folder.is_dir() else []:
            files[f.resolve()] = None
    # Smallest first: an interrupted run has then finished the most files.
    return sorted(files, key=lambda f: f.stat().st_size)


def probe_case_files() -> list[Path]:
    """Other people-style case files beside the dev cases (probe*.jsonl), if present."""
    return sorted(dev_cases_path().parent.glob("probe*.jsonl"))


def model_available(kind: str) -> str | None:
    """None if the model class imports, else why not."""
    from drake_dcg.corpus.training import model_class

    try:
        model_class(kind)
    except (ImportError, AttributeError, KeyError) as e:
        return f"{type(e).__name__}: {e}"
    return None


def timed(fn: Callable[[], Any], repeats: int = 5) -> tuple[float, Any]:
    """Median wall time in ms of fn() over repeats (after one warm-up), and the last result."""
    out = fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times), out


def timed_fresh_candidates(g3, instruction: str, world, parses, space, repeats: int) -> float:
    """G3's grounding time when it must build its trajectory candidates anew, as for a new scene (ms)."""
    def fresh():
        g3.__dict__.pop("_traj_cache", None)
        return g3.ground(instruction, world, parses=parses, space=space)

    ms, _ = timed(fresh, repeats)
    return ms


def pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:.2f} %"


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A GitHub markdown table."""
    out = ["| " + " | ".join(str(h) for h in headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def write_report(out_dir: Path, name: str, title: str, body: str, data: dict[str, Any]) -> Path:
    """out_dir/<name>.md (the table and notes) and out_dir/<name>.json (the numbers); plots beside them."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / f"{name}.md"
    tmp = md.with_suffix(".md.tmp")
    tmp.write_text(f"## {title}\n\n{body.strip()}\n", encoding="utf-8")
    tmp.replace(md)
    write_json(out_dir / f"{name}.json", _jsonable(data))
    return md


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if hasattr(x, "item") and callable(x.item):  # numpy scalars
        return x.item()
    return x


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
