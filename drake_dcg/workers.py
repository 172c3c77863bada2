"""Run one function over many tasks: in this process, in local worker processes, or on Ray.

Why a module of its own: end-to-end evaluation and corpus generation both
spend seconds per task in Drake (planning, simulation), and both need the
same guarantees when they run for hours: each task is handed to exactly one
worker at a time, so a worker that dies (a killed process, a lost Ray node)
costs at most the task it held; that task is retried once on a fresh worker
and otherwise reported as that task's failure. Nothing here knows about
drake_dcg's other layers, so every layer may use it.

`run_tasks(fn, tasks, setup=..., setup_arg=..., workers=N, ray=ADDRESS)`
yields `Done` / `Failed` outcomes in completion order; `in_order` puts them
back in input order. `fn(state, task)` and `setup(setup_arg) -> state` must be
module-level functions (they are sent to other processes by reference);
`setup` runs once per worker process (load a model there, not per task).

Engines:
- `workers=1`, no `ray`: this process, one task after another.
- `workers=N > 1`: N spawned processes, each fed one task at a time over a pipe.
- `ray="local"`: start a private Ray on this machine with N CPUs (N =
  `workers`, else every core) and stop it afterwards; `ray="auto"` (or an
  address): join a running cluster and use N actors (default: one per CPU of
  the cluster). Ray is an optional extra: without it `RayUnavailable` says how
  to install it.

Worker processes ignore SIGINT: on Ctrl-C the driver stops them, so an
interrupted run ends cleanly where the caller is (a consistent log).
"""
from __future__ import annotations

import os
import signal
import time
from collections import deque
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator

RAY_INSTALL_HINT = "pip install 'drake_dcg[ray]' (or pip install ray)"
# Each worker holds one CPU: BLAS and OpenMP thread pools of their own would only fight over it
# (Ray sets OMP_NUM_THREADS=1 for one-CPU actors likewise). A value the user set is kept.
ONE_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
# Worker processes that may die during start-up before the run gives up (a broken install, not a task).
MAX_START_FAILURES = 3


class RayUnavailable(ImportError):
    """`--ray` was asked for but the ray package is not installed (the CLI exits 2 with the hint)."""


class RayConnectError(ValueError):
    """`--ray ADDRESS` names no reachable Ray cluster."""


class WorkerStartError(RuntimeError):
    """Workers could not start (their setup failed, or they died before taking any task)."""


class EngineLost(RuntimeError):
    """The engine itself failed during a run (a Ray node or the Ray instance lost, workers that
    cannot be replaced): the outcomes yielded so far stand, the remaining tasks never ran."""


# Ray's errors that mean a worker (not the task's own code) died: the task is retried elsewhere.
RAY_WORKER_LOST = ("RayActorError", "NodeDiedError", "WorkerCrashedError", "LocalRayletDiedError",
                   "ObjectLostError")


def engine_failure(e: BaseException) -> str | None:
    """What went wrong if E means the engine failed (EngineLost, workers that would not start
    again, or any error of Ray's own escaping the engine); None for any other error."""
    if isinstance(e, (EngineLost, WorkerStartError)):
        return str(e)
    if type(e).__module__.startswith("ray.") and any(c.__name__ == "RayError" for c in type(e).__mro__):
        return f"Ray failed ({type(e).__name__}: {_first_line(e)})"
    return None


@dataclass(frozen=True)
class Done:
    index: int
    value: Any
    attempts: int = 1


@dataclass(frozen=True)
class Failed:
    """The task raised (not retried: it would raise again) or its worker died on every attempt."""

    index: int
    error: str
    attempts: int = 1
    worker_lost: bool = False


Outcome = Done | Failed
# on_event(kind, index, pid): "start" when a task is handed to the worker with that pid,
# "lost" when that worker died holding it. For progress displays and tests.
EventHook = Callable[[str, int, int | None], None]


def engine_name(workers: int | None, ray: str | None) -> str:
    if ray:
        return f"ray:{ray}"
    return "in-process" if (workers or 1) <= 1 else "local"


def run_tasks(fn: Callable[[Any, Any], Any], tasks: Iterable[Any], *, setup: Callable[[Any], Any] | None = None,
              setup_arg: Any = None, workers: int | None = 1, ray: str | None = None, retries: int = 1,
              on_event: EventHook | None = None, indexed: bool = False) -> Iterator[Outcome]:
    """Outcomes of fn(state, task) for each task, in completion order (each carries its input index).

    With `indexed`, `tasks` yields (index, task) pairs and outcomes carry those indices (a
    resumed run skips finished tasks but keeps their numbering).

    `tasks` is consumed lazily: no more tasks are taken than there are idle workers, so a
    long or streamed input is never held in memory. Close the generator (or let it finish)
    to stop the workers; an exception in the caller's loop stops them too.
    """
    pairs = iter(tasks) if indexed else enumerate(tasks)
    if ray:  # workers None: one Ray worker per CPU of the cluster
        engine: _Engine = _RayEngine(ray, workers, setup, setup_arg, fn)
    elif (workers or 1) > 1:
        engine = _LocalEngine(workers, setup, setup_arg, fn)
    else:
        yield from _serial(fn, pairs, setup, setup_arg, on_event)
        return
    try:
        engine.start()
        yield from _schedule(engine, pairs, retries, on_event)
    finally:
        engine.close()


