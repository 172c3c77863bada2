"""drake_dcg.workers: the same outcomes in every engine, input order restored, a killed worker
costs only its task (retried once, else that task's failure), and Ray is optional."""
import os
import signal
import sys
import time

import pytest

from drake_dcg.workers import Done, Failed, RayUnavailable, WorkerStartError, in_order, run_tasks


def _setup(offset):
    return offset


def _square_plus(offset, x):
    if x == 3:
        raise ValueError("three is refused")
    if x in (2, 4):  # the tasks the tests kill: long enough that the SIGKILL lands before they finish
        time.sleep(1.0)
    return x * x + offset


def _broken_setup(_):
    raise OSError("no model here")


def _collect(**kw):
    return [(o.index, o.value if isinstance(o, Done) else o.error, o.attempts)
            for o in in_order(run_tasks(_square_plus, range(8), setup=_setup, setup_arg=1, **kw))]


def _killer(indices, times=1):
    """An on_event hook that SIGKILLs the worker holding each of `indices`, `times` times each."""
    kills = {}

    def hook(kind, index, pid):
        if kind == "start" and index in indices and kills.get(index, 0) < times:
            kills[index] = kills.get(index, 0) + 1
            os.kill(pid, signal.SIGKILL)
    return hook


EXPECTED = [(i, "ValueError: three is refused" if i == 3 else i * i + 1, 1) for i in range(8)]


def test_in_process_and_local_workers_agree_in_input_order():
    assert _collect(workers=1) == EXPECTED
    assert _collect(workers=2) == EXPECTED


def test_a_killed_local_worker_costs_only_its_task_which_is_retried():
    got = _collect(workers=2, on_event=_killer({2}))
    assert [g[:2] for g in got] == [e[:2] for e in EXPECTED]
    assert [g[2] for g in got] == [2 if i == 2 else 1 for i in range(8)]


def test_a_task_whose_worker_dies_every_time_is_reported_as_its_own_failure():
    outcomes = list(in_order(run_tasks(_square_plus, range(6), setup=_setup, setup_arg=0, workers=2,
                                       on_event=_killer({4}, times=2))))
    lost = outcomes[4]
    assert isinstance(lost, Failed) and lost.worker_lost and lost.attempts == 2
    assert "worker lost on every attempt" in lost.error
    assert [o.value for o in outcomes if o.index not in (3, 4)] == [0, 1, 4, 25]


def test_a_setup_that_fails_stops_the_run_with_its_reason():
    with pytest.raises(WorkerStartError, match="no model here"):
        list(run_tasks(_square_plus, range(3), setup=_broken_setup, workers=2))


def test_in_order_holds_back_only_what_finished_early():
    outs = [Done(2, "c"), Done(0, "a"), Done(1, "b")]
    assert [o.value for o in in_order(outs)] == ["a", "b", "c"]


def test_ray_missing_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if not installed
    with pytest.raises(RayUnavailable, match=r"pip install 'drake_dcg\[ray\]'"):
        list(run_tasks(_square_plus, range(2), ray="local", workers=2))


@pytest.fixture(scope="module")
def local_ray():
    """One private Ray with 2 CPUs for this module's tests; stopped (with its processes) afterwards."""
    import ray  # a test dependency: the [test] extra installs it
    from drake_dcg.workers import start_ray, stop_ray

    # Ray's workers cannot import this test module: send its functions by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    start_ray("local", 2)
    node = ray._private.worker._global_node  # the processes this private Ray started
    pids = [info.process.pid for infos in node.all_processes.values() for info in infos]
    assert pids
    yield ray
    stop_ray()
    assert not ray.is_initialized()
    assert _all_gone(pids), "Ray left processes running"


def _all_gone(pids, wait_s=15.0):
    import time

    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        alive = [p for p in pids if _alive(p)]
        if not alive:
            return True
        time.sleep(0.2)
    return False


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"  # a zombie has ended
    except FileNotFoundError:
        return False


def test_ray_matches_local_and_survives_a_killed_worker(local_ray):
    assert _collect(workers=2, ray="local") == EXPECTED
    got = _collect(workers=2, ray="local", on_event=_killer({5}))
    assert [g[:2] for g in got] == [e[:2] for e in EXPECTED]
    assert got[5][2] == 2
