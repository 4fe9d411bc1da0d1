"""Independent tasks on every core of a machine, or on a Dask cluster: ``sweep`` (issue 15).

One API for a laptop and a cluster, both through the ``concurrent.futures`` interface: locally the
tasks run in joblib's process pool (loky: each worker a fresh Python process, so each builds its
own MuJoCo model, and results come back pickled); given a scheduler address they run on a Dask
distributed cluster (the optional extra ``leafgrip[dask]``). ``jobs=1`` runs them in this process,
one after another. Results come back in input order whatever order the tasks finish in, and they
are the same whatever the jobs or the scheduler: every task runs with one BLAS thread.

Faults: a task that raises stops the sweep with its exception (the tasks not yet finished are
cancelled; a study's tasks record their own failures instead, ``validation.run``). A worker lost
mid-task (a crash, the OOM killer) is retried once: locally the tasks that were running when a
worker died are run again one at a time in a worker of their own after the others, and the one
that kills its worker again is lost; on a cluster the scheduler retries a task whose worker died
(Dask's ``distributed.scheduler.allowed-failures``) and reports it lost after that. A lost task's
result is ``on_lost(input, reason)``, or, without ``on_lost``, the sweep raises ``WorkerLost``.
Ctrl-C cancels every task and stops the local workers.
"""

from __future__ import annotations

import os
import pickle
import tempfile
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import EnvironmentProblem, ParameterError

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
"""The environment variable that names a Dask scheduler when ``scheduler`` is not given."""


class WorkerLost(RuntimeError):
    """A task whose worker died under it on its first run and on its retry."""

    def __init__(self, index: int, reason: str):
        self.index = index
        self.reason = reason
        super().__init__(f"task {index}: its worker was lost twice ({reason})")


@dataclass(frozen=True)
class SweepState:
    """Where a sweep stands: tasks ``done`` (finished, a lost one included), ``running`` (handed to
    a worker, at most one per worker), ``failed`` (lost), ``total``, ``elapsed`` wall seconds and
    ``left``, a rough estimate of the seconds left (None before the first task finishes)."""

    done: int
    running: int
    failed: int
    total: int
    elapsed: float
    left: float | None


def machine_cores() -> int:
    """The cores this process may run on (its CPU affinity where the system says, else all)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def scheduler_address(scheduler: str | None) -> str | None:
    """``scheduler``, else $DASK_SCHEDULER_ADDRESS, else None (run locally)."""
    if scheduler is not None:
        return scheduler
    return os.environ.get(SCHEDULER_ENV) or None


def sweep(
    fn: Callable[[Any], Any],
    inputs: Iterable,
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[SweepState], None] | None = None,
    on_lost: Callable[[Any, str], Any] | None = None,
    weights: Sequence[float] | None = None,
    then: Callable[[int, Any], Iterable[tuple[Any, float]]] | None = None,
) -> list:
    """``[fn(x) for x in inputs]``, the calls run in parallel: ``jobs`` worker processes on this
    machine (None: its cores, ``machine_cores``; 1: in this process, one after another), or the
    workers of the Dask cluster at ``scheduler`` ("tcp://host:8786"; None: $DASK_SCHEDULER_ADDRESS,
    else this machine). ``fn`` and the inputs must pickle (a module-level function) when the calls
    leave this process. ``progress`` is called with a ``SweepState`` whenever a task finishes.
    ``weights``: each task's rough relative cost, for the estimate of the time left and to hand out
    the longest first. ``then(index, result)``, called here as each task finishes, gives the further
    tasks its result makes possible, as (input, weight) pairs: they join the same sweep (handed out
    as workers free up, longest first), and their results follow the inputs' in the order they were
    made. Faults: see the module's docstring."""
    items = list(inputs)
    if weights is not None:
        weights = [float(w) for w in weights]
        if len(weights) != len(items) or not all(w > 0 for w in weights):
            raise ParameterError("weights", f"{len(weights)} weights", f"{len(items)} positive weights, one per input")
    address = scheduler_address(scheduler)
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise ParameterError("jobs", jobs, "an integer >= 1 (None: the machine's cores)")
    if address is None and jobs is None:
        jobs = machine_cores()
    tasks = _Tasks(fn, items, weights, progress, then, address is not None or jobs != 1)
    if not items:
        return []
    if address is None and jobs == 1:
        i = 0
        while i < len(tasks.items):  # the tasks ``then`` adds are in tasks.items by then
            tasks.clock.started(1)
            tasks.done(i, _one_thread(fn, tasks.items[i]))
            i += 1
        return tasks.in_order()
    _check_pickles(fn, items)
    order = tasks.longest_first(range(len(items)))
    if address is not None:
        return _on_cluster(tasks, order, address, on_lost)
    return _on_cores(tasks, order, min(jobs or machine_cores(), len(items)), on_lost)


