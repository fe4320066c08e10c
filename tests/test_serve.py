"""``wbmp serve``: a real server (2 planner processes) on an ephemeral port on 127.0.0.1.

Planning through it gives what ``wbmp solve`` gives; every bad request is answered
with its code and the message ``wbmp solve`` prints, and the server keeps serving;
a dead planner is answered with 500 and replaced; the page plans a clicked target
in headless chromium and plays the motion.
"""

from __future__ import annotations

import http.client
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")

from wbmp.errors import InputError  # noqa: E402
from wbmp.paths import problems_dir  # noqa: E402
from wbmp.problem import load_problem  # noqa: E402
from wbmp.serve.loadtest import (  # noqa: E402
    Client,
    figures,
    planner_pids,
    problems,
    run,
    start_server,
)
from wbmp.serve.request import problem_from_body  # noqa: E402
from wbmp.serve.workers import DIE_ON_ENV  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
OPEN_ROOM = problems_dir() / "open_room.yaml"
BAD = Path(__file__).parent / "data" / "bad_problems"
MAX_BODY = 65536


def _planner_pids(server_pid: int) -> set[int]:
    return set(planner_pids(server_pid))


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``wbmp serve`` with 2 planners, a small queue and body limit, root a temp folder."""
    root = tmp_path_factory.mktemp("serve_root")
    shutil.copytree(BAD, root, dirs_exist_ok=True)  # the data files the bad problems name
    (root / "maps").mkdir()
    (root / "maps" / "note.yaml").write_text("a: 1\n")
    (root / "outside").symlink_to("/etc")
    env = dict(os.environ, PYTHONPATH=str(REPO), **{DIE_ON_ENV: "die_here"})
    args = ["--workers", 2, "--root", root, "--queue", 1, "--max-body", MAX_BODY]
    try:
        proc, url = start_server([*args, "--time-limit-cap", 20], env=env)
    except RuntimeError as exc:
        pytest.fail(str(exc))
    yield {"url": url, "root": root, "pid": proc.pid}
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
    assert proc.returncode is not None


def post(url: str, body: bytes, ctype: str | None = "application/yaml", path="/v1/plan"):
    """``(status, parsed JSON)`` of one POST (60 s bound)."""
    headers = {"Content-Type": ctype} if ctype else {}
    req = urllib.request.Request(url + path, data=body, method="POST", headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read())


def get(url: str, path: str):
    with urllib.request.urlopen(url + path, timeout=30) as r:
        return r.status, json.loads(r.read())


def healthy(url: str) -> bool:
    status, doc = get(url, "/v1/health")
    return status == 200 and doc["status"] == "ok" and doc["workers"] == 2


def cli_message(path: Path) -> str:
    """What ``wbmp solve PATH`` prints after ``wbmp: error: `` (the loader's InputError)."""
    with pytest.raises(InputError) as info:
        load_problem(path)
    return str(info.value)


def test_health_and_listens_on_loopback_only(server):
    status, doc = get(server["url"], "/v1/health")
    assert status == 200 and doc == {"status": "ok", "workers": 2, "queued": 0}
    assert server["url"].startswith("http://127.0.0.1:")


def test_same_solution_as_wbmp_solve(server, tmp_path):
    out = tmp_path / "cli.json"
    subprocess.run(
        [sys.executable, "-m", "wbmp.cli", "solve", str(OPEN_ROOM), "-o", str(out), "-q"],
        env=dict(os.environ, PYTHONPATH=str(REPO)),
        check=True,
        timeout=120,
    )
    cli = json.loads(out.read_text())
    status, served = post(server["url"], OPEN_ROOM.read_bytes())
    assert status == 200
    assert served["status"] == cli["status"] == "solved"
    q_cli, q_srv = np.array(cli["trajectory"]["q"]), np.array(served["trajectory"]["q"])
    assert q_srv.shape == q_cli.shape and q_srv.shape[1] == 9
    np.testing.assert_allclose(q_srv, q_cli, atol=1e-9)
    np.testing.assert_allclose(served["trajectory"]["t"], cli["trajectory"]["t"], atol=1e-12)
    # the same problem as JSON (sniffed: no Content-Type) and through the client
    from wbmp.client import plan

    as_json = json.dumps(load_problem(OPEN_ROOM).to_dict()).encode()
    status, again = post(server["url"], as_json, ctype=None)
    assert status == 200 and again["status"] == "solved"
    np.testing.assert_allclose(again["trajectory"]["q"], q_cli, atol=1e-9)
    for given in (str(OPEN_ROOM), load_problem(OPEN_ROOM).to_dict()):  # a path, a dict
        by_client = plan(server["url"], given)
        np.testing.assert_allclose(by_client["trajectory"]["q"], q_cli, atol=1e-9)
    assert set(served) == set(cli) - {"problem_file"}


def test_served_bytes_pass_wbmp_verify_and_carry_server_timing(server, tmp_path):
    """The answer's bytes as they come (no re-encoding here) are a solution the judge
    accepts; its ``Server-Timing`` stages add up within the request's time."""
    req = urllib.request.Request(
        server["url"] + "/v1/plan",
        data=OPEN_ROOM.read_bytes(),
        method="POST",
        headers={"Content-Type": "application/yaml"},
    )
    with urllib.request.urlopen(req, timeout=60) as r:
        raw, timing = r.read(), r.headers["Server-Timing"]
        plan_s = float(r.headers["X-Wbmp-Plan-Seconds"])
    stages = {
        m.split(";")[0].strip(): float(m.split("dur=")[1].split(";")[0]) for m in timing.split(",")
    }
    assert set(stages) == {"read", "queue", "parse", "plan", "encode", "transfer", "app"}
    assert abs(stages["plan"] / 1e3 - plan_s) < 2e-4 and plan_s > 0.01
    assert stages["app"] >= sum(v for k, v in stages.items() if k != "app") - 0.05
    path = tmp_path / "served.json"
    path.write_bytes(raw)
    done = subprocess.run(
        [sys.executable, "-m", "wbmp.cli", "verify", str(OPEN_ROOM), str(path)],
        env=dict(os.environ, PYTHONPATH=str(REPO)),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_load_test_clients_and_figures(server):
    """Two kept-alive clients, four plans: every answer 200 and solved; each request's
    latency holds its plan time, and the figures compare each request with itself."""
    res = run(server["url"], problems(4, seed=3), clients=2)
    assert [r["code"] for r in res] == [200] * 4
    for r in res:
        assert r["latency"] >= r["app"] >= r["plan"] + r["parse"] + r["encode"] - 1e-4
        assert r["job"] >= r["plan"] > 0.01
        assert json.loads(r.pop("raw"))["status"] == "solved"
        r["status"] = "solved"
    fig = figures(res, wall=1.0, args=type("Args", (), {"clients": 2, "workers": 2}))
    assert fig["failed"] == 0 and fig["statuses"] == {"solved": 4}
    over = fig["service_overhead_ms"]
    assert 0.0 < over["p50"] <= over["p95"] <= over["max"]
    assert fig["criterion"]["p95_service_overhead_ms"] == over["p95"]
    c = Client(server["url"])
    assert c.one(b"not: [a problem")["code"] == 400  # the connection lives on after a 400
    assert c.one(problems(1, seed=4)[0])["code"] == 200
    c.close()


def test_bad_problems_get_the_cli_message(server):
    """Each broken problem of the CLI tests: 400 and the text ``wbmp solve`` prints."""
    checked = 0
    for path in sorted(BAD.glob("*.yaml")):
        expected = cli_message(path)
        assert expected.startswith(f"{path}: ")
        # data files next to the problem are found in the server's root, which has copies
        expected = expected[len(f"{path}: ") :].replace(str(BAD.resolve()), str(server["root"]))
        status, doc = post(server["url"], path.read_bytes())
        assert (status, doc) == (400, {"error": expected}), path.name
        checked += 1
    assert checked >= 70
    assert healthy(server["url"])


def test_the_cli_prints_the_same_line(server, tmp_path):
    bad = tmp_path / "bad.yaml"
    text = OPEN_ROOM.read_text().replace("position: [5.15, 3.0, 0.9]", "position: [5.15, 3.0]")
    bad.write_text(text)
    run = subprocess.run(
        [sys.executable, "-m", "wbmp.cli", "solve", str(bad)],
        text=True,
        capture_output=True,
        env=dict(os.environ, PYTHONPATH=str(REPO)),
        timeout=60,
    )
    assert run.returncode == 2
    status, doc = post(server["url"], text.encode())
    assert status == 400
    assert doc["error"] == "goal.end_effector.position: expected a list of 3 numbers, got 2 items"
    assert run.stderr.strip() == f"wbmp: error: {bad}: {doc['error']}"
    from wbmp.client import plan

    with pytest.raises(InputError, match=re.escape(doc["error"])):
        plan(server["url"], text)


def _with_world(extra: str) -> bytes:
    text = OPEN_ROOM.read_text().replace(
        "  sensing: {mode: exact}", f"{extra}\n  sensing: {{mode: exact}}"
    )
    return text.encode()


@pytest.mark.parametrize(
    ("line", "words"),
    [
        ("  occupancy_map: /etc/passwd", "expected a path relative to the server's root"),
        ("  occupancy_map: ../../../../etc/passwd", "leaves the server's root folder"),
        ("  occupancy_map: maps/../../x.yaml", "leaves the server's root folder"),
        ("  occupancy_map: outside/passwd", "leaves the server's root folder"),
        ("  occupancy_map: ~/x.yaml", "expected a path relative to the server's root"),
        ("  map: /etc/hostname", "expected a path relative to the server's root"),
        ("  point_clouds: [{file: outside/hosts}]", "leaves the server's root folder"),
        ("  rosbag: {path: /etc, depth_topic: /d}", "expected a path relative to the server's"),
        ("  occupancy_map: maps/none.yaml", "file not found"),
    ],
)
def test_paths_stay_inside_root(server, line, words):
    status, doc = post(server["url"], _with_world(line))
    assert status == 400, doc
    assert words in doc["error"] and doc["error"].startswith("world.")
    assert "root:" not in doc["error"] and "passwd\n" not in doc["error"]


def test_robot_path_outside_root_is_refused(server):
    text = OPEN_ROOM.read_text().replace("robot: robuter_ulm", "robot: ../../etc/passwd")
    status, doc = post(server["url"], text.encode())
    assert (status, doc["error"].split(":")[0]) == (400, "robot")
    assert "leaves the server's root folder" in doc["error"]


def test_request_paths_resolve_inside_root(tmp_path):
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / "map.yaml").write_text("image: map.pgm\n")
    body = _with_world("  occupancy_map: m/map.yaml")
    problem = problem_from_body(body, None, tmp_path, 20.0)
    assert problem.world.occupancy_map == (tmp_path / "m" / "map.yaml").resolve()
    # without root, the problem path resolves in the current folder as before
    from wbmp.problem import Problem
    from wbmp.serve.request import parse_body

    free = Problem.from_dict(parse_body(OPEN_ROOM.read_bytes()))
    assert free.base_dir == Path.cwd()


def test_time_limit_is_capped(tmp_path):
    body = OPEN_ROOM.read_text().replace("  seed: 0", "  seed: 0\n  time_limit: 900").encode()
    assert problem_from_body(body, None, tmp_path, 7.5).options.time_limit == 7.5
    assert problem_from_body(OPEN_ROOM.read_bytes(), None, tmp_path, 7.5).options.time_limit == 7.5
    assert problem_from_body(OPEN_ROOM.read_bytes(), None, tmp_path, 60).options.time_limit == 10


@pytest.mark.parametrize(
    ("body", "ctype", "words"),
    [
        (b"a: [1, 2\n", "application/yaml", "YAML syntax error at line 2"),
        (b'{"start": ', "application/json", "JSON syntax error at line 1"),
        (b"[1, 2]", "application/json", "expected a mapping at the top level"),
        (b"", None, "the file is empty"),
        (b"\xff\xfe junk", None, "not a text file"),
        (b"a: !!python/object/apply:os.system ['true']\n", None, "invalid YAML"),
        (b"x: &a [1, 2]\ny: *a\n", None, "YAML aliases (*a) are not accepted"),
        (b'{"start": 1, "start": 2}', None, "duplicate key 'start'"),
    ],
)
def test_bad_bodies(server, body, ctype, words):
    status, doc = post(server["url"], body, ctype)
    assert status == 400 and words in doc["error"], doc


def test_body_over_the_limit_is_413(server):
    big = OPEN_ROOM.read_bytes() + b"#" * MAX_BODY
    status, doc = post(server["url"], big)
    assert status == 413 and f"limit of {MAX_BODY} bytes" in doc["error"]
    # without a Content-Length (chunked), the limit holds while reading
    host, port = server["url"].removeprefix("http://").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=30)
    conn.request(
        "POST",
        "/v1/plan",
        body=iter([b"#" * 40000] * 3),
        encode_chunked=True,
        headers={"Content-Type": "application/yaml"},
    )
    resp = conn.getresponse()
    assert resp.status == 413 and "limit" in json.loads(resp.read())["error"]
    conn.close()
    assert healthy(server["url"])


