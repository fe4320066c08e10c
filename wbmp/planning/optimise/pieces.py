"""The per-point pieces of the trajectory NLP, and their compiled, cached form.

The NLP (:mod:`wbmp.planning.optimise.nlp`) evaluates the same expressions at every
knot, every midpoint and once at the goal. Each is one small SX function of one
configuration ``q`` (9,) and that point's parameters, returning its constraint rows
``g``, their Jacobian ``J = ∂g/∂q`` and, with multipliers ``λ``, the Hessian
``∂²(λᵀg)/∂q²`` (9, 9). Generated to C *once per robot model and slot layout* (not
per knot count, not per map: maps and goals are parameters), compiled and kept in
the user cache (:mod:`wbmp.cache`), they are evaluated over all points with
``Function.map``: 12× faster than CasADi's virtual machine and built once instead of
for every process. Without a C compiler the same SX functions run in the virtual
machine (a logged warning); the motion is the same.
"""

from __future__ import annotations

import hashlib
import logging
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from wbmp import cache
from wbmp.planning.core.kin import box_signed_distance
from wbmp.planning.core.selfcollision import capsule_clearances
from wbmp.robot.casadi_kin import frame_transforms
from wbmp.version import __version__

log = logging.getLogger("wbmp")

#: names of the pieces: (constraint, Jacobian) and Hessian function of each point kind
KINDS = ("knot", "mid", "goal")
#: parameters of the goal piece: target (3), target rotation (9, column-major),
#: cos tolerance (1), base goal (3)
GOAL_PARAMS = 16
GOAL_ROWS = 7
#: modules whose source defines the pieces' expressions (part of the cache key)
_SOURCES = (
    "wbmp/planning/optimise/pieces.py",
    "wbmp/planning/core/selfcollision.py",
    "wbmp/planning/core/kin.py",
    "wbmp/robot/casadi_kin.py",
)


@dataclass(frozen=True)
class PointLayout:
    """Sizes of one point's slots: sphere slots (their frames), footprint circles,
    capsule pairs, base-box slots (the last two at knots only) and ``self_pool``: the
    number of self-collision rows, each the clearance of a pair chosen by a one-hot
    parameter (None: one row per pair, no parameters)."""

    sphere_slots: tuple
    circles: int
    n_pairs: int
    box_slots: tuple
    self_pool: int | None = None

    @property
    def n_self(self) -> int:
        """Self-collision rows at a knot."""
        return self.n_pairs if self.self_pool is None else min(self.self_pool, self.n_pairs)

    @property
    def n_self_params(self) -> int:
        """Parameters of the self-collision rows at a knot (one-hot (pairs) + offset each)."""
        return 0 if self.self_pool is None else self.n_self * (self.n_pairs + 1)

    def n_params(self, kind: str) -> int:
        """Parameters of a point of ``kind`` (knot / mid / goal)."""
        if kind == "goal":
            return GOAL_PARAMS
        n = 7 * len(self.sphere_slots) + 5 * self.circles
        return n + (4 * len(self.box_slots) + self.n_self_params if kind == "knot" else 0)

    @property
    def n_map(self) -> int:
        """Rows against the map (spheres, then circles) at every point."""
        return len(self.sphere_slots) + self.circles

    def n_rows(self, kind: str) -> int:
        """Constraint rows of a point of ``kind``."""
        if kind == "goal":
            return GOAL_ROWS
        return self.n_map + (self.n_self + len(self.box_slots) if kind == "knot" else 0)


def point_expressions(robot, layout: PointLayout, pairs, kind: str):
    """SX (q, p, g) of one point of ``kind`` (see the NLP module docstring for the rows)."""

    q = ca.SX.sym("q", 9)
    p = ca.SX.sym("p", layout.n_params(kind))
    off = [0]

    def take(n):
        out = p[off[0] : off[0] + n]
        off[0] += n
        return out

    if kind == "goal":
        target, Rt, cos_tol, base_goal = (take(n) for n in (3, 9, 1, 3))
        T = robot.casadi.tool_pose(q)
        Rt = ca.reshape(Rt, 3, 3)
        g = ca.vertcat(T[:3, 3] - target, ca.trace(Rt.T @ T[:3, :3]) - cos_tol, q[:3] - base_goal)
        return q, p, g
    tf = frame_transforms(robot.model, q)
    fid = {f.name: i for i, f in enumerate(robot.model.frames)}
    Rb, pb = tf[fid["base_link"]]

    def point(frame, loc):
        R, t = tf[fid[frame]]
        return R @ loc + t

    out = []
    for f in layout.sphere_slots:
        loc, gr, k = take(3), take(3), take(1)
        out.append(ca.dot(gr, point(f, loc)) + k)
    for _ in range(layout.circles):
        loc, gr, k = take(2), take(2), take(1)
        th = q[2]
        px = q[0] + ca.cos(th) * loc[0] - ca.sin(th) * loc[1]
        py = q[1] + ca.sin(th) * loc[0] + ca.cos(th) * loc[1]
        out.append(gr[0] * px + gr[1] * py + k)
    if kind == "knot":
        jt = {}
        fid_joint = {j: fid[robot.model.names[j]] for j in range(robot.model.njoints)}
        clr = capsule_clearances(robot, lambda j: jt.setdefault(j, tf[fid_joint[j]]), pairs)
        lo, hi = robot.base_box
        for f in layout.box_slots:
            loc, rr = take(3), take(1)
            out.append(box_signed_distance(Rb.T @ (point(f, loc) - pb), lo, hi) - rr)
        if layout.self_pool is None:
            out.insert(len(out) - len(layout.box_slots), clr)
        else:  # a pool: each row the pair its one-hot selects, plus an offset (1: unused)
            rows = [ca.dot(take(layout.n_pairs), clr) + take(1) for _ in range(layout.n_self)]
            out.insert(len(out) - len(layout.box_slots), ca.vertcat(*rows))
    return q, p, ca.vertcat(*out)