class _Tasks:
    """A sweep's tasks (its inputs and those ``then`` adds), their weights and results."""

    def __init__(self, fn, items, weights, progress, then, leave: bool):
        self.fn, self.items, self.then, self.leave = fn, items, then, leave
        self.weights = list(weights) if weights is not None else [1.0] * len(items)
        self.clock = _Clock(len(items), self.weights, progress)
        self.results: dict[int, Any] = {}

    def longest_first(self, indices) -> list[int]:
        return sorted(indices, key=lambda i: -self.weights[i])

    def done(self, index: int, value, lost: bool = False, running: int | None = None) -> list[int]:
        """Record task ``index``'s result; the indices of the tasks ``then`` adds for it."""
        self.results[index] = value
        new: list[int] = []
        for k, (x, w) in enumerate(self.then(index, value) if self.then is not None else ()):
            w = float(w)
            if not w > 0:
                raise ParameterError(f"then({index})[{k}] weight", w, "> 0")
            if self.leave:
                _check_pickles(self.fn, [x])
            self.items.append(x)
            self.weights.append(w)
            new.append(len(self.items) - 1)
        self.clock.total = len(self.items)
        self.clock.finished(index, lost=lost, running=running)
        return new

    def in_order(self) -> list:
        return [self.results[i] for i in range(len(self.items))]


class _Clock:
    """Counts and times a sweep's tasks for its progress callback; ``weights``: every task's, the
    list growing as tasks join."""

    def __init__(self, total: int, weights: list[float], progress):
        self.total, self.weights, self.progress = total, weights, progress
        self.start = time.perf_counter()
        self.done_weight = 0.0
        self.done = self.failed = self.running = 0

    def started(self, running: int) -> None:
        """``running`` tasks handed out; the first call says so (nothing has finished yet)."""
        first = self.running == 0 and self.done == 0
        self.running = running
        if first and self.progress is not None:
            self.progress(SweepState(0, running, 0, self.total, time.perf_counter() - self.start, None))

    def finished(self, index: int, lost: bool = False, running: int | None = None) -> None:
        self.done += 1
        self.failed += int(lost)
        self.done_weight += self.weights[index]
        if running is not None:
            self.running = running
        if self.progress is None:
            return
        elapsed = time.perf_counter() - self.start
        total_weight = sum(self.weights[: self.total])
        left = max(0.0, elapsed * (total_weight - self.done_weight) / self.done_weight) if self.done_weight else None
        self.progress(
            SweepState(self.done, self.running if self.done < self.total else 0, self.failed, self.total, elapsed, left)
        )


def _check_pickles(fn, items) -> None:
    try:
        pickle.dumps(fn)
    except Exception as err:
        raise ParameterError(
            "fn", getattr(fn, "__qualname__", fn), "a function that pickles (defined at a module's top level)", str(err)
        ) from None
    for i, x in enumerate(items):
        try:
            pickle.dumps(x)
        except Exception as err:
            raise ParameterError(f"inputs[{i}]", type(x).__name__, "an input that pickles", str(err)) from None


