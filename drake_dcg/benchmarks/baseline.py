"""Another revision's code, timed beside this one in the same run (`--baseline CHECKOUT`).

A speed target such as "parse no slower than round 1" only means something on one
machine at one moment: the machine is shared, and its load changes from minute to
minute. So `bench parse` and `bench inference` can time a second checkout (for round 1:
`git worktree add /tmp/r1 a4a4e20`) in the same run: two worker processes, one
importing this package and one importing the checkout's, take turns timing the same
sentences or cases, pass after pass, so both see the same load; the figures are each
side's median and their ratio.

The worker asks only for what both revisions have (`parse`, `parse_scored`,
`load_cases`, `WorldModel.from_scene`, `load_model(default_model_dir())`, and
`Grounding.inference_ms`), so any revision since round 1 can be the baseline.
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

WORKER = r'''
import json, sys, time
state = {}
for line in sys.stdin:
    req = json.loads(line)
    op = req["op"]
    if op == "where":
        import drake_dcg
        out = {"package": drake_dcg.__file__}
    elif op == "parse":
        from drake_dcg.language.parser import parse, tokenize
        fn = tokenize if req.get("tokenize") else parse
        for s in req["sentences"]:
            fn(s)  # warm: the grammar is built once per lexicon, outside the timing
        times = []
        for _ in range(req["passes"]):
            t = time.perf_counter()
            for s in req["sentences"]:
                fn(s)
            times.append(1e3 * (time.perf_counter() - t) / len(req["sentences"]))
        out = {"ms": times}
    elif op == "ground":
        if "dev" not in state:
            from drake_dcg.cases import load_cases
            from drake_dcg.inference import load_model
            from drake_dcg.language.parser import parse_scored
            from drake_dcg.resources import default_model_dir
            from drake_dcg.world import WorldModel
            model = load_model(default_model_dir())
            dev = [(c.instruction, WorldModel.from_scene(c.scene), parse_scored(c.instruction, k=model.k_parses))
                   for c in load_cases(req["cases"])]
            state["dev"] = (model, dev)
        model, dev = state["dev"]
        ms = []
        for instruction, world, parses in dev:  # each grounding with cold scene caches, as bench inference
            model.__dict__.pop("_scene_cache", None)
            model.__dict__.pop("_traj_cache", None)
            try:
                ms.append(model.ground(instruction, world, parses=parses).inference_ms)
            except ValueError:
                ms.append(None)
        out = {"ms": ms}
    else:
        out = {"error": f"unknown op {op}"}
    sys.stdout.write(json.dumps(out) + "\n")
    sys.stdout.flush()
'''


class Worker:
    """A process timing one revision's code: `root` a checkout's top folder, None for this package."""

    def __init__(self, root: Path | None):
        env = dict(os.environ)
        if root is None:
            env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        else:
            root = Path(root).resolve()
            if not (root / "drake_dcg" / "__init__.py").exists():
                raise SystemExit(f"--baseline {root}: not a checkout of drake_dcg (no drake_dcg/__init__.py); "
                                 f"make one with e.g. `git worktree add /tmp/r1 a4a4e20`")
            env["PYTHONPATH"] = str(root)
            env["DRAKE_DCG_RESOURCE_ROOT"] = str(root)  # its own model and scenes
        self.root = root
        # `python -c` puts the working folder first on the path: the checkout's own, or a neutral one
        cwd = str(root) if root else tempfile.gettempdir()
        self.proc = subprocess.Popen([sys.executable, "-c", WORKER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     env=env, text=True, cwd=cwd)
        self.package = self.ask({"op": "where"})["package"]
        import drake_dcg

        expected = root / "drake_dcg" / "__init__.py" if root is not None else Path(drake_dcg.__file__)
        if Path(self.package).resolve() != expected.resolve():
            raise SystemExit(f"timing worker for {root or 'this package'}: imported {self.package}, "
                             f"not {expected}")

    def ask(self, request: dict) -> dict:
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise SystemExit(f"the timing worker for {self.root or 'this package'} stopped (exit {self.proc.wait()})")
        return json.loads(line)

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=60)


def alternate(workers: list[Worker], request: dict, rounds: int) -> list[list]:
    """Each worker's answers to `request`, asked `rounds` times in turn (the order flipped each
    round, so neither side always runs just after the other)."""
    out: list[list] = [[] for _ in workers]
    for r in range(rounds):
        order = range(len(workers)) if r % 2 == 0 else reversed(range(len(workers)))
        for i in order:
            out[i].append(workers[i].ask(request)["ms"])
    return out


def parse_medians(workers: list[Worker], sentences: list[str], passes: int, rounds: int = 5,
                  tokenize: bool = False) -> list[float]:
    """Each worker's median (over every pass of every round) of the mean ms per sentence."""
    per = max(1, passes // rounds)
    answers = alternate(workers, {"op": "parse", "sentences": sentences, "passes": per, "tokenize": tokenize},
                        rounds)
    return [statistics.median(t for a in ans for t in a) for ans in answers]


def ground_medians(workers: list[Worker], cases: Path, rounds: int) -> list[tuple[float, int]]:
    """Each worker's median over the cases of the fastest of `rounds` groundings, and how many
    cases raised (an error is an answer too; not timed)."""
    answers = alternate(workers, {"op": "ground", "cases": str(cases)}, rounds)
    out = []
    for ans in answers:
        per_case = list(zip(*ans))
        best = [min(t) for t in per_case if all(x is not None for x in t)]
        out.append((statistics.median(best) if best else float("nan"),
                    sum(1 for t in per_case if any(x is None for x in t))))
    return out