def sx_pieces(robot, layout: PointLayout, pairs) -> dict:
    """The SX Functions ``{kind: (fun, hess)}``: ``fun(q, p) -> (g, J)``,
    ``hess(q, p, lam) -> H`` (9, 9)."""
    out = {}
    for kind in KINDS:
        q, p, g = point_expressions(robot, layout, pairs, kind)
        lam = ca.SX.sym("lam", g.shape[0])
        fun = ca.Function(f"wbmp_{kind}", [q, p], [g, ca.jacobian(g, q)])
        H = ca.hessian(ca.dot(lam, g), q)[0]
        out[kind] = (fun, ca.Function(f"wbmp_{kind}_h", [q, p, lam], [H]))
    return out


def cache_key(robot, layout: PointLayout) -> dict:
    """Everything the compiled pieces depend on."""
    root = Path(__file__).resolve().parents[3]  # the folder holding the wbmp package
    src = hashlib.sha256()
    for rel in _SOURCES:
        src.update((root / rel).read_bytes())
    model = hashlib.sha256(Path(robot.model_yaml).read_bytes())
    model.update(Path(robot.urdf_path).read_bytes())
    return {
        "wbmp": __version__,
        "casadi": ca.__version__,
        "cflags": list(cache.CFLAGS),
        "model": model.hexdigest(),
        "layout": repr(layout),
        "sources": src.hexdigest(),
    }


def _self_test_inputs(fun: ca.Function, seed: int) -> list:
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1.0, 1.0, fun.size1_in(i)).tolist() for i in range(fun.n_in())]


def _evaluate(fun: ca.Function, args) -> list:
    return [np.asarray(v).ravel().tolist() for v in fun.call([ca.DM(a) for a in args])]


def _self_test(funs: dict, expected: dict) -> bool:
    """True when every function reproduces the outputs recorded at build time (1e-9)."""
    for name, fun in funs.items():
        rec = expected.get(name)
        if rec is None:
            return False
        got = _evaluate(fun, rec["inputs"])
        for a, b in zip(got, rec["outputs"], strict=True):
            if len(a) != len(b) or not np.allclose(a, b, rtol=1e-9, atol=1e-9):
                return False
    return True


def _build_library(pieces: dict, key: dict) -> Path | None:
    """Generate, compile and store the pieces' library; its path, None without a compiler."""
    cc = cache.c_compiler()
    if cc is None:
        log.warning(
            "no C compiler found (set CC or install gcc): the trajectory optimiser runs in "
            "CasADi's virtual machine, several times slower"
        )
        return None
    funs = {f.name(): f for pair in pieces.values() for f in pair}
    t0 = time.perf_counter()
    log.warning(
        "compiling the trajectory optimiser for this robot model once (C, about 10 s); "
        "it is kept in %s",
        cache.cache_dir(),
    )
    with tempfile.TemporaryDirectory() as tmp:
        gen = ca.CodeGenerator("wbmp_pieces.c", {"with_header": False})
        for f in funs.values():
            gen.add(f)
        c_file = Path(gen.generate(tmp + "/"))
        so = Path(tmp) / "wbmp_pieces.so"
        try:
            cache.compile_shared(c_file, so, cc)
        except (RuntimeError, OSError) as e:
            log.warning("compiling the optimiser failed (%s): using the virtual machine", e)
            return None
        expected = {}
        for name, f in funs.items():
            args = _self_test_inputs(f, len(expected))
            expected[name] = {"inputs": args, "outputs": _evaluate(f, args)}
        d = cache.store_entry(
            "solver",
            "pieces",
            key,
            {"wbmp_pieces.so": so},
            "wbmp_pieces.so",
            {"self_test": expected, "build_seconds": time.perf_counter() - t0},
        )
    log.warning("compiled the trajectory optimiser in %.1f s", time.perf_counter() - t0)
    return d / "wbmp_pieces.so"


def _load_library(key: dict, names) -> dict | None:
    """The compiled pieces from a valid cache entry (checksum and self-test), else None."""
    found = cache.load_entry("solver", "pieces", key, "wbmp_pieces.so")
    if found is None:
        return None
    so, meta = found
    try:
        funs = {n: ca.external(n, str(so)) for n in names}
    except RuntimeError:
        funs = None
    if funs is None or not _self_test(funs, meta.get("self_test", {})):
        log.warning("cached optimiser %s failed its self-test: rebuilding it", so.parent)
        cache.remove_entry(so.parent)
        return None
    return funs


def load_pieces(robot, layout: PointLayout, pairs, compiled: bool = True) -> tuple[dict, bool]:
    """``({kind: (fun, hess)}, is_compiled)``: compiled from the cache (built on a miss),
    or the SX functions when ``compiled`` is False or no compiler is available."""
    names = [f"wbmp_{k}{s}" for k in KINDS for s in ("", "_h")]
    if compiled:
        key = cache_key(robot, layout)
        funs = _load_library(key, names)
        if funs is None:
            so = _build_library(sx_pieces(robot, layout, pairs), key)
            funs = _load_library(key, names) if so is not None else None
        if funs is not None:
            return {k: (funs[f"wbmp_{k}"], funs[f"wbmp_{k}_h"]) for k in KINDS}, True
    return sx_pieces(robot, layout, pairs), False
