"""End to end: the shipped model on every people-written case file, grounded, planned,
simulated and judged (`drake_dcg.evaluation`).

The paper measured grounding accuracy; a user cares whether the robot did
what was asked. A case succeeds when the simulated motion satisfies the
case's expected set (any of its alternatives) by SPEC sections 4 and 8,
whether or not the grounded set was exactly the expected one.

Each file's results stream to a log under out_dir/endtoend_logs/; an
interrupted experiment resumes from it when run again, and the logs are
removed once every file is done. Runs on `common.SCALE` (the `--workers` /
`--ray` of `drake-dcg experiment`). Quick mode runs the first 3 cases of each file.
"""
from __future__ import annotations

import hashlib
import shutil
from pathlib import Path
from typing import Any

from drake_dcg.experiments.common import SCALE, end_to_end_case_files, pct, table, write_report

QUICK_CASES = 3
FAILURES_SHOWN = 8


def _label(path: Path) -> str:
    """The file as seen from the checkout: tests/data/cases/x.jsonl, ../shared/cases/x.jsonl."""
    root = Path(__file__).resolve().parents[2]
    for base, prefix in ((root, ""), (root.parent, "../")):
        try:
            return prefix + str(path.resolve().relative_to(base))
        except ValueError:
            continue
    return str(path)


def run(out_dir: Path, *, quick: bool = False) -> Path:
    from drake_dcg.cases import copy_cases
    from drake_dcg.evaluation.runner import RunSettings, run_eval

    out_dir = Path(out_dir)
    logs = out_dir / "endtoend_logs"
    logs.mkdir(parents=True, exist_ok=True)
    settings = RunSettings(workers=SCALE["workers"], ray=SCALE["ray"])
    results = []
    for path in end_to_end_case_files():
        source = copy_cases(path, logs / f"{path.stem}.quick.jsonl", QUICK_CASES) if quick else path
        log = logs / f"{path.stem}-{hashlib.sha256(str(path).encode()).hexdigest()[:8]}.log.jsonl"
        report = run_eval(source, settings=settings, progress=False,
                          **({"resume": log} if log.exists() else {"log": log}))
        results.append((_label(path), report))
    engine = f"ray {settings.ray}" if settings.ray else f"{settings.workers} local worker(s)"
    md = write_tables(out_dir, results, engine + (", quick: the first 3 cases of each file" if quick else ""))
    shutil.rmtree(logs, ignore_errors=True)
    return md


def write_tables(out_dir: Path, results: list[tuple[str, dict[str, Any]]], how: str, note: str = "") -> Path:
    """endtoend.md / .json from (case file label, run_eval report) pairs; `how` says how they ran."""
    from drake_dcg.evaluation.runner import summarise

    data: dict[str, Any] = {"how": how, "files": {}}
    rows, failures, every = [], [], []
    for label, report in results:
        keep = {k: report.get(k) for k in ("n", "correct", "accuracy", "satisfied", "success_rate", "exit_codes",
                                            "errors", "times", "wall_s", "cases_run", "cases_per_min")}
        keep["failed"] = [{"id": c["id"], "exit_code": c["exit_code"],
                           "why": c.get("error") or c.get("failure")} for c in report["cases"] if not c["satisfied"]]
        data["files"][label] = keep
        every += report["cases"]
        rows.append(_row(label, report))
        failures += [f"- `{label}` {f['id']} (exit {f['exit_code']}): {_short(f['why'])}"
                     for f in keep["failed"][:FAILURES_SHOWN]]
        if len(keep["failed"]) > FAILURES_SHOWN:
            failures.append(f"- `{label}`: {len(keep['failed']) - FAILURES_SHOWN} more in endtoend.json")
    total = summarise(every)
    data["total"] = total
    rows.append(_row("**all**", total))
    body = (
        "Every case grounded with the shipped model, planned, simulated and judged: success means the simulated "
        "motion satisfies the case's expected set (any of its alternatives; SPEC sections 4 and 8), whether or "
        "not the grounded set was exactly the expected one. Grounding accuracy is SPEC 7's exact-set measure. "
        "Exit codes as `run` gives them (0 done, 2 not understood, 3 no plan, 4 the motion broke the grounded "
        f"set). Run with `drake-dcg experiment endtoend --out DIR` ({how}).{note}\n\n"
        + table(["case file", "cases", "grounding accuracy", "end-to-end success", "exit codes",
                 "per case, median / p90 (s)"], rows)
        + ("\n\nCases that did not succeed:\n\n" + "\n".join(failures) if failures else "\n\nEvery case succeeded.")
    )
    return write_report(out_dir, "endtoend", "End to end: ground, plan, simulate, judge", body, data)


def _row(label: str, report: dict[str, Any]) -> list[Any]:
    t = (report.get("times") or {}).get("total_s") or {}
    return [label, report["n"], pct(report["accuracy"]), pct(report["success_rate"]), _codes(report["exit_codes"]),
            f"{t.get('median', 0):.2f} / {t.get('p90', 0):.2f}"]


def _codes(codes: dict[str, int]) -> str:
    return ", ".join(f"{k}: {v}" for k, v in codes.items())


def _short(text: str | None, n: int = 160) -> str:
    text = (text or "").replace("|", "/").replace("\n", " ")
    return text if len(text) <= n else text[: n - 3] + "..."