def in_order(outcomes: Iterable[Outcome], start: int = 0) -> Iterator[Outcome]:
    """Re-order outcomes by index (holding back only those that finished ahead of an earlier one)."""
    waiting: dict[int, Outcome] = {}
    nxt = start
    for o in outcomes:
        waiting[o.index] = o
        while nxt in waiting:
            yield waiting.pop(nxt)
            nxt += 1
    for i in sorted(waiting):
        yield waiting[i]


def describe_error(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def _serial(fn, pairs, setup, setup_arg, on_event) -> Iterator[Outcome]:
    state = setup(setup_arg) if setup is not None else None
    for i, task in pairs:
        if on_event:
            on_event("start", i, os.getpid())
        try:
            value = fn(state, task)
        except Exception as e:  # a task's own failure; the run goes on
            yield Failed(i, describe_error(e))
            continue
        yield Done(i, value)


# -- the scheduler shared by the process engines ------------------------------------------

class _Engine:
    """N slots, each a worker holding at most one task. Subclasses talk to the workers."""

    slots: int

    def start(self) -> None: ...
    def submit(self, slot: int, index: int, task: Any) -> None: ...
    def pid(self, slot: int) -> int | None: ...
    def wait(self, busy: list[int], timeout: float) -> list[tuple[int, str, Any]]:
        """Events of busy slots: (slot, "ok" | "err" | "died", value or message)."""
        ...
    def restart(self, slot: int) -> None: ...
    def close(self) -> None: ...


def _schedule(engine: _Engine, tasks: Iterator[tuple[int, Any]], retries: int,
              on_event: EventHook | None) -> Iterator[Outcome]:
    held: dict[int, tuple[int, Any, int]] = {}      # slot -> (index, task, attempt)
    retry: deque[tuple[int, Any, int]] = deque()
    exhausted = False
    while True:
        for slot in range(engine.slots):
            if slot in held:
                continue
            if retry:
                job = retry.popleft()
            elif not exhausted:
                nxt = next(tasks, None)
                if nxt is None:
                    exhausted = True
                    continue
                job = (nxt[0], nxt[1], 1)
            else:
                continue
            held[slot] = job
            engine.submit(slot, job[0], job[1])
            if on_event:
                on_event("start", job[0], engine.pid(slot))
        if not held:
            return
        for slot, kind, value in engine.wait(sorted(held), timeout=0.5):
            index, task, attempt = held.pop(slot)
            if kind == "ok":
                yield Done(index, value, attempt)
            elif kind == "err":
                yield Failed(index, value, attempt)
            else:  # the worker died holding this task
                if on_event:
                    on_event("lost", index, engine.pid(slot))
                try:
                    engine.restart(slot)
                except WorkerStartError as e:  # no fresh worker to be had: the engine is gone, not one task
                    raise EngineLost(f"a worker was lost ({value}) and none could replace it: {e}") from None
                if attempt <= retries:
                    retry.append((index, task, attempt + 1))
                else:
                    yield Failed(index, f"worker lost on every attempt ({attempt}): {value}", attempt, True)


# -- local processes ---------------------------------------------------------------------------

def _worker_main(conn, setup, setup_arg, fn) -> None:
    """A spawned worker: set up once, then answer one task at a time until told to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the driver decides when we stop
    try:
        state = setup(setup_arg) if setup is not None else None
    except Exception as e:
        conn.send(("setup_failed", describe_error(e)))
        return
    conn.send(("ready", os.getpid()))
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg is None:
            return
        index, task = msg
        try:
            value = fn(state, task)
        except Exception as e:
            conn.send(("err", index, describe_error(e)))
            continue
        conn.send(("ok", index, value))


class _LocalEngine(_Engine):
    def __init__(self, n: int, setup, setup_arg, fn):
        import multiprocessing as mp

        self.slots = int(n)
        self._ctx = mp.get_context("spawn")  # pydrake and threads do not survive fork
        self._args = (setup, setup_arg, fn)
        self._procs: list[Any] = [None] * self.slots
        self._conns: list[Any] = [None] * self.slots
        self._pids: list[int | None] = [None] * self.slots
        self._start_failures = 0

    def _spawn(self, slot: int) -> None:
        parent, child = self._ctx.Pipe()
        p = self._ctx.Process(target=_worker_main, args=(child, *self._args), daemon=True,
                              name=f"drake-dcg-worker-{slot}")
        added = [k for k in ONE_THREAD_ENV if k not in os.environ]
        os.environ.update({k: "1" for k in added})  # a spawned child starts with this environment
        try:
            p.start()
        finally:
            for k in added:
                os.environ.pop(k, None)
        child.close()
        self._procs[slot], self._conns[slot], self._pids[slot] = p, parent, p.pid

    def start(self) -> None:
        for slot in range(self.slots):
            self._spawn(slot)
        for slot in range(self.slots):
            self._await_ready(slot)

    def _await_ready(self, slot: int) -> None:
        """Block until the worker in `slot` has set up (a setup failure ends the run: it is not a task's)."""
        while True:
            try:
                msg = self._conns[slot].recv()
            except (EOFError, OSError):
                self._start_failures += 1
                code = self._procs[slot].exitcode
                if self._start_failures > MAX_START_FAILURES:
                    raise WorkerStartError(f"worker processes keep dying while starting (exit code {code})")
                self._procs[slot].join(1.0)
                self._spawn(slot)
                continue
            if msg[0] == "setup_failed":
                raise WorkerStartError(f"a worker could not set up: {msg[1]}")
            return

    def submit(self, slot: int, index: int, task: Any) -> None:
        try:
            self._conns[slot].send((index, task))
        except (BrokenPipeError, OSError):
            pass  # the worker is gone; wait() reports it as died holding this task

    def pid(self, slot: int) -> int | None:
        return self._pids[slot]

    def wait(self, busy, timeout):
        from multiprocessing.connection import wait

        by_conn = {self._conns[s]: s for s in busy}
        by_sentinel = {self._procs[s].sentinel: s for s in busy}
        ready = wait(list(by_conn) + list(by_sentinel), timeout)
        events, seen = [], set()
        for r in ready:
            slot = by_conn.get(r)
            if slot is None or slot in seen:
                continue
            try:
                msg = r.recv()
            except (EOFError, OSError):
                continue  # died: the sentinel below says so
            seen.add(slot)
            events.append((slot, msg[0], msg[2]))
        for r in ready:
            slot = by_sentinel.get(r)
            if slot is None or slot in seen:
                continue
            if self._conns[slot].poll():  # an answer sent just before the process ended
                try:
                    msg = self._conns[slot].recv()
                    seen.add(slot)
                    events.append((slot, msg[0], msg[2]))
                    continue
                except (EOFError, OSError):
                    pass
            seen.add(slot)
            p = self._procs[slot]
            p.join(1.0)
            events.append((slot, "died", f"worker process {p.pid} ended (exit code {p.exitcode})"))
        return events

    def restart(self, slot: int) -> None:
        try:
            self._conns[slot].close()
        except OSError:
            pass
        self._spawn(slot)
        self._await_ready(slot)

    def close(self) -> None:
        for c in self._conns:
            if c is not None:
                try:
                    c.send(None)
                except (BrokenPipeError, OSError):
                    pass
        deadline = time.monotonic() + 2.0
        for p in self._procs:
            if p is not None:
                p.join(max(0.0, deadline - time.monotonic()))
        for p in self._procs:
            if p is not None and p.is_alive():
                p.kill()
                p.join(2.0)
        for c in self._conns:
            if c is not None:
                c.close()


# -- Ray ------------------------------------------------------------------------------------------

def import_ray():
    """The ray module, or RayUnavailable naming the extra to install."""
    try:
        import ray
    except ImportError:
        raise RayUnavailable(f"--ray needs the ray package, which is not installed: {RAY_INSTALL_HINT}") from None
    return ray


class _RayWorker:
    """A Ray actor: the same set-up-once, one-task-at-a-time worker as a local process."""

    def __init__(self, setup, setup_arg, fn):
        self._fn = fn
        self._setup_error = None
        try:
            self._state = setup(setup_arg) if setup is not None else None
        except Exception as e:  # reported by ready(): a set-up failure ends the run, it is no task's
            self._setup_error = describe_error(e)

    def ready(self) -> tuple[int, str | None]:
        return os.getpid(), self._setup_error

    def run(self, index, task):
        try:
            return ("ok", index, self._fn(self._state, task))
        except Exception as e:
            return ("err", index, describe_error(e))


class _RayEngine(_Engine):
    def __init__(self, address: str, n: int | None, setup, setup_arg, fn):
        self._ray = import_ray()
        self._address = address
        self._n = n
        self._args = (setup, setup_arg, fn)
        self._started_here = False
        self._actors: list[Any] = []
        self._pids: list[int | None] = []
        self._refs: dict[int, Any] = {}
        self._start_failures = 0

    def start(self) -> None:
        ray = self._ray
        if not ray.is_initialized():  # else: the caller's own Ray session, used as it is and left running
            start_ray(self._address, self._n)
            self._started_here = True
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.slots = max(1, self._n or cpus)
        self._cls = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_RayWorker)
        self._actors = [None] * self.slots
        self._pids = [None] * self.slots
        for slot in range(self.slots):
            self._actors[slot] = self._cls.remote(*self._args)
        for slot in range(self.slots):
            self._await_ready(slot)

    def _await_ready(self, slot: int) -> None:
        ray = self._ray
        lost = tuple(getattr(ray.exceptions, name) for name in RAY_WORKER_LOST if hasattr(ray.exceptions, name))
        while True:
            try:
                pid, error = ray.get(self._actors[slot].ready.remote())
            except lost as e:
                self._start_failures += 1
                if self._start_failures > MAX_START_FAILURES:
                    raise WorkerStartError(f"Ray workers keep dying while starting: {_first_line(e)}") from None
                self._actors[slot] = self._cls.remote(*self._args)
                continue
            if error is not None:
                raise WorkerStartError(f"a worker could not set up: {error}")
            self._pids[slot] = pid
            return

    def submit(self, slot: int, index: int, task: Any) -> None:
        self._refs[slot] = self._actors[slot].run.remote(index, task)

    def pid(self, slot: int) -> int | None:
        return self._pids[slot] if slot < len(self._pids) else None

    def wait(self, busy, timeout):
        ray = self._ray
        refs = {self._refs[s]: s for s in busy}
        try:
            ready, _ = ray.wait(list(refs), num_returns=1, timeout=timeout)
            # Collect everything already finished, not only the first.
            if ready:
                more, _ = ray.wait(list(refs), num_returns=len(refs), timeout=0)
                ready = list(dict.fromkeys([*ready, *more]))
        except ray.exceptions.RayError as e:  # the cluster itself (its raylet, the node we run on) is gone
            raise EngineLost(f"Ray lost its node or its connection ({type(e).__name__}: {_first_line(e)})") from None
        events = []
        lost = tuple(getattr(ray.exceptions, name) for name in RAY_WORKER_LOST if hasattr(ray.exceptions, name))
        for ref in ready:
            slot = refs[ref]
            del self._refs[slot]
            try:
                kind, _index, value = ray.get(ref)
            except lost as e:
                events.append((slot, "died", f"Ray worker {self._pids[slot]} lost "
                                             f"({type(e).__name__}: {_first_line(e)})"))
                continue
            except ray.exceptions.RayError as e:  # the task itself could not run or return
                events.append((slot, "err", _first_line(e)))
                continue
            events.append((slot, kind, value))
        return events

    def restart(self, slot: int) -> None:
        ray = self._ray
        try:
            ray.kill(self._actors[slot])
        except Exception:  # already gone
            pass
        self._actors[slot] = self._cls.remote(*self._args)
        self._await_ready(slot)

    def close(self) -> None:
        ray = self._ray
        if not ray.is_initialized():
            return
        for a in self._actors:
            if a is not None:
                try:
                    ray.kill(a)
                except Exception:  # already gone
                    pass
        if self._started_here:
            stop_ray()


def start_ray(address: str, cpus: int | None = None) -> None:
    """Connect to Ray: "local" starts a private instance here with `cpus` CPUs (default: every
    core); "auto" or an address joins a running cluster. Quiet: no dashboard, warnings only."""
    import logging

    ray = import_ray()
    quiet = dict(include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
    if address == "local":
        ray.init(num_cpus=cpus or os.cpu_count() or 1, object_store_memory=200 * 1024 ** 2, **quiet)
        return
    try:
        ray.init(address=address, **quiet)
    except (ConnectionError, RuntimeError, ValueError) as e:
        raise RayConnectError(f"--ray {address}: no Ray cluster to join ({_first_line(e)}); start one with "
                              f"'ray start --head' or use --ray local") from None


def stop_ray() -> None:
    """Disconnect; a private instance started by start_ray("local") stops with its processes."""
    ray = import_ray()
    if ray.is_initialized():
        ray.shutdown()


def _first_line(e: BaseException) -> str:
    """The head of a Ray error, and its root cause (Ray puts that on the last line)."""
    text = [line.strip() for line in str(e).strip().splitlines() if line.strip()]
    if not text:
        return type(e).__name__
    return text[0] if len(text) == 1 else f"{text[0]} ... {text[-1]}"
