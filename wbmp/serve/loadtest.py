"""Load test of ``wbmp serve``: ``python -m wbmp.serve.loadtest [--workers W] [--clients 4]``.

Starts ``wbmp serve`` with ``--workers`` planners (default: one a core) on a free
port of 127.0.0.1, sends each planner a few warm-up requests, then ``--requests``
plans from ``--clients`` threads, each on its own kept-alive connection and
waiting for its answer before it sends the next. The problems are the bundled
``open_room`` with targets spread over its table top (one map: the world is built
once per planner).

It prints one JSON document: failed requests; latency and plan time (wall s, p50 /
p95 / max; the plan time of each request is the planner's ``plan`` call, from the
``Server-Timing`` header); per request, latency - plan time, and the *service
overhead*, latency - the wait for a free planner - plan time, with the
``Server-Timing`` stages it is made of (read, queue, parse, encode, transfer) and
what HTTP costs outside the application; the CPU time of the planners' own stages
and of the HTTP process; how busy the machine's cores were with this test and with
other work; and the resident memory of the planners after the warm-up, every 50
requests and at the end.

The criterion (``criterion.met``) is p95 of the service overhead <= 30 ms with no
failed request. On a machine where other work takes CPU, every stage waits for a
core and wall figures grow with that load: ``service_overhead_at_full_cpu_ms``
scales each request's overhead by its planner's CPU share (plan CPU s / plan wall s)
as an estimate of the same on an idle machine.
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import re
import subprocess
import sys
import threading
import time
import urllib.parse
from pathlib import Path

import numpy as np
import yaml

from wbmp.paths import problems_dir


def problems(n: int, seed: int = 0) -> list[bytes]:
    """``n`` open_room problems (YAML bytes) with tool targets over the table's near half."""
    base = yaml.safe_load((problems_dir() / "open_room.yaml").read_text())
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        x, y = rng.uniform(5.1, 5.3), rng.uniform(2.8, 3.2)
        base["goal"]["end_effector"]["position"] = [round(x, 3), round(y, 3), 0.9]
        out.append(yaml.safe_dump(base).encode())
    return out


