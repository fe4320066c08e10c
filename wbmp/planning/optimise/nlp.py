"""The trajectory NLP with a fixed structure: built once per robot and knot count.

The map never enters the compiled problem. Every evaluation point (knots and
midpoints) owns a fixed number of constraint *slots*; a slot's geometry and its
linearised distance field are parameters, filled from numpy before each solve:

* sphere slot:  ``g · c(q) + k >= 0`` with ``c(q) = R_f(q) l + p_f(q)``, the frame
  ``f`` chosen by a one-hot parameter, ``l`` the sphere centre in that frame,
  ``g`` the SDF gradient and ``k = d0 - g·c0 - r - clearance`` at the
  linearisation point (sequential convex programming on the distance field, as in
  TrajOpt, Schulman et al. 2014, but with exact kinematics);
* footprint slot: the same in the 2-D base-band field for a footprint circle;
* self slot: the exact clearance of a capsule pair ``>= margin``, one row per pair or a
  pool of rows each picking a pair by a one-hot parameter (the closest pairs);
* box slot: an arm sphere against the base box, in ``base_link``.

An unused slot has all-zero selectors and ``k = 1`` (always satisfied). A new map
or goal only changes numbers. The expressions of one knot, one midpoint and the goal
are compiled once per robot model and kept in the user cache
(:mod:`wbmp.planning.optimise.pieces`); this module maps them over the points and
assembles the Jacobian and the Hessian of the Lagrangian that IPOPT needs from theirs.
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.optimise import start_tangent as tangent
from wbmp.planning.optimise.pieces import GOAL_PARAMS, PointLayout, load_pieces

log = logging.getLogger("wbmp")


@dataclass(frozen=True)
class SlotLayout:
    """Constraint slots per evaluation point.

    ``spheres`` maps a frame to its number of sphere slots (frames rigidly fixed to
    ``base_link`` are merged into it); ``circles`` footprint slots; one box slot per arm
    frame. ``self_pool``: self-collision rows per knot, each the pair with the next
    smallest clearance at the linearisation point (None: one row per capsule pair).

    Every row enters IPOPT's KKT system whether or not its sphere is near anything, and
    the SCP loop accepts an iterate only on the full constraint set, so a small layout
    costs at most another round. The default (one sphere slot per frame, three
    footprint circles, three self-collision rows: 1 037 rows at 40 knots instead of
    2 030 with two slots on four frames, six circles and all 14 pairs) solves the same
    benchmark problems with the same motions at about half the optimiser's time
    (``wbmp bench problems/bench``; README, "Trajectory optimisation").
    """

    spheres: tuple = (
        ("base_link", 1),
        ("ulm_link1", 1),
        ("ulm_link2", 1),
        ("ulm_link3", 1),
        ("ulm_link4", 1),
        ("ulm_link6", 1),
    )
    circles: int = 3
    self_pool: int | None = 3

    def __post_init__(self):
        if self.circles < 0 or any(n < 0 for _, n in self.spheres):
            raise ValueError("SlotLayout counts must be >= 0")
        if self.self_pool is not None and self.self_pool < 1:
            raise ValueError(f"SlotLayout.self_pool must be None or >= 1, got {self.self_pool}")


@dataclass(frozen=True)
class NlpWeights:
    """Cost weights: coordinate weights (base xy, heading, arm) and the smoothness factor."""

    coords: tuple = (1.0, 0.2, 0.05)
    smooth: float = 10.0


def merged_frames(robot) -> tuple[list, np.ndarray]:
    """Each sphere's frame, with frames rigid on ``base_link`` merged into it, and its centre
    (S, 3) expressed in that merged frame."""
    # lazy: pinocchio is heavy; loaded on first use
    import pinocchio as pin

    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, np.zeros(model.nq))
    base = model.getFrameId("base_link")
    base_joint = model.frames[base].parentJoint
    frames, local = [], []
    for f, c in zip(robot.sphere_frames, robot.sphere_local, strict=True):
        fid = model.getFrameId(f)
        if model.frames[fid].parentJoint == base_joint:
            M = data.oMf[base].inverse() * data.oMf[fid]
            frames.append("base_link")
            local.append(M.rotation @ c + M.translation)
        else:
            frames.append(f)
            local.append(np.asarray(c, float))
    return frames, np.array(local)


class CompiledNlp:
    """IPOPT solver of the trajectory NLP for ``n_knots`` knots (see the module docstring).

    Constraint rows: every knot's rows (sphere slots per frame of ``layout.spheres``,
    ``layout.circles`` footprint slots, the capsule clearances of :attr:`self_slots`
    (one row per pair, or ``layout.self_pool`` selected ones), one box slot per entry
    of :attr:`box_slots`), then every
    midpoint's (spheres and circles), then the N - 1 non-holonomic rows, with
    ``start_tangent`` the :data:`~wbmp.planning.optimise.start_tangent.ROWS` start-tangent
    rows (:mod:`~wbmp.planning.optimise.start_tangent`, their parameters last), and the 7
    goal rows. :meth:`rows` gives an evaluation point's rows. The per-point pieces are
    compiled and cached (:mod:`wbmp.planning.optimise.pieces`) unless ``compiled`` is
    False; the derivatives IPOPT needs are assembled from theirs.
    """

    def __init__(
        self,
        robot,
        n_knots: int,
        layout: SlotLayout,
        weights: NlpWeights,
        self_margin: float = 0.01,
        compiled: bool = True,
        start_tangent: bool = False,
    ):
        t0 = time.perf_counter()
        self.robot, self.N, self.layout = robot, int(n_knots), layout
        self.start_tangent = bool(start_tangent)
        #: start-tangent rows (0: the problem without them)
        self.n_tangent = tangent.ROWS if self.start_tangent else 0
        self.M = 2 * self.N - 1
        self.self_margin = float(self_margin)
        self.sphere_frame, self.sphere_local = merged_frames(robot)
        kin = planner_kinematics(robot)
        sf = self.sphere_frame
        #: capsule pairs: one exact clearance expression each (no parameters)
        self.self_slots = list(kin.pairs)
        self.box_slots = sorted({sf[i] for i in kin.box_spheres})
        self.sphere_slots = [f for f, n in layout.spheres for _ in range(n)]
        self.point = PointLayout(
            tuple(self.sphere_slots),
            layout.circles,
            len(self.self_slots),
            tuple(self.box_slots),
            layout.self_pool,
        )
        pieces, self.is_compiled = load_pieces(robot, self.point, self.self_slots, compiled)
        self._build(weights, pieces)
        self.build_time = time.perf_counter() - t0
        log.debug(
            "trajopt NLP set up in %.2f s (%d knots, %d constraints, %s)",
            self.build_time,
            self.N,
            self.ng,
            "compiled" if self.is_compiled else "virtual machine",
        )

    def rows(self, m: int) -> slice:
        """Constraint rows of evaluation point ``m`` (even: knot m/2, odd: a midpoint)."""
        k, half = divmod(m, 2)
        nk, nm = self.point.n_rows("knot"), self.point.n_rows("mid")
        o = k * nk if not half else self.N * nk + k * nm
        return slice(o, o + (nm if half else nk))

    # ----------------------------------------------------------------- build
    def _build(self, weights: NlpWeights, pieces: dict):
        N, pt = self.N, self.point
        npk, npm = pt.n_params("knot"), pt.n_params("mid")
        nk, nm = pt.n_rows("knot"), pt.n_rows("mid")
        nt = self.n_tangent
        npt = tangent.PARAMS if nt else 0
        self.np = npk * N + npm * (N - 1) + GOAL_PARAMS + 9 * N + 1 + npt
        x, p = ca.MX.sym("x", 9 * N), ca.MX.sym("p", self.np)
        lam_f = ca.MX.sym("lam_f")
        lam_g = ca.MX.sym("lam_g", nk * N + nm * (N - 1) + N - 1 + nt + 7)
        X = ca.reshape(x, 9, N)
        Pk = ca.reshape(p[: npk * N], npk, N)
        Pm = ca.reshape(p[npk * N : npk * N + npm * (N - 1)], npm, N - 1)
        o = npk * N + npm * (N - 1)
        Pg, pr = p[o : o + GOAL_PARAMS], p[o + GOAL_PARAMS :]
        Xm = 0.5 * (X[:, :-1] + X[:, 1:])
        (fk, hk), (fm, hm), (fg, hg) = (pieces[k] for k in ("knot", "mid", "goal"))
        gk, Jk = fk.map(N)(X, Pk)
        gm, Jm = fm.map(N - 1)(Xm, Pm)
        gg, Jg = fg(X[:, -1], Pg)
        rest, rest_h = _rest_functions(N, weights, bool(nt))
        f, gnh, grad_f, Jnh = rest(x, pr)
        Hr = rest_h(x, pr, lam_f, lam_g[nk * N + nm * (N - 1) : -7])
        Z9 = ca.MX(9, 9)
        g = ca.vertcat(ca.vec(gk), ca.vec(gm), gnh, gg)
        Jk, Dm = _blocks(Jk, 9), _blocks(Jm, 9)
        Zm = ca.MX(Dm.shape[0], 9)
        J = ca.vertcat(
            Jk,
            0.5 * (ca.horzcat(Dm, Zm) + ca.horzcat(Zm, Dm)),
            Jnh,
            ca.horzcat(ca.MX(7, 9 * (N - 1)), Jg),
        )
        Lk = ca.reshape(lam_g[: nk * N], nk, N)
        Lm = ca.reshape(lam_g[nk * N : nk * N + nm * (N - 1)], nm, N - 1)
        Hk = _blocks(hk.map(N)(X, Pk, Lk), 9)
        Dh = _blocks(hm.map(N - 1)(Xm, Pm, Lm), 9)
        Zh = ca.MX(9 * (N - 1), 9)
        C = ca.vertcat(ca.horzcat(Zh, Dh), ca.MX(9, 9 * N))
        Hm = 0.25 * (ca.diagcat(Dh, Z9) + ca.diagcat(Z9, Dh) + C + C.T)
        Hg = ca.diagcat(ca.MX(9 * (N - 1), 9 * (N - 1)), hg(X[:, -1], Pg, lam_g[-7:]))
        H = ca.triu(Hk + Hm + Hg + Hr)
        opts = {
            "ipopt": dict(IPOPT_OPTIONS),
            "print_time": False,
            "calc_lam_p": False,
            "no_nlp_grad": True,
            "grad_f": ca.Function("nlp_grad_f", [x, p], [f, grad_f]),
            "jac_g": ca.Function("nlp_jac_g", [x, p], [g, J]),
            "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [H]),
        }
        self._nlp, self._opts = ca.Function("nlp", [x, p], [f, g], ["x", "p"], ["f", "g"]), opts
        self.solver = ca.nlpsol("wbmp_trajopt", "ipopt", self._nlp, opts)
        self._warm = None
        self._variants = {}
        self.n_slots = nk * N + nm * (N - 1)
        self.ng = int(g.shape[0])
        self.nonholo = (self.n_slots, self.n_slots + N - 1)
        #: rows of the start tangent (empty without it)
        self.tangent_rows = (self.nonholo[1], self.nonholo[1] + nt)

    @property
    def solver_warm(self) -> ca.Function:
        """The same NLP, IPOPT started from given primal and dual values (``lam_x0``,
        ``lam_g0``) with a small barrier parameter: the SCP rounds after the first."""
        if self._warm is None:
            opts = dict(self._opts)
            opts["ipopt"] = {**dict(IPOPT_OPTIONS), **dict(IPOPT_WARM_OPTIONS)}
            self._warm = ca.nlpsol("wbmp_trajopt_warm", "ipopt", self._nlp, opts)
        return self._warm

    def solver_with(self, warm: bool, max_iter: int | None) -> ca.Function:
        """:attr:`solver` (``warm`` False) or :attr:`solver_warm`, with IPOPT's
        ``max_iter`` replaced when not None (a replan's shorter budget); built once each."""
        if max_iter is None:
            return self.solver_warm if warm else self.solver
        key = (bool(warm), int(max_iter))
        if key not in self._variants:
            ipopt = dict(IPOPT_OPTIONS) | (dict(IPOPT_WARM_OPTIONS) if warm else {})
            opts = dict(self._opts, ipopt={**ipopt, "max_iter": int(max_iter)})
            name = f"wbmp_trajopt_{'warm_' if warm else ''}{int(max_iter)}"
            self._variants[key] = ca.nlpsol(name, "ipopt", self._nlp, opts)
        return self._variants[key]

    # ----------------------------------------------------------------- solve
    def bounds(self, goal, relax=None, tangent_step=None):
        """Constraint bounds (lbg, ubg) for a goal (position/rotation/base may be None);
        ``tangent_step``: the start-tangent rows held, each segment at least this long
        along the start direction (None: free, when the NLP has them)."""
        lbg = np.zeros(self.ng)
        ubg = np.full(self.ng, np.inf)
        ns = self.point.n_map
        for m in range(0, self.M, 2):
            o = self.rows(m).start + ns
            lbg[o : o + self.point.n_self] = self.self_margin
        if relax is not None:
            lbg[: self.n_slots] -= relax
        a, b = self.nonholo
        ubg[a:b] = 0.0
        a, o = self.tangent_rows
        if self.n_tangent:
            lbg[a:o], ubg[a:o] = tangent.bounds(
                tangent_step is not None, tangent.MIN_STEP if tangent_step is None else tangent_step
            )
        if goal.position is None:
            lbg[o : o + 3], ubg[o : o + 3] = -np.inf, np.inf
        else:
            ubg[o : o + 3] = 0.0
        o += 3
        if goal.rotation is None:
            lbg[o] = -np.inf
        ubg[o] = np.inf
        o += 1
        base = goal.base
        for i in range(3):
            if base is None or base[i] is None:
                lbg[o + i], ubg[o + i] = -np.inf, np.inf
            else:
                ubg[o + i] = 0.0
        return lbg, ubg


def _blocks(M, width: int):
    """Block-diagonal matrix of the ``width``-column blocks of ``M`` (a ``map`` output)."""
    return ca.diagcat(*ca.horzsplit(M, width))


def _rest_functions(N: int, weights: NlpWeights, start_tangent: bool = False) -> tuple:
    """SX functions of the rows and cost over all knots (no kinematics): ``(x (9N), pr) ->
    (f, g_nh, ∇f, ∂g_nh/∂x)`` with ``pr = (Q_prev (9N), mu)``, the cost (smoothness, steps,
    proximal term) and the midpoint non-holonomic rows, and ``(x, pr, lam_f, lam_nh) -> H``,
    the Hessian of ``lam_f f + lam_nhᵀ g_nh``. ``start_tangent``: ``g_nh`` also holds the
    start-tangent rows and ``pr`` ends with their parameters
    (:mod:`~wbmp.planning.optimise.start_tangent`)."""
    npt = tangent.PARAMS if start_tangent else 0
    x, pr = ca.SX.sym("x", 9 * N), ca.SX.sym("pr", 9 * N + 1 + npt)
    lam_f = ca.SX.sym("lam_f")
    lam = ca.SX.sym("lam_nh", N - 1 + (tangent.ROWS if start_tangent else 0))
    X = ca.reshape(x, 9, N)
    Xprev, mu = pr[: 9 * N], pr[9 * N]
    dX = X[:, 1:] - X[:, :-1]
    thm = 0.5 * (X[2, 1:] + X[2, :-1])
    g = (-ca.sin(thm) * dX[0, :] + ca.cos(thm) * dX[1, :]).T
    if start_tangent:
        g = ca.vertcat(g, tangent.rows(X, pr[9 * N + 1 :]))
    c = weights.coords
    W = ca.DM([c[0], c[0], c[1], *([c[2]] * 6)])
    d2 = X[:, 2:] - 2 * X[:, 1:-1] + X[:, :-2]
    f = weights.smooth * ca.sum2(ca.sum1(W * d2**2)) + ca.sum2(ca.sum1(W * dX**2))
    f += mu * ca.sumsqr(x - Xprev)
    H = ca.hessian(lam_f * f + ca.dot(lam, g), x)[0]
    return (
        ca.Function("nlp_rest", [x, pr], [f, g, ca.gradient(f, x), ca.jacobian(g, x)]),
        ca.Function("nlp_rest_h", [x, pr, lam_f, lam], [H]),
    )


#: IPOPT options of every solve (warm starts add theirs). MUMPS without its own scaling:
#: a third less time per iteration here, same iterations (``wbmp bench`` on problems/bench).
#: No residual check of each step's linear solve (``fast_step_computation``) and MUMPS'
#: QAMD ordering (``mumps_pivot_order 6``): 0.87 of the CPU time on the 38 optimiser calls
#: of problems/bench, replayed 4 times, the same iterations, knots equal to 1e-9 m/rad
#: (docs/optimiser.md)
IPOPT_OPTIONS = (
    ("print_level", 0),
    ("mu_strategy", "adaptive"),
    ("max_iter", 200),
    ("tol", 1e-4),
    ("acceptable_tol", 1e-4),
    ("acceptable_iter", 5),
    ("constr_viol_tol", 1e-6),
    ("sb", "yes"),
    ("mumps_permuting_scaling", 0),
    ("mumps_scaling", 0),
    ("mumps_pivot_order", 6),
    ("fast_step_computation", "yes"),
)

#: IPOPT options added for a warm start (primal and dual values of the previous round)
IPOPT_WARM_OPTIONS = (
    ("warm_start_init_point", "yes"),
    ("mu_init", 1e-4),
    ("warm_start_bound_push", 1e-6),
    ("warm_start_bound_frac", 1e-6),
    ("warm_start_slack_bound_push", 1e-6),
    ("warm_start_slack_bound_frac", 1e-6),
    ("warm_start_mult_bound_push", 1e-6),
)


def compiled_nlp(
    robot,
    n_knots: int,
    layout: SlotLayout = SlotLayout(),
    weights: NlpWeights = NlpWeights(),
    compiled: bool = True,
    start_tangent: bool = False,
) -> CompiledNlp:
    """The cached :class:`CompiledNlp` for a robot and knot count (``compiled``: per-point
    pieces from the compiled cache; False: CasADi's virtual machine; ``start_tangent``:
    with the start-tangent rows, a separate NLP).

    One cache entry per distinct problem, however the arguments are passed (an
    ``lru_cache`` on this signature would keep ``f(r, 40)`` and
    ``f(r, 40, start_tangent=False)`` apart, and rebuild an evicted one inside a timed plan).
    """
    return _cached_nlp(robot, int(n_knots), layout, weights, bool(compiled), bool(start_tangent))


#: NLPs kept per process: every knot count of :data:`wbmp.planning.seed.knots.KNOT_COUNTS`
#: with and without the start-tangent rows, and room to spare
NLP_CACHE_SIZE = 16


def clear_nlp_cache() -> None:
    """Forget every kept NLP (e.g. after the compiled pieces' cache changed)."""
    _cached_nlp.cache_clear()


@functools.lru_cache(maxsize=NLP_CACHE_SIZE)
def _cached_nlp(robot, n_knots, layout, weights, compiled, start_tangent) -> CompiledNlp:
    return CompiledNlp(
        robot, n_knots, layout, weights, compiled=compiled, start_tangent=start_tangent
    )
