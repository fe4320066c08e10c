"""The page of ``wbmp serve`` at ``/``: pick a problem, click a target, watch the motion.

One HTML document with meshcat's viewer (its bundled JavaScript, served by the
server at ``/static/meshcat.js``: no CDN, works offline). The page asks
``POST /v1/view`` for a problem's scene (map, robot at the start, target);
a click on a surface (a pick with three.js' ``Raycaster``, robot and markers
excluded) puts the tool target ``lift`` m above the hit point along the surface
normal and asks ``POST /v1/view`` with ``plan: true``: the reply's scene holds
the planned motion, which meshcat plays; status and timings are listed beside.

``window.wbmp`` exposes the page's state (``phase``: ``loading`` / ``ready`` /
``planning`` / ``done`` / ``error``; ``solution``; ``target``) and
``project([x, y, z])`` (world point -> page pixels) for scripts and tests.
"""

from __future__ import annotations

_PAGE = r"""<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>wbmp serve</title>
<style>
  body { margin: 0; font: 14px sans-serif; display: flex; height: 100vh; overflow: hidden; }
  #view { flex: 1; position: relative; min-width: 0; }
  #meshcat-pane { width: 100%; height: 100%; }
  #side { width: 330px; padding: 10px 14px; overflow-y: auto; border-left: 1px solid #ccc;
          box-sizing: border-box; }
  #side h2 { margin: 4px 0 10px; font-size: 18px; }
  #side label { display: block; margin: 8px 0 4px; }
  #side textarea { width: 100%; height: 160px; font: 12px monospace; box-sizing: border-box; }
  #status { margin: 12px 0; padding: 8px; background: #f2f2f2; white-space: pre-wrap; }
  #status.error { background: #fde8e8; } #status.ok { background: #e6f6e6; }
  table { border-collapse: collapse; width: 100%; } td { padding: 2px 4px; }
  td.v { text-align: right; font-family: monospace; }
</style>
</head>
<body>
<div id="view"><div id="meshcat-pane"></div></div>
<div id="side">
  <h2>wbmp planner</h2>
  <label for="problem">Problem</label>
  <select id="problem"></select> <button id="show">Show</button>
  <details>
    <summary>or post a problem (YAML or JSON)</summary>
    <textarea id="text" spellcheck="false"
      placeholder="start: ...&#10;goal: ...&#10;world: ..."></textarea>
    <button id="post">Show this problem</button>
  </details>
  <label for="lift">Target height above the clicked surface (m)</label>
  <input id="lift" type="number" value="0.15" step="0.05" min="0">
  <p>Click a surface in the view: the tool target goes there, the planner plans, and the
     motion plays. Drag to turn the view, scroll to zoom.</p>
  <div id="status">loading ...</div>
  <table id="facts"></table>
</div>
<script src="/static/meshcat.js"></script>
<script>
(function () {
  var THREE = MeshCat.THREE;
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  var SKIP = {robot: 1, ghosts: 1, route: 1, target: 1};
  var wbmp = {phase: "loading", solution: null, target: null, problem: null, scenes: 0,
              source: null, error: null, viewer: viewer};
  window.wbmp = wbmp;
  var $ = function (id) { return document.getElementById(id); };

  function setStatus(text, kind) {
    var s = $("status"); s.textContent = text; s.className = kind || "";
  }
  function facts(rows) {
    var t = $("facts"); t.innerHTML = "";
    rows.forEach(function (r) {
      var tr = document.createElement("tr");
      var a = document.createElement("td"); a.textContent = r[0];
      var b = document.createElement("td"); b.textContent = r[1]; b.className = "v";
      tr.appendChild(a); tr.appendChild(b); t.appendChild(tr);
    });
  }
  function fmt(x, unit, digits) {
    if (x === null || x === undefined) return "—";
    return x.toFixed(digits === undefined ? 3 : digits) + " " + unit;
  }
  function xyz(v) { return v.map(function (c) { return c.toFixed(2); }).join(", "); }
  function applyScene(commands) {
    viewer.animator.clear();
    viewer.handle_command({type: "delete", path: "/meshcat/wbmp"});
    commands.forEach(function (b64) {
      var raw = atob(b64), bytes = new Uint8Array(raw.length);
      for (var i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
      viewer.handle_command_bytearray(bytes);
    });
    wbmp.scenes += 1;
  }
  function root() {  // meshcat's Python side draws under /meshcat
    var m = viewer.scene_tree.children["meshcat"];
    return m && m.children["wbmp"];
  }

  function request(job) {
    return fetch("/v1/view", {method: "POST", headers: {"Content-Type": "application/json"},
                              body: JSON.stringify(job)})
      .then(function (r) {
        return r.json().then(function (d) { d.httpStatus = r.status; return d; });
      });
  }
  function failed(d) {
    wbmp.phase = "error"; wbmp.error = d.error || ("HTTP " + d.httpStatus);
    setStatus(wbmp.error, "error");
  }
  function show(source) {
    wbmp.phase = "loading"; wbmp.source = source; wbmp.solution = null;
    setStatus("building the map ...");
    var t0 = performance.now();
    return request(Object.assign({plan: false}, source)).then(function (d) {
      if (d.httpStatus !== 200) return failed(d);
      applyScene(d.commands); wbmp.problem = d.problem;
      wbmp.target = d.problem.target; wbmp.phase = "ready";
      setStatus(d.problem.name + ": click a surface to set the tool target");
      facts([["start base", xyz(d.problem.start)],
             ["scene", ((performance.now() - t0) / 1000).toFixed(2) + " s"]]);
    }).catch(function (e) { failed({error: String(e)}); });
  }
  function plan(target) {
    if (wbmp.phase === "planning" || !wbmp.source) return;
    wbmp.phase = "planning"; wbmp.target = target;
    setStatus("planning to [" + xyz(target) + "] ...");
    var t0 = performance.now();
    request(Object.assign({plan: true, target: target}, wbmp.source)).then(function (d) {
      if (d.httpStatus !== 200) return failed(d);
      var sol = JSON.parse(d.solution);
      applyScene(d.commands); wbmp.solution = sol; wbmp.phase = "done";
      setStatus(sol.status + (sol.message ? ": " + sol.message : ""), sol.success ? "ok" : "error");
      var rows = [["target (m)", xyz(target)],
                  ["motion time", fmt(sol.metrics.motion_time_s, "s", 2)],
                  ["plan (worker)", fmt(d.plan_s, "s")],
                  ["round trip", fmt((performance.now() - t0) / 1000, "s")],
                  ["tool error", fmt(sol.end_effector.position_error_m === null ? null :
                                     1000 * sol.end_effector.position_error_m, "mm", 1)]];
      Object.keys(sol.timing_s).forEach(function (k) {
        if (sol.timing_s[k]) rows.push(["  " + k, fmt(sol.timing_s[k], "s")]);
      });
      facts(rows);
    }).catch(function (e) { failed({error: String(e)}); });
  }

  function pickables() {
    var r = root(), out = [];
    if (!r) return out;
    Object.keys(r.children).forEach(function (k) { if (!SKIP[k]) out.push(r.children[k].object); });
    return out;
  }
  function solid(hit) {
    var m = hit.object.material;
    if (!hit.object.visible || !m) return false;
    return !(m.transparent && m.opacity < 0.3);
  }
  function pick(x, y) {
    var rect = viewer.renderer.domElement.getBoundingClientRect();
    var ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1,
                                -((y - rect.top) / rect.height) * 2 + 1);
    var ray = new THREE.Raycaster();
    ray.params.Points.threshold = 0.03;
    ray.setFromCamera(ndc, viewer.camera);
    var hits = ray.intersectObjects(pickables(), true).filter(solid);
    if (!hits.length) return null;
    var h = hits[0], p = h.point.clone(), n = new THREE.Vector3(0, 1, 0);  // scene up: y
    if (h.face) n = h.face.normal.clone().transformDirection(h.object.matrixWorld);
    if (n.dot(ray.ray.direction) > 0) n.negate();
    p.add(n.multiplyScalar(parseFloat($("lift").value) || 0));
    var local = root().object.worldToLocal(p);
    return [local.x, local.y, local.z];
  }
  wbmp.project = function (xyz) {
    var v = root().object.localToWorld(new THREE.Vector3(xyz[0], xyz[1], xyz[2]));
    v.project(viewer.camera);
    var rect = viewer.renderer.domElement.getBoundingClientRect();
    return [rect.left + (v.x + 1) / 2 * rect.width, rect.top + (1 - v.y) / 2 * rect.height];
  };
  wbmp.pick = pick;

  // the orbit controls capture the pointer on the pane: listen there, not on the canvas
  var down = null, pane = $("meshcat-pane");
  pane.addEventListener("pointerdown", function (e) { down = [e.clientX, e.clientY]; });
  pane.addEventListener("pointerup", function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    down = null;
    var target = pick(e.clientX, e.clientY);
    if (target) plan(target);
  });

  $("show").onclick = function () { show({bundled: $("problem").value}); };
  $("post").onclick = function () { show({problem: $("text").value}); };
  fetch("/v1/problems").then(function (r) { return r.json(); }).then(function (d) {
    d.problems.forEach(function (name) {
      var o = document.createElement("option"); o.value = o.textContent = name;
      $("problem").appendChild(o);
    });
    if (d.problems.indexOf("open_room") >= 0) $("problem").value = "open_room";
    if (d.problems.length) show({bundled: $("problem").value});
  });
})();
</script>
</body>
</html>
"""


def page_html() -> str:
    """The page's HTML (one document; the viewer script is loaded from ``/static/meshcat.js``)."""
    return _PAGE
