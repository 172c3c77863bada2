"""`run_eval`: every case of a file grounded, planned, simulated and judged, on any engine.

The cases file is read twice, streaming both times: once to check every line
(bad input fails before any work, naming the line) and to count the cases,
then to feed the workers one case at a time. Results stream to the log as
cases finish; the report lists them in input order. The verdict of a case
(exit code, grounding correct, satisfied, which alternative) is computed in
the worker from the case alone, so it does not depend on the engine or the
number of workers; only the times do.
"""
from __future__ import annotations

import signal
import statistics
import sys
import threading
import time
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from drake_dcg.cases import iter_cases, scene_files
from drake_dcg.evaluation.case_run import CaseTask, ModelSpec, run_case, worker_setup
from drake_dcg.evaluation.log import RunLog, file_digest, files_digest, make_header
from drake_dcg.workers import Done, engine_failure, engine_name, run_tasks

# The keys of a record that make up its verdict (what must agree across engines and worker counts).
VERDICT_KEYS = ("id", "exit_code", "correct", "satisfied", "alternative", "error")
TIME_KEYS = ("total_s", "ground_s", "solve_s", "sim_s")


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a run: the log holds every finished case; `resume` continues it."""

    def __init__(self, done: int, total: int, log: Path | None):
        self.done, self.total, self.log = done, total, log
        if log is not None:
            tail = f"finished cases are in {log}; continue with --resume {log}"
        else:
            tail = "nothing was kept (pass --log F to keep results as cases finish)"
        super().__init__(f"interrupted after {done} of {total} cases: {tail}")


class RunStopped(RuntimeError):
    """The engine failed during a run (a Ray node lost, workers that cannot be replaced): the
    log holds every finished case; `resume` continues it (the CLI exits 6)."""

    def __init__(self, what: str, done: int, total: int, log: Path | None):
        self.what, self.done, self.total, self.log = what, done, total, log
        if log is not None:
            tail = f"the {done} finished case(s) are in {log}; continue with --resume {log}"
        else:
            tail = "nothing was kept (pass --log F to keep results as cases finish, then --resume F)"
        super().__init__(f"the run stopped after {done} of {total} cases: {what}; {tail}")


@dataclass(frozen=True)
class RunSettings:
    workers: int | None = 1   # None with ray: one worker per CPU of the cluster
    ray: str | None = None
    retries: int = 1


def check_cases(path: str | Path) -> list[str]:
    """Every case's id, after checking every line (CaseFormatError names the first bad one)."""
    return [case.id for case in iter_cases(path)]


def _tasks(path: Path, skip: set[int]) -> Iterator[tuple[int, CaseTask]]:
    for i, case in enumerate(iter_cases(path)):
        if i not in skip:
            yield i, CaseTask(i, case.id, case.instruction, case.scene, case.alternatives, case.question,
                              case.refusal)


def run_eval(cases: str | Path, model_dir: str | Path | None = None, *, settings: RunSettings = RunSettings(),
             log: str | Path | None = None, resume: str | Path | None = None, progress: bool = True,
             on_result: Callable[[dict[str, Any]], None] | None = None,
             on_event: Callable[[str, int, int | None], None] | None = None) -> dict[str, Any]:
    """Run every case; the report (summary and per-case records in input order).

    `log` starts a new log (refusing an existing file); `resume` continues one, skipping
    its finished cases. `on_result(record)` is called in input order as results become
    available (resumed cases included). Ctrl-C raises `Interrupted` after the workers stop.
    """
    from drake_dcg.resources import default_model_dir

    cases = Path(cases)
    spec = ModelSpec.from_folder(Path(model_dir) if model_dir else default_model_dir())
    ids = check_cases(cases)
    if not ids:
        from drake_dcg.cases import CaseFormatError

        raise CaseFormatError(f"{cases}: no cases in the file")
    if (settings.workers or 1) > 1 or settings.ray:
        worker_setup(spec)  # a model that cannot load is bad input here, not a failure in every worker
    header = make_header(cases, file_digest(cases), spec.name, spec.digest, len(ids),
                         files_digest(scene_files(cases)))
    runlog = None
    if resume is not None:
        runlog = RunLog.resume(resume, header)
    elif log is not None:
        runlog = RunLog.create(log, header)
    records: dict[int, dict[str, Any]] = dict(runlog.done) if runlog else {}
    bar = _bar(len(ids), len(records)) if progress else None
    ordered = _InOrder(on_result)
    for i in sorted(records):
        ordered.add(records[i])
    t0 = time.perf_counter()
    fresh = 0
    previous_term = _sigterm_interrupts()
    try:
        outcomes = run_tasks(run_case, _tasks(cases, set(records)), setup=worker_setup, setup_arg=spec,
                             workers=settings.workers, ray=settings.ray, retries=settings.retries,
                             on_event=on_event, indexed=True)
        with closing(outcomes):
            for o in outcomes:
                rec = _record(o, ids)
                if runlog:
                    runlog.append(rec)
                records[rec["index"]] = rec
                fresh += 1
                ordered.add(rec)
                if bar is not None:
                    ok = sum(r.get("satisfied", False) for r in records.values())
                    bar.set_postfix_str(f"success {100.0 * ok / len(records):.1f} %", refresh=False)
                    bar.update()
    except KeyboardInterrupt:
        kept = runlog.path if runlog and runlog.path.is_file() else None  # a log whose header failed is gone
        raise Interrupted(len(records), len(ids), kept) from None
    except Exception as e:
        what = engine_failure(e)
        if what is None:
            raise
        kept = runlog.path if runlog and runlog.path.is_file() else None
        raise RunStopped(what, len(records), len(ids), kept) from None
    finally:
        if bar is not None:
            bar.close()
        if previous_term is not None:
            signal.signal(signal.SIGTERM, previous_term)
    wall = time.perf_counter() - t0
    report = summarise([records[i] for i in sorted(records)])
    report.update(cases_file=str(cases), model=spec.name, model_sha256=spec.digest,
                  engine={"name": engine_name(settings.workers, settings.ray), "workers": settings.workers,
                          "ray": settings.ray},
                  wall_s=round(wall, 3), cases_run=fresh,
                  cases_per_min=round(60.0 * fresh / wall, 2) if wall > 0 and fresh else None,
                  log=str(runlog.path) if runlog and runlog.path.is_file() else None,
                  log_error=runlog.failure if runlog else None)
    report["cases"] = [records[i] for i in sorted(records)]
    return report


