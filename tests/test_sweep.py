"""``leafgrip.sweep``: results in input order on one process and on a pool, its progress, the faults
(a task's exception, a worker that dies once and one that dies twice), bad arguments; and a Dask
LocalCluster of two worker processes giving the same results."""

import os
import time

import pytest

import leafgrip
from leafgrip.analytic.errors import ParameterError
from leafgrip.analytic.sweep import SCHEDULER_ENV, SweepState, WorkerLost, machine_cores, sweep


def square(x):
    time.sleep(0.05)
    return x * x


def fails_on_three(x):
    if x == 3:
        raise ValueError("three")
    return x


def dies_on_three(x):
    if x == 3:
        os._exit(3)  # the worker process dies under the task, as under the OOM killer
    time.sleep(0.05)
    return x


def dies_once(path):
    """Dies the first time it runs (it leaves ``path`` behind), returns 1 on its retry; None: 1."""
    if path is not None and not os.path.exists(path):
        open(path, "w").close()
        os._exit(3)
    return 1


def test_sweep_is_the_package_s():
    assert leafgrip.sweep is sweep


@pytest.mark.parametrize("jobs", [1, 2])
def test_results_come_back_in_input_order_with_progress(jobs):
    states = []
    out = sweep(square, range(7), jobs=jobs, progress=states.append, weights=[7 - k for k in range(7)])
    assert out == [k * k for k in range(7)]
    assert states[0].done == 0 and states[-1] == SweepState(7, 0, 0, 7, states[-1].elapsed, states[-1].left)
    assert [s.done for s in states] == sorted(s.done for s in states)
    assert all(s.running <= jobs for s in states) and states[-1].left == 0.0
    assert sweep(square, [], jobs=jobs) == []


def more_of_small(index, result):
    """``then`` for ``square``: a task's square below 10 makes one more task, its square + 100."""
    return [(result + 100, 2.0)] if result < 10 else []


@pytest.mark.parametrize("jobs", [1, 2])
def test_tasks_a_result_makes_possible_join_the_sweep(jobs):
    states = []
    out = sweep(square, range(5), jobs=jobs, progress=states.append, then=more_of_small)
    assert out[:5] == [0, 1, 4, 9, 16]
    assert sorted(out[5:]) == sorted((k * k + 100) ** 2 for k in range(4))  # in the order they were made
    assert states[-1].done == states[-1].total == 9 and states[-1].left == 0.0
    with pytest.raises(ParameterError, match="weight"):
        sweep(square, [1], jobs=jobs, then=lambda i, r: [(r, 0.0)] if i == 0 else [])


def test_a_task_s_exception_stops_the_sweep():
    with pytest.raises(ValueError, match="three"):
        sweep(fails_on_three, range(6), jobs=2)
    with pytest.raises(ValueError, match="three"):
        sweep(fails_on_three, range(6), jobs=1)


def test_a_worker_lost_twice_is_recorded_and_the_others_are_not():
    out = sweep(dies_on_three, range(6), jobs=2, on_lost=lambda x, why: ("lost", x, why))
    assert out[:3] == [0, 1, 2] and out[4:] == [4, 5]
    assert out[3][:2] == ("lost", 3) and "on its first run and on its retry" in out[3][2]
    with pytest.raises(WorkerLost) as err:
        sweep(dies_on_three, range(6), jobs=2)
    assert err.value.index == 3


def test_a_worker_lost_once_is_retried(tmp_path):
    """One task kills its worker on its first run; the task beside it may be killed with it (the
    pool stops every worker), and both are run again. (Two tasks that die on their first run could
    not both pass: the one killed beside the other before its own first run dies on its retry.)"""
    assert sweep(dies_once, [str(tmp_path / "ran"), None, None], jobs=2) == [1, 1, 1]


def test_bad_arguments_are_named():
    with pytest.raises(ParameterError, match="jobs"):
        sweep(square, [1], jobs=0)
    with pytest.raises(ParameterError, match="weights"):
        sweep(square, [1, 2], jobs=1, weights=[1.0])
    with pytest.raises(ParameterError, match="fn .*pickles"):
        sweep(lambda x: x, [1, 2], jobs=2)
    assert machine_cores() >= 1


def test_a_dask_cluster_gives_the_same_results(monkeypatch):
    """A LocalCluster of two worker processes, named by $DASK_SCHEDULER_ADDRESS."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        monkeypatch.setenv(SCHEDULER_ENV, c.scheduler_address)
        states = []
        assert sweep(square, range(9), progress=states.append) == [k * k for k in range(9)]
        assert states[-1].done == 9 and states[-1].failed == 0
        out = sweep(square, range(5), then=more_of_small)
        assert out[:5] == [0, 1, 4, 9, 16] and sorted(out[5:]) == sorted((k * k + 100) ** 2 for k in range(4))
        with pytest.raises(ValueError, match="three"):
            sweep(fails_on_three, range(6))
