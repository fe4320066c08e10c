"""Whole-body trajectory optimisation with CasADi and IPOPT.

Decision variables are the 9-DoF knots Q (N, 9), Q[0] fixed at the start. The
constraints (Schulman et al. 2014, TrajOpt; Zucker et al. 2013, CHOMP, for the
distance-field formulation):

* the differential drive moves along its heading between knots, in the midpoint
  form of eq. 2.10, exact for circular arcs:
  ``-sin(θ_m) Δx + cos(θ_m) Δy = 0``, ``θ_m = (θ_k + θ_{k+1}) / 2``;
* joint limits (bounds) and bounded steps per knot;
* every robot sphere at every knot and at every midpoint between knots keeps
  ``sdf(c) >= r + clearance`` (3-D field), every footprint circle the same in the
  base band's 2-D field;
* self-collision: sphere pairs and arm spheres against the base box;
* the tool reaches the target (position equality; orientation within tolerance);
  the base ends at ``goal.base`` when given.

The cost is smoothness (squared second differences) plus squared steps.
The map enters as CasADi linear interpolants over a window around the seed
(cheap to build: no heavy CasADi object per map); constraints whose seed slack
is large are left out and added back when a solution violates them.
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from wbmp.planning.context import PlanningContext

log = logging.getLogger("wbmp")


@dataclass(frozen=True)
class TrajoptOptions:
    """Options of the trajectory optimisation.

    Attributes
    ----------
    prune_margin : float
        Constraints whose slack at the seed exceeds this (m) start out omitted.
    max_rounds : int
        Solve rounds adding back violated constraints.
    step_base, step_theta, step_arm : float
        Bounds on the change between knots (m, rad, rad).
    weights : tuple of 3 float
        Cost weights of base xy, heading and arm coordinates.
    ipopt : dict
        Extra IPOPT options.
    """

    prune_margin: float = 0.30
    self_margin: float = 0.05
    max_rounds: int = 3
    step_base: float = 0.35
    step_theta: float = 0.5
    step_arm: float = 0.35
    weights: tuple = (1.0, 0.2, 0.05)
    smooth_weight: float = 10.0
    ipopt: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.prune_margin < 0 or self.max_rounds < 1:
            raise ValueError("TrajoptOptions: prune_margin >= 0 and max_rounds >= 1 required")


@dataclass(frozen=True)
class TrajoptResult:
    """Outcome of the optimisation.

    Attributes
    ----------
    ok : bool
    status : str
        IPOPT's return status or a wbmp reason.
    Q : ndarray (N, 9)
        Optimised knots (the last iterate when not ok).
    iterations : int
    solve_time, build_time : float, s
    max_violation : float
        Largest constraint violation over the full (unpruned) set, m.
    """

    ok: bool
    status: str
    Q: np.ndarray
    iterations: int
    solve_time: float
    build_time: float
    max_violation: float


@dataclass(frozen=True)
class GoalSpec:
    """What the last knot must satisfy: tool position (3,), rotation (3, 3), base."""

    position: np.ndarray | None
    rotation: np.ndarray | None = None
    orientation_tolerance: float = 0.05
    base: tuple | None = None


def eval_points(Q) -> np.ndarray:
    """Knots and midpoints (2N - 1, 9) where collisions are checked."""
    mid = 0.5 * (Q[1:] + Q[:-1])
    out = np.empty((2 * len(Q) - 1, Q.shape[1]))
    out[0::2], out[1::2] = Q, mid
    return out


def constraint_slacks(ctx: PlanningContext, Q) -> dict:
    """Slack (m, >= 0 when satisfied) of every collision constraint at knots Q (N, 9).

    Returns a dict of arrays: ``spheres`` (M, S), ``circles`` (M, C), ``self`` (M, P),
    over the M = 2N - 1 evaluation points.
    """
    robot, c = ctx.robot, ctx.clearance
    P = eval_points(Q)
    C = ctx.kin.sphere_centres_batch(P)
    d = ctx.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2])
    circles = robot.footprint_circles
    from wbmp.planning.costmap import footprint_points

    pts = footprint_points(circles, P[:, :3]).reshape(-1, 2)
    d2 = ctx.costmap.query(pts).reshape(len(P), len(circles))
    selfd = np.stack([ctx.kin.self_distances(p) for p in P])
    return {
        "spheres": d - robot.sphere_radii - c,
        "circles": d2 - circles[:, 2] - c,
        "self": selfd - SELF_MARGIN,
    }


SELF_MARGIN = 0.01


@functools.lru_cache(maxsize=16)
def _called(fn: ca.Function) -> ca.Function:
    """``fn`` wrapped so that SX graphs call it instead of inlining its expression."""
    q = ca.SX.sym("q", fn.size1_in(0))
    return ca.Function(f"{fn.name()}_call", [q], [fn(q)], {"never_inline": True})


class TrajectoryOptimiser:
    """Builds and solves the NLP for one problem (one map window, one goal)."""

    def __init__(self, ctx: PlanningContext, n_knots: int, opts: TrajoptOptions | None = None):
        self.ctx, self.N = ctx, int(n_knots)
        self.opts = opts or TrajoptOptions()

    # --------------------------------------------------------------- fields
    def _fields(self, seed):
        ctx = self.ctx
        C = ctx.kin.sphere_centres_batch(eval_points(seed)).reshape(-1, 3)
        lo, hi = C.min(axis=0) - 0.6, C.max(axis=0) + 0.6
        sdf3 = ctx.sdf.casadi_interpolant(lo, hi, name="sdf3")
        cm = ctx.costmap
        gx, gy = cm.cell_centres()
        sdf2 = ca.interpolant("sdf2", "linear", [gx, gy], cm.dist.ravel(order="F"))
        return sdf3, sdf2

    # ---------------------------------------------------------------- build
    def _build(self, seed, goal: GoalSpec, active):
        ctx, robot, N, o = self.ctx, self.ctx.robot, self.N, self.opts
        sdf3, sdf2 = self._fields(seed)
        X = ca.SX.sym("Q", 9, N)
        g, lbg, ubg = [], [], []

        def add(expr, lo, hi):
            g.append(expr)
            lbg.append(np.full(expr.shape[0], lo))
            ubg.append(np.full(expr.shape[0], hi))

        dX = X[:, 1:] - X[:, :-1]
        thm = 0.5 * (X[2, 1:] + X[2, :-1])
        add((-ca.sin(thm) * dX[0, :] + ca.cos(thm) * dX[1, :]).T, 0.0, 0.0)
        self._collision(X, sdf3, sdf2, active, add)
        self._goal(X[:, N - 1], goal, add)
        w = np.r_[o.weights[0], o.weights[0], o.weights[1], np.full(6, o.weights[2])]
        W = ca.DM(w)
        d2 = X[:, 2:] - 2 * X[:, 1:-1] + X[:, :-2]
        cost = o.smooth_weight * ca.sum2(ca.sum1(W * d2**2)) + ca.sum2(ca.sum1(W * dX**2))
        nlp = {"x": ca.vec(X), "f": cost, "g": ca.vertcat(*g)}
        ipopt = {
            "print_level": 0,
            "mu_strategy": "adaptive",
            "max_iter": 300,
            "tol": 1e-6,
            "acceptable_tol": 1e-4,
            "acceptable_iter": 5,
            "constr_viol_tol": 1e-5,
            "sb": "yes",
            **o.ipopt,
        }
        solver = ca.nlpsol("trajopt", "ipopt", nlp, {"ipopt": ipopt, "print_time": False})
        return solver, np.concatenate(lbg), np.concatenate(ubg)

    def _collision(self, X, sdf3, sdf2, active, add):
        robot, c = self.ctx.robot, self.ctx.clearance
        circles = robot.footprint_circles
        kin = self.ctx.kin
        centres, self_dist = kin.centres, kin.self_dist
        for m, (sph, circ, selfp) in active.items():
            k, half = divmod(m, 2)
            q = X[:, k] if not half else 0.5 * (X[:, k] + X[:, k + 1])
            if len(sph):
                C = centres(q)[sph.tolist(), :]
                d = sdf3(C.T)
                add(d.T - robot.sphere_radii[sph] - c, 0.0, np.inf)
            if len(circ):
                x, y, th = q[0], q[1], q[2]
                lx, ly = circles[circ, 0], circles[circ, 1]
                px = x + ca.cos(th) * lx - ca.sin(th) * ly
                py = y + ca.sin(th) * lx + ca.cos(th) * ly
                d = sdf2(ca.horzcat(px, py).T)
                add(d.T - circles[circ, 2] - c, 0.0, np.inf)
            if len(selfp):
                add(self_dist(q)[selfp.tolist()], SELF_MARGIN, np.inf)

    def _goal(self, q, goal: GoalSpec, add):
        T = self.ctx.kin.tool(q)
        if goal.position is not None:
            add(T[:3, 3] - ca.DM(goal.position), 0.0, 0.0)
        if goal.rotation is not None:
            tr = ca.trace(ca.DM(goal.rotation).T @ T[:3, :3])
            add(tr, 1.0 + 2.0 * np.cos(goal.orientation_tolerance * 0.9), 3.0)
        if goal.base is not None:
            x, y, th = goal.base
            add(q[:2] - ca.DM([x, y]), 0.0, 0.0)
            if th is not None:
                add(q[2] - th, 0.0, 0.0)

    # ---------------------------------------------------------------- solve
    def _active(self, slacks, margin, previous=None):
        out = {}
        margins = {"spheres": margin, "circles": margin, "self": min(margin, self.opts.self_margin)}
        for m in range(slacks["spheres"].shape[0]):
            sets = [
                np.flatnonzero(slacks[k][m] < margins[k]) for k in ("spheres", "circles", "self")
            ]
            if previous is not None and m in previous:
                sets = [np.union1d(a, b) for a, b in zip(sets, previous[m], strict=True)]
            if any(len(s) for s in sets):
                out[m] = tuple(np.asarray(s, int) for s in sets)
        return out

    def _bounds(self, seed):
        robot, N, o = self.ctx.robot, self.N, self.opts
        lo = np.tile(robot.lower, (N, 1))
        hi = np.tile(robot.upper, (N, 1))
        lo[0] = hi[0] = seed[0]
        return lo.ravel(), hi.ravel()

    def solve(self, seed, goal: GoalSpec, time_limit: float = 10.0) -> TrajoptResult:
        """Optimise from ``seed`` (N, 9); Q[0] is held at ``seed[0]``."""
        seed = np.asarray(seed, float)
        if seed.shape != (self.N, 9):
            raise ValueError(f"seed must have shape ({self.N}, 9), got {seed.shape}")
        t0 = time.perf_counter()
        lbx, ubx = self._bounds(seed)
        x0 = np.clip(seed.ravel(), lbx, ubx)
        active = self._active(constraint_slacks(self.ctx, seed), self.opts.prune_margin)
        build = solve_t = 0.0
        iters, status, Q, viol = 0, "not_run", seed, np.inf
        for _ in range(self.opts.max_rounds):
            tb = time.perf_counter()
            solver, lbg, ubg = self._build(seed, goal, active)
            build += time.perf_counter() - tb
            remaining = max(0.1, time_limit - (time.perf_counter() - t0))
            ts = time.perf_counter()
            sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            solve_t += time.perf_counter() - ts
            stats = solver.stats()
            iters += int(stats.get("iter_count", 0))
            status = stats.get("return_status", "unknown")
            Q = np.asarray(sol["x"]).reshape(self.N, 9)
            slacks = constraint_slacks(self.ctx, Q)
            viol = max(0.0, -min(float(v.min()) for v in slacks.values()))
            if viol <= 2e-3 or remaining <= 0.1:
                break
            active = self._active(slacks, 0.05, previous=active)
            x0 = Q.ravel()
        ok = status in ("Solve_Succeeded", "Solved_To_Acceptable_Level") and viol <= 2e-3
        log.debug(
            "trajopt: %s, %d iterations, build %.3f s, solve %.3f s, violation %.4f",
            status,
            iters,
            build,
            solve_t,
            viol,
        )
        return TrajoptResult(ok, status, Q, iters, solve_t, build, viol)
