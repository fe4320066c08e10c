"""``wbmp.bench.executor.run_tasks`` on cheap stdlib tasks: order, isolation, dead workers.

Real planning on Dask is in ``test_distributed.py``; here the tasks are
``math.sqrt`` (``sqrt(-1)`` raises) and ``os._exit`` (kills its process), so each
backend's bookkeeping is checked in a few seconds.
"""

from __future__ import annotations

import math
import os

import pytest

from wbmp.bench.executor import ExecutorOptions, run_tasks
from wbmp.errors import InputError

ARGS = [(4.0,), (-1.0,), (9.0,), (2.25,)]


@pytest.mark.parametrize("kind", ["serial", "process"])
def test_outcomes_in_order_and_a_failing_task_fails_alone(kind):
    seen = []
    out = run_tasks(math.sqrt, ARGS, ExecutorOptions(kind, workers=2), seen.append)
    assert [o.index for o in out] == [0, 1, 2, 3]
    assert [o.value for o in out] == [2.0, None, 3.0, 1.5]
    assert out[1].error.startswith("ValueError") and not out[1].ok
    assert all(o.ok for i, o in enumerate(out) if i != 1)
    assert sorted(o.index for o in seen) == [0, 1, 2, 3]  # each reported once


def test_process_task_that_kills_its_worker_fails_alone():
    args = [(4.0,), (16.0,), (9.0,)]
    fns = run_tasks(math.sqrt, args, ExecutorOptions("process", workers=2))
    assert [o.value for o in fns] == [2.0, 4.0, 3.0]
    out = run_tasks(os._exit, [(3,)], ExecutorOptions("process", workers=2, retries=1))
    assert not out[0].ok and "died" in out[0].error and out[0].retried == 1


def test_dask_local_cluster_on_loopback():
    import dask

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        out = run_tasks(math.sqrt, ARGS, ExecutorOptions("dask", workers=2, retries=0))
    assert [o.value for o in out] == [2.0, None, 3.0, 1.5]
    assert out[1].error.startswith("ValueError")


def test_options_are_validated():
    with pytest.raises(InputError, match="--executor"):
        ExecutorOptions("ray")
    with pytest.raises(InputError, match="--workers"):
        ExecutorOptions("process", workers=0)
    with pytest.raises(InputError, match="--scheduler"):
        ExecutorOptions("serial", scheduler="tcp://127.0.0.1:8786")
    assert ExecutorOptions.from_flags(None, 1, None).kind == "serial"
    assert ExecutorOptions.from_flags(None, 3, None).kind == "process"
    assert ExecutorOptions.from_flags(None, 1, "tcp://127.0.0.1:1").kind == "dask"
