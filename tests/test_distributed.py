"""Planning on Dask gives the serial run's answers; a worker killed mid-run is survived.

Four fast generated bench problems (``problems/bench``, 1–2 s each) on one
``LocalCluster`` of 2 single-threaded worker processes on 127.0.0.1, shared by
the tests (each worker builds its planner once), reached through its address as
a remote cluster would be. The reference is ``wbmp solve FILES -o DIR/`` in this
process. (``--executor dask`` without an address, which starts its own
LocalCluster, is exercised in ``test_executor.py``.)
"""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

from wbmp.bench.executor import ExecutorOptions
from wbmp.bench.runner import run_bench
from wbmp.cli import main
from wbmp.paths import problems_dir
from wbmp.planning.outputs import motion_metrics
from wbmp.solution import Solution

distributed = pytest.importorskip("distributed")

FILES = [problems_dir() / "bench" / f"bench_s1_{i:03d}.yaml" for i in (5, 23, 28, 29)]
FIGURES = ("motion_time_s", "base_path_length_m", "arm_path_length_rad")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as c:
        yield c


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """(folder, name -> Solution) of ``wbmp solve FILES -o folder/`` in this process."""
    out = tmp_path_factory.mktemp("serial")
    code = main(["solve", *map(str, FILES), "-o", f"{out}/", "-q"])
    sols = {f.stem: Solution.load(out / f"{f.stem}.json") for f in FILES}
    assert code == (0 if all(s.success for s in sols.values()) else 1)
    return out, sols


def _dask(cluster):
    return ExecutorOptions("dask", scheduler=cluster.scheduler_address)


def test_batch_solve_writes_one_solution_per_problem(serial):
    out, sols = serial
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{f.stem}.json" for f in FILES)
    for f in FILES:
        assert sols[f.stem].problem == f.stem and sols[f.stem].status == "solved"
        assert sols[f.stem].problem_file == str(f)


def test_batch_on_dask_gives_the_serial_motions(cluster, serial, tmp_path, capsys):
    _, ref = serial
    argv = ["solve", *map(str, FILES), "-o", f"{tmp_path}/", "--executor", "dask"]
    assert main([*argv, "--scheduler", cluster.scheduler_address]) == 0
    assert "4/4 solved (dask" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"{f.stem}.json" for f in FILES)
    for f in FILES:
        got, want = Solution.load(tmp_path / f"{f.stem}.json"), ref[f.stem]
        assert got.status == want.status
        assert got.trajectory.q.shape == want.trajectory.q.shape
        np.testing.assert_allclose(got.trajectory.q, want.trajectory.q, rtol=0, atol=1e-9)
        np.testing.assert_allclose(got.trajectory.t, want.trajectory.t, rtol=0, atol=1e-9)


def _kill_first_busy_worker(cluster, killed: list, stop: threading.Event):
    """Poll the scheduler; SIGKILL the first worker process seen running a task."""
    with distributed.Client(cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
        while not stop.is_set():
            busy = [w for w, keys in client.processing().items() if keys]
            if busy and busy[0] in pids:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(busy[0])
                return
            time.sleep(0.05)


def test_bench_on_dask_survives_a_killed_worker(cluster, serial):
    """bench on the cluster, one worker SIGKILLed mid-run: same statuses and motions."""
    _, ref = serial
    killed, stop = [], threading.Event()
    killer = threading.Thread(target=_kill_first_busy_worker, args=(cluster, killed, stop))
    killer.start()
    try:
        res = run_bench(
            FILES, planners=["wbmp"], progress=False, warmup=False, executor=_dask(cluster)
        )
    finally:
        stop.set()
        killer.join()
    assert killed, "no worker was seen running a task"
    assert res.executor == "dask" and [r["problem"] for r in res.records] == [f.stem for f in FILES]
    assert sum(r["retried"] for r in res.records) >= 1  # the run says what was re-run
    for r in res.records:
        want = ref[r["problem"]]
        assert r["status"] == want.status, r["message"]
        tr = want.trajectory
        m = motion_metrics(np.asarray(tr.t), np.asarray(tr.q), np.asarray(tr.qd))
        for k in FIGURES:
            assert r[k] == pytest.approx(m[k], abs=1e-9), k
