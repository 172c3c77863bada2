"""`bench parse` / `bench inference` `--baseline CHECKOUT`: another revision timed in the same run
by worker processes taking turns (drake_dcg/benchmarks/baseline.py). Here the baseline is this
checkout itself (round 1's is made with `git worktree add /tmp/r1 a4a4e20`); no timing is asserted."""
from __future__ import annotations

from pathlib import Path

import pytest

import drake_dcg
from drake_dcg.benchmarks import baseline
from drake_dcg.resources import bench_cases_path

CHECKOUT = Path(drake_dcg.__file__).resolve().parents[1]


def test_a_baseline_checkout_is_timed_by_its_own_code_beside_this_package():
    workers = [baseline.Worker(None), baseline.Worker(CHECKOUT)]
    try:
        assert Path(workers[0].package).resolve() == Path(drake_dcg.__file__).resolve()
        assert Path(workers[1].package).resolve().is_relative_to(CHECKOUT)
        parse_ms = baseline.parse_medians(workers, ["go to the red box", "face the chair"], passes=4, rounds=2)
        assert len(parse_ms) == 2 and all(t > 0 for t in parse_ms)
        ground = baseline.ground_medians(workers, bench_cases_path().resolve(), rounds=2)
        assert [fails for _, fails in ground] == [0, 0] and all(t > 0 for t, _ in ground)
    finally:
        for w in workers:
            w.close()


def test_a_folder_that_is_no_checkout_is_refused(tmp_path):
    with pytest.raises(SystemExit, match="not a checkout of drake_dcg"):
        baseline.Worker(tmp_path)


def test_bench_parse_prints_the_ratio_to_the_baseline(capsys):
    from drake_dcg.benchmarks import parse

    assert parse.main(["--repeats", "5", "--baseline", str(CHECKOUT)]) == 0
    out = capsys.readouterr().out
    assert "baseline ms" in out and "40 tokens:" in out and "the target of 20 ms" in out