def test_full_queue_is_429(server):
    """2 planners busy + 1 waiting: the other concurrent requests are refused, none fails."""
    body = OPEN_ROOM.read_bytes()
    results = []
    threads = [
        threading.Thread(target=lambda: results.append(post(server["url"], body))) for _ in range(8)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    codes = sorted(code for code, _ in results)
    assert len(codes) == 8 and set(codes) <= {200, 429}, codes
    assert 1 <= codes.count(429) <= 5 and codes.count(200) >= 3, codes
    busy = next(doc for code, doc in results if code == 429)
    assert "busy" in busy["error"]
    assert healthy(server["url"])


def test_dead_planner_is_500_and_replaced(server):
    before = _planner_pids(server["pid"])
    assert len(before) == 2
    text = OPEN_ROOM.read_text().replace("name: open_room", "name: die_here")
    status, doc = post(server["url"], text.encode())
    assert status == 500 and "died" in doc["error"] and "replaced" in doc["error"]
    status, sol = post(server["url"], OPEN_ROOM.read_bytes())
    assert status == 200 and sol["status"] == "solved"
    deadline = time.monotonic() + 60
    while len(after := _planner_pids(server["pid"])) != 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert len(after) == 2 and len(after & before) == 1  # one new process
    assert healthy(server["url"])


def test_page_click_plans_and_plays_the_motion(server):
    """Headless chromium: load /, click the table top, the plan comes back and plays."""
    pytest.importorskip("websocket")
    from cdp_browser import Browser, chromium_path

    if chromium_path() is None:
        pytest.skip("no chromium installed")
    status, doc = get(server["url"], "/v1/problems")
    assert "open_room" in doc["problems"]
    robot = (
        "(function(){var r=wbmp.viewer.scene_tree.children['meshcat'].children['wbmp']"
        ".children['robot'];var o=r.children['base_box'].object;"
        "var v=new MeshCat.THREE.Vector3();o.getWorldPosition(v);"
        "var l=r.object.parent.worldToLocal(v);return [l.x,l.y,l.z];})()"
    )
    with Browser() as b:
        b.navigate(server["url"] + "/")
        assert (
            b.wait_for("window.wbmp && /ready|error/.test(wbmp.phase) && wbmp.phase", 90) == "ready"
        )
        table_top = [5.15, 3.0, 0.75]  # the table's near edge is at x = 5.0, its top at 0.75 m
        x, y = b.evaluate(f"wbmp.project({table_top})")
        assert np.hypot(*(np.array(b.evaluate(robot))[:2] - [1.5, 1.5])) < 0.3  # at the start
        b.click(x, y)
        assert b.wait_for("/done|error/.test(wbmp.phase) && wbmp.phase", 90) == "done"
        target = np.array(b.evaluate("wbmp.target"))
        np.testing.assert_allclose(target, [5.15, 3.0, 0.9], atol=0.03)  # 0.15 m over the top
        sol = b.evaluate("wbmp.solution")
        assert sol["status"] == "solved"
        assert b.evaluate("wbmp.viewer.animator.actions.length") > 0
        t, q = np.array(sol["trajectory"]["t"]), np.array(sol["trajectory"]["q"])
        # it plays: the animation clock runs to the motion's end, the robot drawn there
        b.wait_for(f"wbmp.viewer.animator.time >= {t[-1] - 0.05}", t[-1] + 30)
        assert np.hypot(*(np.array(b.evaluate(robot))[:2] - q[-1, :2])) < 0.3
        # and the drawn robot follows the planned base path along the way
        for frac in (0.0, 0.5):
            b.evaluate(f"wbmp.viewer.animator.seek({frac * t[-1]})")
            k = int(np.searchsorted(t, frac * t[-1]))
            assert np.hypot(*(np.array(b.evaluate(robot))[:2] - q[k, :2])) < 0.3, frac
        assert np.hypot(*(q[-1, :2] - q[0, :2])) > 1.5  # the base drove across the room
        status_text = b.evaluate("document.getElementById('status').textContent")
        facts = b.evaluate("document.getElementById('facts').innerText")
        assert status_text.startswith("solved") and "motion time" in facts


def test_view_of_an_unknown_bundled_problem_is_400(server):
    status, doc = post(
        server["url"], b'{"bundled": "../../etc/passwd"}', "application/json", path="/v1/view"
    )
    assert status == 400 and doc["error"].startswith("bundled: unknown bundled problem")
    status, doc = post(
        server["url"],
        b'{"bundled": "open_room", "target": [50, 3, 0.9]}',
        "application/json",
        path="/v1/view",
    )
    assert status == 400 and "outside world.bounds" in doc["error"]


def test_options_are_checked():
    from wbmp.serve.limits import ServeOptions

    assert ServeOptions().host == "127.0.0.1"
    for kw, flag in [
        ({"workers": 0}, "--workers"),
        ({"port": 70000}, "--port"),
        ({"time_limit_cap": 0}, "--time-limit-cap"),
        ({"queue": -1}, "--queue"),
        ({"root": "/nonexistent/x"}, "--root"),
    ]:
        with pytest.raises(InputError) as info:
            ServeOptions(**kw)
        assert info.value.field == flag