def rss_mb(pid: int) -> float:
    """Resident memory of a process, MB (from /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def cpu_s(pid: int) -> float:
    """User + system CPU seconds a process has used (from /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def planner_pids(server_pid: int) -> list[int]:
    """The server's planner processes: its spawned children (not the resource tracker)."""
    pids = []
    for task in Path(f"/proc/{server_pid}/task").glob("*"):
        try:
            children = [int(p) for p in (task / "children").read_text().split()]
        except OSError:  # the thread ended meanwhile
            continue
        for pid in children:
            try:
                cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
            except OSError:  # the process ended meanwhile
                continue
            if b"spawn_main" in cmd:
                pids.append(pid)
    return sorted(set(pids))


def start_server(args, env=None, timeout: float = 120.0):
    """``(process, url)`` of a new ``wbmp serve --port 0 ARGS...`` once it listens.

    Its stderr is drained in a thread from then on; RuntimeError (with what it printed)
    when it exits or does not listen within ``timeout`` s.
    """
    cmd = [sys.executable, "-m", "wbmp.cli", "serve", "--port", "0", *map(str, args)]
    proc = subprocess.Popen(cmd, env=env, stderr=subprocess.PIPE, text=True)
    deadline, lines = time.monotonic() + timeout, []
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        if not line and proc.poll() is not None:
            break
        lines.append(line)
        m = re.search(r"listening on (http://\S+)", line)
        if m:
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            return proc, m.group(1)
    proc.kill()
    raise RuntimeError("wbmp serve did not start: " + "".join(lines))


def server_timing(value: str) -> dict:
    """``{name: seconds}`` of a ``Server-Timing`` header (``name;dur=MS;desc=...``, ...)."""
    out = {}
    for metric in value.split(","):
        name, *params = (p.strip() for p in metric.split(";"))
        for p in params:
            if p.startswith("dur="):
                out[name] = float(p[4:]) / 1e3
    return out


class Client:
    """One client of the load test: a kept-alive HTTP/1.1 connection to the server (as
    a real client's session would keep), opened again after a failure."""

    def __init__(self, url: str, timeout: float = 120.0):
        parts = urllib.parse.urlsplit(url)
        self.host, self.port, self.timeout = parts.hostname, parts.port, timeout
        self.conn = None

    def one(self, body: bytes) -> dict:
        """Send one plan; its status, latency (s), the server's timings (s), the solution status."""
        t0 = time.perf_counter()
        try:
            if self.conn is None:
                self.conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
            self.conn.request(
                "POST", "/v1/plan", body=body, headers={"Content-Type": "application/yaml"}
            )
            r = self.conn.getresponse()
            raw, code, head = r.read(), r.status, r.headers
            latency = time.perf_counter() - t0
            if code != 200:
                return {"code": code, "latency": latency}
            res = {
                "code": code,
                "latency": latency,
                "job": float(head["X-Wbmp-Job-Seconds"]),
                "job_cpu": float(head["X-Wbmp-Job-CPU-Seconds"]),
                "plan_cpu": float(head["X-Wbmp-Plan-CPU-Seconds"]),
                **server_timing(head["Server-Timing"]),
                "raw": raw,
            }
        except Exception:  # a failed request is a result here
            self.close()
            return {"code": -1, "latency": time.perf_counter() - t0}
        return res

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None


def run(url: str, bodies: list[bytes], clients: int) -> list[dict]:
    """Send ``bodies`` from ``clients`` threads (each waits for its answer before it sends
    the next, on its own kept-alive connection); the results in sending order."""
    results: list = [None] * len(bodies)
    cursor = iter(range(len(bodies)))
    lock = threading.Lock()

    def client():
        c = Client(url)
        try:
            while True:
                with lock:
                    i = next(cursor, None)
                if i is None:
                    return
                results[i] = c.one(bodies[i])
        finally:
            c.close()

    threads = [threading.Thread(target=client) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def _pcts(x: np.ndarray, scale: float = 1.0) -> dict:
    return {
        "p50": scale * float(np.percentile(x, 50)),
        "p95": scale * float(np.percentile(x, 95)),
        "max": scale * float(x.max()),
    }


def machine_busy_s() -> float:
    """CPU seconds every core of this machine has been busy (not idle nor waiting on I/O)."""
    fields = [int(x) for x in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    return (sum(fields[:8]) - fields[3] - fields[4]) / os.sysconf("SC_CLK_TCK")


#: per-request stages of the server's ``Server-Timing`` header reported (ms)
STAGES = ("read", "queue", "parse", "encode", "transfer")


def figures(res: list[dict], wall: float, args) -> dict:
    """Counts, latency / plan time (s) and overhead (ms) percentiles of a run.

    The criterion compares each request with itself: its latency (wall, measured by the
    client) less the time it waited for a free planner (measured by the server) less
    the plan time of that very request (wall, measured in the planner process: the
    ``plan`` call). What is left is what the service adds to planning: reading the
    body and the problem, writing the solution, the socket to the planner and HTTP.
    """
    ok = [r for r in res if r["code"] == 200]
    lat = np.array([r["latency"] for r in ok])
    plan = np.array([r["plan"] for r in ok])
    queue = np.array([r["queue"] for r in ok])
    service = lat - queue - plan
    share = np.minimum(np.array([r["plan_cpu"] for r in ok]) / plan, 1.0)
    statuses = sorted({r["status"] for r in ok})
    fig = {
        "requests": len(res),
        "failed": len(res) - len(ok),
        "clients": args.clients,
        "workers": args.workers,
        "cores": os.cpu_count(),
        "statuses": {s: sum(r["status"] == s for r in ok) for s in statuses},
        "wall_s": wall,
        "throughput_per_s": len(ok) / wall,
        "latency_s": _pcts(lat),
        "plan_s": _pcts(plan),
        "latency_minus_plan_ms": _pcts(lat - plan, 1e3),
        "service_overhead_ms": _pcts(service, 1e3),
        "service_overhead_at_full_cpu_ms": _pcts(service * share, 1e3),
        "planner_cpu_share": _pcts(share),
        "server_stages_ms": {k: _pcts(np.array([r[k] for r in ok]), 1e3) for k in STAGES},
        "app_other_ms": _pcts(
            1e3 * np.array([r["app"] - r["plan"] - sum(r[k] for k in STAGES) for r in ok])
        ),
        "http_outside_app_ms": _pcts(1e3 * (lat - np.array([r["app"] for r in ok]))),
        "plan_cpu_s": _pcts(np.array([r["plan_cpu"] for r in ok])),
        "worker_parse_and_encode_cpu_ms": _pcts(
            np.array([r["job_cpu"] - r["plan_cpu"] for r in ok]), 1e3
        ),
    }
    p95 = fig["service_overhead_ms"]["p95"]
    fig["criterion"] = {
        "compared": "per request: latency - wait for a planner - its plan time <= 30 ms at p95",
        "p95_service_overhead_ms": p95,
        "met": fig["failed"] == 0 and p95 <= 30.0,
        "met_at_full_cpu_estimate": (
            fig["failed"] == 0 and fig["service_overhead_at_full_cpu_ms"]["p95"] <= 30.0
        ),
        "p95_latency_minus_plan_ms": fig["latency_minus_plan_ms"]["p95"],
        "p95_latency_s": fig["latency_s"]["p95"],
        "p95_plan_plus_30ms_s": fig["plan_s"]["p95"] + 0.030,
    }
    return fig


def _attach_statuses(res: list[dict]) -> None:
    """The solution status of each answer, parsed after the run (not while others wait)."""
    for r in res:
        raw = r.pop("raw", None)
        if raw is not None:
            r["status"] = json.loads(raw)["status"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="planners (default: one a core)"
    )
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--requests", type=int, default=200)
    ap.add_argument("--json", type=Path, help="also write the figures here")
    args = ap.parse_args(argv)
    os.environ.setdefault("PYTHONPATH", str(Path(__file__).resolve().parents[2]))
    proc, url = start_server(["--workers", args.workers, "--queue", 64])
    try:
        pids = planner_pids(proc.pid)
        warm = run(url, problems(4 * args.workers, seed=1), args.workers)
        rss0 = {p: rss_mb(p) for p in pids}
        bodies, res, rss_track = problems(args.requests), [], []
        ours = [proc.pid, os.getpid(), *pids]
        t0, c0, b0 = time.perf_counter(), [cpu_s(p) for p in ours], machine_busy_s()
        for k in range(0, len(bodies), 50):  # memory sampled every 50 requests
            res += run(url, bodies[k : k + 50], args.clients)
            rss_track.append(round(sum(rss_mb(p) for p in pids), 1))
        wall, busy = time.perf_counter() - t0, machine_busy_s() - b0
        used = [cpu_s(p) - c for p, c in zip(ours, c0, strict=True)]
        rss1 = {p: rss_mb(p) for p in pids}
        alive = planner_pids(proc.pid)
        load = Path("/proc/loadavg").read_text().split()[:3]
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    _attach_statuses(res)
    fig = figures(res, wall, args)
    fig["http_process_cpu_ms_per_request"] = 1e3 * used[0] / max(len(res), 1)
    fig["cores_busy_with_this_test"] = round(sum(used) / wall, 2)
    fig["cores_busy_with_other_work"] = round(max(busy - sum(used), 0.0) / wall, 2)
    fig["load_average_at_end"] = [float(x) for x in load]
    fig["warmup_failed"] = sum(r["code"] != 200 for r in warm)
    fig["rss_mb_after_warmup"] = [round(rss0[p], 1) for p in pids]
    fig["rss_mb_at_end"] = [round(rss1[p], 1) for p in pids]
    fig["rss_mb_all_planners_every_50_requests"] = rss_track
    fig["same_planner_processes"] = sorted(pids) == sorted(alive)
    text = json.dumps(fig, indent=2)
    sys.stdout.write(text + "\n")
    if args.json:
        args.json.write_text(text + "\n")
    return 0 if fig["failed"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