def _sigterm_interrupts():
    """While a run is under way, SIGTERM (a batch system's or `kill`'s stop) ends it like Ctrl-C:
    workers stopped, log consistent. Returns the previous handler (None off the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def stop(signum, frame):
        raise KeyboardInterrupt

    return signal.signal(signal.SIGTERM, stop)


def _record(o, ids: list[str]) -> dict[str, Any]:
    if isinstance(o, Done):
        rec = dict(o.value)
        rec.setdefault("error", None)
    else:
        rec = {"index": o.index, "id": ids[o.index], "exit_code": None, "correct": False, "satisfied": False,
               "alternative": None, "failure": None, "error": o.error, "worker_lost": o.worker_lost}
    rec["attempts"] = o.attempts
    return rec


def summarise(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Grounding accuracy, end-to-end success rate, exit codes and time percentiles."""
    n = len(records)
    correct = sum(bool(r.get("correct")) for r in records)
    satisfied = sum(bool(r.get("satisfied")) for r in records)
    codes: dict[str, int] = {}
    for r in records:
        key = "error" if r.get("exit_code") is None else str(r["exit_code"])
        codes[key] = codes.get(key, 0) + 1
    times = {}
    for key in TIME_KEYS:
        xs = [r["times"][key] for r in records if key in (r.get("times") or {})]
        times[key] = {"median": _quantile(xs, 0.5), "p90": _quantile(xs, 0.9)} if xs else None
    asked = [r for r in records if r.get("expected_question")]  # SPEC 9.7: cases whose answer is a question
    return {"n": n, "correct": correct, "accuracy": correct / n if n else 0.0,
            "satisfied": satisfied, "success_rate": satisfied / n if n else 0.0,
            "exit_codes": dict(sorted(codes.items())), "errors": codes.get("error", 0), "times": times,
            "questions": {"expected": len(asked), "asked_right": sum(bool(r.get("correct")) for r in asked),
                          "asked": sum(r.get("question") is not None for r in records)}}


def _quantile(xs: list[float], q: float) -> float:
    if len(xs) == 1:
        return round(float(xs[0]), 4)
    return round(float(statistics.quantiles(xs, n=100, method="inclusive")[int(round(q * 100)) - 1]), 4)


def verdicts(report: dict[str, Any]) -> list[tuple]:
    """The per-case verdicts of a report, for comparing runs (times left out)."""
    return [tuple(r.get(k) for k in VERDICT_KEYS) for r in report["cases"]]


class _InOrder:
    """Calls back with records in index order, holding back only those that finished early."""

    def __init__(self, callback):
        self.callback, self.next, self.waiting = callback, 0, {}

    def add(self, rec: dict[str, Any]) -> None:
        if self.callback is None:
            return
        self.waiting[rec["index"]] = rec
        while self.next in self.waiting:
            self.callback(self.waiting.pop(self.next))
            self.next += 1


def _bar(total: int, initial: int):
    from tqdm import tqdm

    # disable=None: drawn on a terminal, silent in pipes and CI logs.
    return tqdm(total=total, initial=initial, desc="eval", unit="case", file=sys.stderr, dynamic_ncols=True,
                disable=None,
                bar_format="{desc}: {n_fmt}/{total_fmt} cases |{bar}| {postfix} [{elapsed} elapsed, "
                           "{remaining} left]")
