"""Whole-body trajectory optimisation with CasADi and IPOPT, by sequential convex programming.

Decision variables are the 9-DoF knots Q (N, 9), Q[0] fixed at the start. The
constraints (Schulman et al. 2014, TrajOpt; Zucker et al. 2013, CHOMP, for the
distance-field formulation):

* the differential drive moves along its heading between knots, in the midpoint
  form of eq. 2.10, exact for circular arcs:
  ``-sin(θ_m) Δx + cos(θ_m) Δy = 0``, ``θ_m = (θ_k + θ_{k+1}) / 2``;
* joint limits and the map's extent (bounds), a trust region per round;
* every robot sphere at every knot and at every midpoint between knots keeps
  ``sdf(c) >= r + clearance`` (3-D field), every footprint circle the same in the
  base band's 2-D field — both linearised in workspace at the current iterate,
  with exact kinematics;
* self-collision: exact capsule–capsule distances and arm spheres against the
  base box, at the knots;
* the tool reaches the target (position equality; orientation within tolerance);
  the base ends at ``goal.base`` when given;
* optionally (a start velocity, a replan taking over at speed) the first two segments
  leave the start along that velocity (:mod:`wbmp.planning.optimise.start_tangent`).

The cost is smoothness (squared second differences) plus squared steps, plus a
proximal term after the first round. The NLP itself (:mod:`wbmp.planning.optimise.nlp`)
has a fixed structure and is built once; each round only packs new parameters
(:func:`pack_parameters`) and re-solves, until the iterate is feasible on the
true fields (:func:`constraint_slacks`) and reaches the goal.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from wbmp.planning.core.context import PlanningContext
from wbmp.planning.optimise import start_tangent as tangent
from wbmp.planning.optimise.linearise import (  # noqa: F401 (re-exported)
    SELF_MARGIN,
    FieldData,
    constraint_slacks,
    eval_points,
    pack_parameters,
)
from wbmp.planning.optimise.nlp import IPOPT_OPTIONS, compiled_nlp
from wbmp.planning.optimise.stage_nlp import stage_nlp
from wbmp.transforms import rotation_angle

log = logging.getLogger("wbmp")

#: IPOPT's iterations per round when the options set none
DEFAULT_MAX_ITER = dict(IPOPT_OPTIONS)["max_iter"]


@dataclass(frozen=True)
class TrajoptOptions:
    """Options of the SCP loop (cost weights: :class:`~wbmp.planning.optimise.nlp.NlpWeights`).

    Attributes
    ----------
    max_rounds : int
        Re-linearise-and-solve rounds at most.
    trust_base, trust_theta, trust_arm : float
        Trust region per round around the linearisation point (m, rad, rad).
    linearisation_margin : float
        Tightening (m) of the linearised distance constraints in the first round;
        later rounds add the last round's violation (at most 5 cm). Acceptance
        always uses the true fields and the requested clearance.
    proximal_weight : float
        Weight of ``|Q - Q_prev|²`` from the second round on.
    warm_start : bool
        Start IPOPT's rounds after the first from the previous round's primal and dual
        values (:attr:`~wbmp.planning.optimise.nlp.CompiledNlp.solver_warm`).
    compiled : bool
        Evaluate the NLP with the compiled, cached pieces
        (:mod:`wbmp.planning.optimise.pieces`); False: CasADi's virtual machine.
    stall_ratio : float or None
        Give up after a round (from the second on) whose violation is above
        :data:`STALL_VIOLATION` m and above ``stall_ratio`` times the best of the earlier
        rounds: the linearisations are not converging and further rounds rarely recover
        (replans use 0.9, :mod:`wbmp.run.replan`). None: run all ``max_rounds``.
    max_iter : int or None
        IPOPT iterations per round at most; None: ``IPOPT_OPTIONS``' 200.
    request_iterations : int or None
        IPOPT iterations of all the optimisations of one planning request together
        (a :class:`~wbmp.planning.core.budget.CountBudget` the pipeline passes to
        :meth:`TrajectoryOptimiser.solve`; no round starts once it is spent); None:
        the pipeline's default (``PLAN_ITERATIONS``, a replan's ``REPLAN_ITERATIONS``).
    backend : str
        The solver of each round: ``"ipopt"`` (IPOPT + MUMPS on the NLP of
        :mod:`~wbmp.planning.optimise.nlp`) or ``"fatrop"`` (FATROP on the same problem
        in stage form, :mod:`~wbmp.planning.optimise.stage_nlp`; primal warm start only).
    """

    max_rounds: int = 6
    trust_base: float = 0.6
    trust_theta: float = 0.8
    trust_arm: float = 1.2
    linearisation_margin: float = 0.0
    proximal_weight: float = 1.0
    warm_start: bool = True
    compiled: bool = True
    stall_ratio: float | None = None
    max_iter: int | None = None
    request_iterations: int | None = None
    backend: str = "ipopt"

    def __post_init__(self):
        if self.backend not in BACKENDS:
            raise ValueError(
                f"TrajoptOptions.backend must be one of {BACKENDS}, got {self.backend!r}"
            )
        if self.stall_ratio is not None and not 0.0 < self.stall_ratio <= 1.0:
            r = self.stall_ratio
            raise ValueError(f"TrajoptOptions.stall_ratio must be in (0, 1], got {r}")
        if self.max_iter is not None and self.max_iter < 1:
            raise ValueError(f"TrajoptOptions.max_iter must be >= 1, got {self.max_iter}")
        if self.request_iterations is not None and self.request_iterations < 1:
            r = self.request_iterations
            raise ValueError(f"TrajoptOptions.request_iterations must be >= 1, got {r}")
        if self.max_rounds < 1:
            raise ValueError(f"TrajoptOptions.max_rounds must be >= 1, got {self.max_rounds}")
        for name in ("trust_base", "trust_theta", "trust_arm"):
            if getattr(self, name) <= 0:
                raise ValueError(f"TrajoptOptions.{name} must be > 0")
        if self.linearisation_margin < 0 or self.proximal_weight < 0:
            raise ValueError("TrajoptOptions margins and weights must be >= 0")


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


_IPOPT_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
#: the solvers a round can use (:attr:`TrajoptOptions.backend`)
BACKENDS = ("ipopt", "fatrop")
#: knots of the final approach that :meth:`TrajectoryOptimiser.solve`'s ``end_clearance`` relaxes
END_KNOTS = 3
#: violation (m) below which a round never counts as stalled (:attr:`TrajoptOptions.stall_ratio`)
STALL_VIOLATION = 0.02


class TrajectoryOptimiser:
    """Sequential convex programming on the distance fields, each step an IPOPT solve of the
    cached fixed-structure NLP (:mod:`wbmp.planning.optimise.nlp`).

    ``start_velocity`` (9,) or None: the velocity (SI) of the start state; when it is
    not at rest (:func:`wbmp.planning.optimise.start_tangent.direction`), the first two
    segments leave the start along it (:mod:`wbmp.planning.optimise.start_tangent`, the
    ``"ipopt"`` backend only); ``limits`` (:class:`~wbmp.robot.limits.RobotLimits`, None:
    the robot's) sets how long those segments are at least
    (:func:`~wbmp.planning.optimise.start_tangent.min_step`). None or zero: exactly the
    problem without it.
    """

    def __init__(
        self,
        ctx: PlanningContext,
        n_knots: int,
        opts: TrajoptOptions | None = None,
        start_velocity=None,
        limits=None,
    ):
        self.ctx, self.N = ctx, int(n_knots)
        self.opts = opts or TrajoptOptions()
        qd0 = None if start_velocity is None else np.asarray(start_velocity, float).ravel()
        if qd0 is not None and qd0.shape != (9,):
            raise ValueError(f"start_velocity must have shape (9,), got {qd0.shape}")
        #: the start velocity held by the start-tangent rows (None: not held)
        self.start_velocity = qd0 if qd0 is not None and np.abs(qd0).max() > 0.0 else None
        self.limits = limits if limits is not None else ctx.robot.limits
        held = self.start_velocity is not None
        if held and self.opts.backend != "ipopt":
            raise ValueError("a start velocity needs TrajoptOptions.backend 'ipopt'")
        self.nlp = compiled_nlp(ctx.robot, self.N, compiled=self.opts.compiled, start_tangent=held)
        self.stage = None
        if self.opts.backend == "fatrop":
            self.stage = stage_nlp(self.nlp, self.opts.max_iter)

    def _bounds(self, Q_lin, start):
        """Variable bounds: joint limits, the map's extent for the base, the start held, and
        a trust region around the linearisation point ``Q_lin`` (N, 9)."""
        robot, N, o = self.ctx.robot, self.N, self.opts
        cm = self.ctx.costmap
        lo = np.tile(robot.lower, (N, 1))
        hi = np.tile(robot.upper, (N, 1))
        lo[:, :2] = np.maximum(lo[:, :2], cm.origin)
        hi[:, :2] = np.minimum(hi[:, :2], cm.origin + np.array(cm.shape) * cm.resolution)
        box = np.r_[o.trust_base, o.trust_base, o.trust_theta, np.full(6, o.trust_arm)]
        lo, hi = np.maximum(lo, Q_lin - box), np.minimum(hi, Q_lin + box)
        lo[0] = hi[0] = start
        return lo.ravel(), np.maximum(hi, lo).ravel()

    def solve(
        self, seed, goal: GoalSpec, time_limit=None, progress=None, end_clearance=None, budget=None
    ) -> TrajoptResult:
        """Optimise from ``seed`` (N, 9); Q[0] is held at ``seed[0]``.

        The rounds are counted (``max_rounds``, ``max_iter`` IPOPT iterations each, the
        stall test): the same seed gives the same result on any machine.
        ``time_limit`` (s) or None: a safety net a caller may ask for, checked after
        each round (the planner's pipeline never passes one: the problem's time limit
        is checked between goal tries, :func:`wbmp.planning.attempts.try_candidates`).

        ``progress(stage, fraction, info)`` is told after each SCP round.
        ``end_clearance`` (m, below the context's clearance) or None: the clearance the
        last :data:`END_KNOTS` knots (the final approach) must keep instead.
        ``budget``: the request's :class:`~wbmp.planning.core.budget.CountBudget` of
        IPOPT iterations (each round's are booked there; no round starts once it is
        spent: status ``iteration_budget_spent``), or None.
        """
        seed = np.asarray(seed, float)
        if seed.shape != (self.N, 9):
            raise ValueError(f"seed must have shape ({self.N}, 9), got {seed.shape}")
        t0 = time.perf_counter()
        Q = seed.copy()
        if goal.base is not None and goal.base[2] is not None:
            # the same heading, unwrapped next to where the seed ends (no extra turn of 2π)
            th = seed[-1, 2] + np.angle(np.exp(1j * (goal.base[2] - seed[-1, 2])))
            goal = dataclasses.replace(goal, base=(goal.base[0], goal.base[1], float(th)))
        if self.stage is not None:
            self.stage.reset()
        start, end = self._start_relaxation(seed), self._end_allowance(end_clearance)
        relax = start.copy()
        for m in np.flatnonzero(end):
            r = self.nlp.rows(m)
            relax[r.start : r.start + len(self.nlp.sphere_slots)] += end[m]
        qd0 = self.start_velocity
        held = qd0 is not None and tangent.direction(seed[0], qd0) is not None
        tan_p = tangent.parameters(seed[0], qd0) if self.nlp.start_tangent else None
        step = tangent.min_step(seed[0], qd0, self.limits) if held else None
        lbg, ubg = self.nlp.bounds(goal, relax, tangent_step=step)
        iters, status, viol, solve_t = 0, "not_run", np.inf, 0.0
        mu, margin = 0.0, self.opts.linearisation_margin
        sol, fields, best = None, FieldData.at(self.ctx, Q), np.inf
        for rnd in range(self.opts.max_rounds):
            if budget is not None and budget.exhausted:
                log.debug("trajopt: the request's %d IPOPT iterations are spent", budget.total)
                status = "iteration_budget_spent"
                break
            params = pack_parameters(
                self.ctx, self.nlp, Q, goal, mu, margin, fields=fields, tangent=tan_p
            )
            lbx, ubx = self._bounds(Q, seed[0])
            ts = time.perf_counter()
            args = dict(x0=Q.ravel(), p=params, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            if self.stage is not None:
                out = self.stage.solve(**args, warm=sol is not None and self.opts.warm_start)
                sol = out
                stats = {"iter_count": out["iterations"]}
                status = "Solve_Succeeded" if out["success"] else f"fatrop_{out['status']}"
            else:
                warm = sol is not None and self.opts.warm_start
                solver = self.nlp.solver_with(warm, round_iterations(self.opts.max_iter, budget))
                if warm:
                    args.update(lam_x0=sol["lam_x"], lam_g0=sol["lam_g"])
                out = sol = solver(**args)
                stats = solver.stats()
                status = stats.get("return_status", "unknown")
            solve_t += time.perf_counter() - ts
            iters += int(stats.get("iter_count", 0))
            if budget is not None:
                budget.spend(int(stats.get("iter_count", 0)))
            Q_new = np.asarray(out["x"]).reshape(self.N, 9)
            fields = FieldData.at(self.ctx, Q_new)
            viol = _violation(fields.slacks(self.ctx), start, self.nlp, end)
            step = float(np.abs(Q_new - Q).max())
            Q = Q_new
            if progress is not None:
                progress(
                    "optimise",
                    (rnd + 1) / self.opts.max_rounds,
                    f"round {rnd + 1}: {iters} IPOPT iterations, violation {viol:.3f} m",
                )
            log.debug(
                "trajopt round %d: %s, %d it, violation %.4f, step %.3f",
                rnd,
                status,
                stats.get("iter_count", 0),
                viol,
                step,
            )
            # accepted on its own merits: collision-free on the true fields, goal reached,
            # no sideways slip (IPOPT may call a nearly-feasible linearisation infeasible)
            if viol <= 2e-3 and self._goal_and_drive_ok(Q, goal):
                status = "accepted" if status not in _IPOPT_OK else status
                break
            late = time_limit is not None and time.perf_counter() - t0 > time_limit
            if late or self._stalled(rnd, viol, best):
                break
            best = min(best, viol)
            mu = self.opts.proximal_weight
            margin = self.opts.linearisation_margin + min(viol, 0.05)
        ok = viol <= 2e-3 and self._goal_and_drive_ok(Q, goal)
        return TrajoptResult(ok, status, Q, iters, solve_t, self.nlp.build_time, viol)

    def _goal_and_drive_ok(self, Q, goal: GoalSpec) -> bool:
        """Tool at the target (1e-4 m; orientation within tolerance), base goal met, the
        midpoint non-holonomic residual below 1e-4 m per segment, joint limits held, the
        start tangent held (:data:`~wbmp.planning.optimise.start_tangent.TOL`)."""
        robot = self.ctx.robot
        if self.start_velocity is not None:
            if tangent.residual(Q, self.start_velocity) > tangent.TOL:
                return False
        T = self.ctx.kin.tool_pose(Q[-1])
        if goal.position is not None and np.linalg.norm(T[:3, 3] - goal.position) > 1e-4:
            return False
        if goal.rotation is not None:
            if rotation_angle(goal.rotation, T[:3, :3]) > goal.orientation_tolerance:
                return False
        if goal.base is not None:
            for i, v in enumerate(goal.base):
                if v is not None and abs(Q[-1, i] - v) > 1e-4:
                    return False
        d = np.diff(Q, axis=0)
        thm = 0.5 * (Q[1:, 2] + Q[:-1, 2])
        lateral = -np.sin(thm) * d[:, 0] + np.cos(thm) * d[:, 1]
        inside = np.all(Q[:, 3:] >= robot.lower[3:] - 1e-6) and np.all(
            Q[:, 3:] <= robot.upper[3:] + 1e-6
        )
        return bool(np.abs(lateral).max() <= 1e-4 and inside)

    def _stalled(self, rnd: int, viol: float, best: float) -> bool:
        """True when round ``rnd`` (violation ``viol``) gives up (``stall_ratio``)."""
        r = self.opts.stall_ratio
        stalled = r is not None and rnd >= 1 and viol > STALL_VIOLATION and viol > r * best
        if stalled:
            log.debug("trajopt: stalled at %.3f m (best %.3f m); giving up", viol, best)
        return stalled

    def _end_allowance(self, end_clearance) -> np.ndarray:
        """Clearance (m) given up by the arm spheres at each evaluation point (M,): the
        points of the last :data:`END_KNOTS` knots keep ``end_clearance`` instead of the
        context's clearance (the footprint and self-collision keep theirs)."""
        end = np.zeros(self.nlp.M)
        if end_clearance is not None:
            drop = max(0.0, self.ctx.sphere_clearance - float(end_clearance))
            end[max(1, self.nlp.M - 2 * END_KNOTS + 1) :] = drop
        return end

    def _start_relaxation(self, seed) -> np.ndarray:
        """Per-slot lower-bound relaxation near the (fixed) start, when it starts too close."""
        slacks = constraint_slacks(self.ctx, seed[:2].repeat(1, axis=0))
        worst = max(0.0, -min(float(v[0].min()) for v in slacks.values()))
        relax = np.zeros(self.nlp.n_slots)
        for m in range(min(self.nlp.M, 8)):
            relax[self.nlp.rows(m)] = worst * max(0.0, 1.0 - m / 8.0) + (1.0 if m == 0 else 0)
        return relax


#: a round's IPOPT iterations are capped at what the request has left, rounded down to a
#: multiple of this (at least this): few solver instances, a request over by less than it
ROUND_ITER_STEP = 25


def round_iterations(max_iter, budget) -> int | None:
    """IPOPT's ``max_iter`` for a round: ``max_iter`` (None: IPOPT_OPTIONS' 200), at most the
    ``budget``'s iterations left (CountBudget or None) rounded down to a multiple of
    :data:`ROUND_ITER_STEP`; None when that is the default (the base solver)."""
    left = None if budget is None else budget.left
    if left is None:
        return max_iter
    full = DEFAULT_MAX_ITER if max_iter is None else int(max_iter)
    cap = max(ROUND_ITER_STEP, (left // ROUND_ITER_STEP) * ROUND_ITER_STEP)
    return max_iter if cap >= full else cap


def _violation(slacks, relax, nlp, end=None) -> float:
    """Largest violation (m) over all collision constraints, the start relaxation ``relax``
    (the first row's of each point, all rows) and ``end`` (M,) (the spheres') allowed."""
    first = [nlp.rows(m).start for m in range(nlp.M)]
    allow = relax[first] if len(relax) else np.zeros(nlp.M)
    worst = 0.0
    for name, v in slacks.items():
        a = allow[: len(v)] + (end[: len(v)] if end is not None and name == "spheres" else 0.0)
        worst = max(worst, float(np.max(-(v.min(axis=1)) - a)))
    return max(0.0, worst)