def _one_thread(fn, x):
    """``fn(x)`` with the BLAS and OpenMP pools of this process at one thread: the same summation
    order in every process, so a result does not depend on where it ran (Dask's workers start at
    one thread, this process at one per core), and the workers do not oversubscribe the cores."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return fn(x)


def _marked_call(fn, x, mark: str):
    """``fn(x)`` in a worker, having first left the file ``mark``: the tasks that were running when
    a worker died are those marked and not finished."""
    Path(mark).touch()
    return _one_thread(fn, x)


def _broken(err: BaseException) -> bool:
    """Whether ``err`` says the local pool lost a worker (not an exception of the task)."""
    from concurrent.futures.process import BrokenProcessPool

    from joblib.externals.loky.process_executor import TerminatedWorkerError

    return isinstance(err, (TerminatedWorkerError, BrokenProcessPool))


def _on_cores(tasks: _Tasks, order, jobs: int, on_lost) -> list:
    """The tasks in a local loky pool of ``jobs`` workers; the suspects of a lost worker again, one
    at a time, after the others."""
    from joblib.externals.loky import get_reusable_executor

    # loky restarts a worker whose memory grew by 300 MB over its tasks (its leak guard; a MuJoCo
    # model and its plots do) and warns of it as of a lost one; no task is lost, so it is no news.
    warnings.filterwarnings("ignore", message="A worker stopped while some jobs were given", category=UserWarning)
    with tempfile.TemporaryDirectory(prefix="leafgrip-sweep-") as marks:
        pending: list[int] = list(order)
        suspects: list[int] = []

        def started(i):
            return Path(marks, f"{i}.started").exists()

        while pending or suspects:
            if pending:
                pool = get_reusable_executor(max_workers=jobs)
                lost, unfinished = _pool_pass(pool, tasks, pending, marks)
                running = [i for i in unfinished if started(i)]
                suspects += running
                pending = tasks.longest_first([i for i in unfinished if not started(i)] + pending)
                for i in running:
                    Path(marks, f"{i}.started").unlink()
            while suspects:  # each alone, so that the one that kills its worker again is known
                i = suspects.pop(0)
                alone = [i]
                pool = get_reusable_executor(max_workers=1)
                lost, unfinished = _pool_pass(pool, tasks, alone, marks)
                if lost and i in unfinished:
                    reason = "the worker process died running it, on its first run and on its retry"
                    if on_lost is None:
                        raise WorkerLost(i, reason)
                    alone += tasks.done(i, on_lost(tasks.items[i], reason), lost=True)
                others = [j for j in unfinished if j != i]
                suspects += [j for j in others if started(j)]
                for j in others:
                    Path(marks, f"{j}.started").unlink(missing_ok=True)
                pending = tasks.longest_first(pending + alone + [j for j in others if not started(j)])
    return tasks.in_order()


def _pool_pass(executor, tasks: _Tasks, queue: list[int], marks) -> tuple[bool, list[int]]:
    """Hand the tasks of ``queue`` (longest first; those ``then`` adds join it) to ``executor``, one
    per free worker (none waits in its queue), and record their results as they come. Returns
    (lost, unfinished): whether a worker was lost (the pass ends there) and the tasks handed out
    and not finished; what was not handed out stays in ``queue``. A task's own exception (or one of
    ``then``) stops the workers (the tasks still running with it) and is raised; so is Ctrl-C. (Tasks queued in the
    pool when it shuts down made loky's manager thread fail on them, a traceback on stderr, and a
    cancelled one left the workers running to the end of their tasks.)"""
    workers = executor._max_workers
    futures: dict = {}
    done: set = set()

    def hand_out() -> bool:
        """False where the pool broke (a worker died since the last wait): the task stays queued."""
        while queue and len(futures) - len(done) < workers:
            i = queue[0]
            try:
                future = executor.submit(_marked_call, tasks.fn, tasks.items[i], str(Path(marks, f"{i}.started")))
            except Exception as err:
                if _broken(err):
                    return False
                raise
            futures[future] = queue.pop(0)
        return True

    if not hand_out():
        return True, []
    tasks.clock.started(len(futures))
    try:
        while len(done) < len(futures):
            finished, _ = wait(set(futures) - done, return_when=FIRST_COMPLETED)
            for future in finished:
                done.add(future)
                err = future.exception()
                if err is not None:
                    if _broken(err):
                        return True, [i for f, i in futures.items() if f not in done or f is future]
                    raise err
                new = tasks.done(futures[future], future.result(), running=len(futures) - len(done))
                queue[:] = tasks.longest_first(queue + new)
                if not hand_out():
                    return True, [i for f, i in futures.items() if f not in done]
    except BaseException:  # a task's exception, one of ``then``'s, Ctrl-C: the running tasks stop too
        executor.shutdown(wait=True, kill_workers=True)
        raise
    return False, []


def _on_cluster(tasks: _Tasks, order, address: str, on_lost) -> list:
    """The tasks on the Dask cluster at ``address`` (``leafgrip[dask]``), the longest first."""
    try:
        from distributed import Client, as_completed
        from distributed.scheduler import KilledWorker
    except ImportError:
        raise EnvironmentProblem(
            f"scheduler {address}", "Dask's distributed is not installed", 'pip install "leafgrip[dask]"'
        ) from None
    try:
        client = Client(address, timeout="20s")
    except OSError as err:
        raise EnvironmentProblem(
            f"scheduler {address}", f"cannot connect: {err}", "is dask-scheduler running there?"
        ) from None
    futures: dict = {}

    def submit(i):
        future = client.submit(_one_thread, tasks.fn, tasks.items[i], pure=False, priority=tasks.weights[i])
        futures[future] = i
        return future

    try:
        workers = max(1, sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()))
        running = as_completed([submit(i) for i in order])
        tasks.clock.started(min(workers, len(futures)))
        for future in running:
            i = futures[future]
            left = len(futures) - len(tasks.results) - 1
            try:
                value, lost = future.result(), False
            except KilledWorker as err:
                reason = f"Dask's scheduler lost the workers running it ({err})"
                if on_lost is None:
                    raise WorkerLost(i, reason) from None
                value, lost = on_lost(tasks.items[i], reason), True
            for j in tasks.done(i, value, lost=lost, running=min(workers, left)):
                running.add(submit(j))
    except BaseException:
        client.cancel(list(futures))
        raise
    finally:
        client.close()
    return tasks.in_order()


__all__ = ["SweepState", "WorkerLost", "machine_cores", "sweep"]
