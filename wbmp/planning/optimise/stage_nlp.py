"""The trajectory NLP in optimal-control (stage) form, solved by FATROP.

FATROP (Vanroye et al. 2023, "FATROP: A Fast Constrained Optimal Control Problem
Solver for Robot Trajectory Optimization and Control") factorises the KKT system of
an interior-point iteration by a Riccati recursion over the stages, in time linear in
the horizon, where IPOPT hands MUMPS a general sparse matrix. It needs the problem
written stage by stage. The knots of :mod:`wbmp.planning.optimise.nlp` become

* states ``x_k = [q_k, v_k]`` (18,), ``v_k = q_k − q_{k−1}`` (the previous step, 0 at
  the start), controls ``u_k = q_{k+1} − q_k`` (9,), and the linear dynamics
  ``x_{k+1} = [q_k + u_k, u_k]``;
* the smoothness cost ``Σ ‖q_{k+1} − 2 q_k + q_{k−1}‖²_W = Σ ‖u_k − v_k‖²_W`` and the
  steps ``Σ ‖u_k‖²_W`` are then stage-local, as FATROP requires (it drops cost terms
  coupling stages), and so is every row: a knot's slots read ``q_k``, a midpoint's
  ``q_k + u_k / 2``, the non-holonomic row ``q_k, u_k``, the goal the last ``q``.

The same compiled per-point pieces (:mod:`wbmp.planning.optimise.pieces`) and the
same parameter vector (:func:`~wbmp.planning.optimise.linearise.pack_parameters`)
are used; the Jacobian and the Hessian of the Lagrangian are assembled block by block
(stage-diagonal, the dynamics' constant part added) and handed to FATROP through
CasADi's function cache, so CasADi never differentiates the compiled pieces.
"""

from __future__ import annotations

import functools
import logging
import time

import casadi as ca
import numpy as np

from wbmp.planning.optimise.nlp import NlpWeights
from wbmp.planning.optimise.pieces import GOAL_PARAMS, GOAL_ROWS, load_pieces

log = logging.getLogger("wbmp")

#: FATROP options of every solve (iterations capped: an infeasible round must end fast)
FATROP_OPTIONS = (("tol", 1e-4), ("max_iter", 200), ("print_level", 0), ("mu_init", 1e-1))
#: FATROP options added in the rounds after the first (primal warm start only)
FATROP_WARM_OPTIONS = (("mu_init", 1e-3), ("bound_push", 1e-4), ("bound_frac", 1e-4))


def _stage_cost(weights) -> tuple:
    """SX functions of one stage's cost and non-holonomic row (no kinematics).

    ``cost(z, qprev, mu, s) -> (f, ∇f)`` with ``z = [q, v, u]`` (27,), ``s`` 1 where the
    smoothness term applies; ``nh(z) -> (r, ∂r/∂z)``; ``hess(z, qprev, mu, s, lam_f,
    lam_nh) -> H`` (27, 27)."""
    z, qprev = ca.SX.sym("z", 27), ca.SX.sym("qprev", 9)
    mu, s, lam_f, lam = (ca.SX.sym(n) for n in ("mu", "s", "lam_f", "lam_nh"))
    q, v, u = z[:9], z[9:18], z[18:]
    c = weights.coords
    W = ca.DM([c[0], c[0], c[1], *([c[2]] * 6)])
    f = weights.smooth * s * ca.sum1(W * (u - v) ** 2) + ca.sum1(W * u**2)
    f += mu * ca.sumsqr(q - qprev) + 1e-6 * (1 - s) * ca.sumsqr(v)
    thm = q[2] + 0.5 * u[2]
    r = -ca.sin(thm) * u[0] + ca.cos(thm) * u[1]
    H = ca.hessian(lam_f * f + lam * r, z)[0]
    return (
        ca.Function("stage_cost", [z, qprev, mu, s], [f, ca.gradient(f, z)]),
        ca.Function("stage_nh", [z], [r, ca.jacobian(r, z)]),
        ca.Function("stage_hess", [z, qprev, mu, s, lam_f, lam], [H]),
    )


class StageNlp:
    """FATROP solver of a :class:`~wbmp.planning.optimise.nlp.CompiledNlp`'s problem.

    :meth:`solve` takes and returns the original layout (knots ``x`` (9N,), rows in
    :class:`CompiledNlp`'s order), so the SCP loop can use either.
    """

    def __init__(self, nlp, weights, max_iter: int | None = None):
        t0 = time.perf_counter()
        self.base, N = nlp, nlp.N
        pieces, _ = load_pieces(nlp.robot, nlp.point, nlp.self_slots, nlp.is_compiled)
        pt = nlp.point
        self.nk, self.nm = pt.n_rows("knot"), pt.n_rows("mid")
        self.rk = 18 + self.nk + self.nm + 1  # rows per stage but the last
        self.nw = 27 * (N - 1) + 18
        self._build(pieces, weights, pt)
        self._row_maps()
        opts = dict(FATROP_OPTIONS) | ({} if max_iter is None else {"max_iter": int(max_iter)})
        self._solver_opts = {
            "structure_detection": "manual",
            "N": N - 1,
            "nx": [18] * N,
            "nu": [9] * (N - 1) + [0],
            "ng": [self.rk - 18] * (N - 1) + [self.nk + GOAL_ROWS],
            "fatrop": opts,
            "print_time": False,
            "cache": self._cache,
        }
        self.solver = ca.nlpsol("wbmp_trajopt_fatrop", "fatrop", self._nlp, self._solver_opts)
        self._warm = None
        self.build_time = time.perf_counter() - t0

    # ----------------------------------------------------------------- build
    def _build(self, pieces, weights, pt):
        N, nk, nm, rk = self.base.N, self.nk, self.nm, self.rk
        npk, npm = pt.n_params("knot"), pt.n_params("mid")
        w, p = ca.MX.sym("x", self.nw), ca.MX.sym("p", self.base.np)
        ng = rk * (N - 1) + nk + GOAL_ROWS
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
        Z = ca.reshape(w[: 27 * (N - 1)], 27, N - 1)  # stage columns [q; v; u]
        last = w[27 * (N - 1) :]
        Q = ca.horzcat(Z[:9, :], last[:9])
        U = Z[18:, :]
        Pk = ca.reshape(p[: npk * N], npk, N)
        Pm = ca.reshape(p[npk * N : npk * N + npm * (N - 1)], npm, N - 1)
        o = npk * N + npm * (N - 1)
        Pg, Qprev, mu = p[o : o + GOAL_PARAMS], p[o + GOAL_PARAMS : -1], p[-1]
        Qprev = ca.reshape(Qprev, 9, N)
        (fk, hk), (fm, hm), (fg, hg) = (pieces[k] for k in ("knot", "mid", "goal"))
        cost, nh, hrest = _stage_cost(weights)
        Qm = Q[:, :-1] + 0.5 * U
        gk, Jk = fk.map(N)(Q, Pk)
        gm, Jm = fm.map(N - 1)(Qm, Pm)
        gg, Jg = fg(Q[:, -1], Pg)
        r, Jr = nh.map(N - 1)(Z)
        s = ca.DM([0.0] + [1.0] * (N - 2)).T
        fs, gfs = cost.map(N - 1)(Z, Qprev[:, :-1], mu, s)
        q_last = last[:9]
        f = ca.sum2(fs) + mu * ca.sumsqr(q_last - Qprev[:, -1])
        grad_f = ca.vertcat(ca.vec(gfs), 2 * mu * (q_last - Qprev[:, -1]), ca.MX(9, 1))
        # rows: per stage [dynamics (18), knot, midpoint, non-holonomic], then the last
        # knot's and the goal's
        dyn = ca.vertcat(Q[:, 1:] - Q[:, :-1] - U, ca.horzcat(Z[9:18, 1:], last[9:]) - U)
        G = ca.vertcat(dyn, gk[:, :-1], gm, r)
        g = ca.vertcat(ca.vec(G), gk[:, -1], gg)
        # Jacobian: stage blocks over [q, v, u] plus the dynamics' constant part
        B = stage_jacobian(nk, nm).map(N - 1)(Jk[:, : 9 * (N - 1)], Jm, Jr)
        Jlast = ca.horzcat(ca.vertcat(Jk[:, 9 * (N - 1) :], Jg), ca.MX(nk + GOAL_ROWS, 9))
        J = ca.diagcat(*ca.horzsplit(B, 27), Jlast) + self._dynamics_constant(ng)
        # Hessian of the Lagrangian: stage-local blocks only (the dynamics are linear)
        L = ca.reshape(lam_g[: rk * (N - 1)], rk, N - 1)
        Lk, Lm, Lr = L[18 : 18 + nk, :], L[18 + nk : 18 + nk + nm, :], L[-1, :]
        lk_last, lg = lam_g[rk * (N - 1) : rk * (N - 1) + nk], lam_g[-GOAL_ROWS:]
        Hk = hk.map(N)(Q, Pk, ca.horzcat(Lk, lk_last))
        Hm = hm.map(N - 1)(Qm, Pm, Lm)
        Hr = hrest.map(N - 1)(Z, Qprev[:, :-1], mu, s, lam_f, Lr)
        Hs = stage_hessian().map(N - 1)(Hk[:, : 9 * (N - 1)], Hm, Hr)
        Hq_last = Hk[:, 9 * (N - 1) :] + hg(q_last, Pg, lg) + 2 * lam_f * mu * ca.DM.eye(9)
        H_last = ca.diagcat(Hq_last, ca.MX(9, 9))
        H = ca.diagcat(*ca.horzsplit(Hs, 27), H_last)
        grad_l = lam_f * grad_f + ca.mtimes(J.T, lam_g)
        self._nlp = ca.Function("nlp", [w, p], [f, g], ["x", "p"], ["f", "g"])
        xp = ["x", "p"]
        self._cache = {
            "nlp_grad_f": ca.Function("nlp_grad_f", [w, p], [grad_f], xp, ["grad_f_x"]),
            "nlp_jac_g": ca.Function("nlp_jac_g", [w, p], [g, J], xp, ["g", "jac_g_x"]),
            "nlp_hess_l": ca.Function(
                "nlp_hess_l",
                [w, p, lam_f, lam_g],
                [grad_l, H],
                [*xp, "lam_f", "lam_g"],
                ["grad_gamma_x", "hess_gamma_x_x"],
            ),
            "nlp_grad": ca.Function(
                "nlp_grad",
                [w, p, lam_f, lam_g],
                [f, g, grad_l, ca.MX(self.base.np, 1)],
                [*xp, "lam_f", "lam_g"],
                ["f", "g", "grad_gamma_x", "grad_gamma_p"],
            ),
        }

    def _dynamics_constant(self, ng: int) -> ca.DM:
        """The constant part of the dynamics rows' Jacobian (ng, nw): ``+I`` on ``x_{k+1}``,
        ``−I`` on ``q_k`` and on ``u_k`` (twice: position and step)."""
        N, rk = self.base.N, self.rk
        rows, cols, vals = [], [], []
        for k in range(N - 1):
            r0, c0 = rk * k, 27 * k
            c1 = 27 * (k + 1)
            for i in range(9):
                rows += [r0 + i, r0 + i, r0 + i, r0 + 9 + i, r0 + 9 + i]
                cols += [c1 + i, c0 + i, c0 + 18 + i, c1 + 9 + i, c0 + 18 + i]
                vals += [1.0, -1.0, -1.0, 1.0, -1.0]
        return ca.DM.triplet(rows, cols, ca.DM(vals), ng, self.nw)

    def _row_maps(self):
        """Index maps between the original rows / knots and the stage form's."""
        N, b = self.base.N, self.base
        path = []  # stage row -> original row (-1: dynamics)
        for k in range(N - 1):
            path += [-1] * 18
            path += list(range(b.rows(2 * k).start, b.rows(2 * k).stop))
            path += list(range(b.rows(2 * k + 1).start, b.rows(2 * k + 1).stop))
            path.append(b.nonholo[0] + k)
        path += list(range(b.rows(2 * (N - 1)).start, b.rows(2 * (N - 1)).stop))
        path += list(range(b.ng - GOAL_ROWS, b.ng))
        self.row_of = np.array(path)
        #: positions of the knots' q in the stage variables
        self.q_index = np.concatenate([27 * k + np.arange(9) for k in range(N)])

    # ----------------------------------------------------------------- solve
    def to_stage(self, x):
        """Stage variables (nw,) of knots ``x`` (9N,)."""
        N = self.base.N
        Q = np.asarray(x, float).reshape(N, 9)
        D = np.diff(Q, axis=0)
        w = np.zeros(self.nw)
        for k in range(N):
            w[27 * k : 27 * k + 9] = Q[k]
            if k >= 1:
                w[27 * k + 9 : 27 * k + 18] = D[k - 1]
            if k < N - 1:
                w[27 * k + 18 : 27 * k + 27] = D[k]
        return w

    def reset(self) -> None:
        """Fresh FATROP instances (≈ 30 ms): CasADi's FATROP keeps state between calls (a
        problem solved after another took 49 iterations instead of 23), so every SCP run
        starts from new ones and gives the same motion whatever was solved before."""
        self.solver = ca.nlpsol("wbmp_trajopt_fatrop", "fatrop", self._nlp, self._solver_opts)
        self._warm = None

    @property
    def solver_warm(self):
        """The same problem with :data:`FATROP_WARM_OPTIONS` (a small barrier parameter):
        the SCP rounds after the first, started from the last round's knots."""
        if self._warm is None:
            o = dict(self._solver_opts)
            o["fatrop"] = {**o["fatrop"], **dict(FATROP_WARM_OPTIONS)}
            self._warm = ca.nlpsol("wbmp_trajopt_fatrop_warm", "fatrop", self._nlp, o)
        return self._warm

    def solve(self, x0, p, lbx, ubx, lbg, ubg, warm: bool = False) -> dict:
        """FATROP solve in the original layout: ``{"x", "f", "g", "status", "success",
        "iterations"}``; ``warm``: with :attr:`solver_warm`."""
        sel = self.row_of >= 0
        slbg, subg = np.zeros(len(self.row_of)), np.zeros(len(self.row_of))
        slbg[sel], subg[sel] = lbg[self.row_of[sel]], ubg[self.row_of[sel]]
        wl, wu = np.full(self.nw, -np.inf), np.full(self.nw, np.inf)
        wl[self.q_index], wu[self.q_index] = lbx, ubx
        wl[9:18] = wu[9:18] = 0.0
        solver = self.solver_warm if warm else self.solver
        sol = solver(x0=self.to_stage(x0), p=p, lbx=wl, ubx=wu, lbg=slbg, ubg=subg)
        st = solver.stats()
        w = np.asarray(sol["x"]).ravel()
        g = np.zeros(self.base.ng)
        g[self.row_of[sel]] = np.asarray(sol["g"]).ravel()[sel]
        return {
            "x": w[self.q_index],
            "f": float(sol["f"]),
            "g": g,
            "status": st.get("return_status", "unknown"),
            "success": bool(st.get("success", False)),
            "iterations": int(st.get("iter_count", 0)),
        }


def stage_jacobian(nk: int, nm: int) -> ca.Function:
    """``(Jk (nk, 9), Jm (nm, 9), Jr (1, 27)) -> B (18 + nk + nm + 1, 27)``: one stage's
    Jacobian block over ``[q, v, u]`` but the dynamics' constant part."""
    Jk, Jm, Jr = ca.MX.sym("Jk", nk, 9), ca.MX.sym("Jm", nm, 9), ca.MX.sym("Jr", 1, 27)
    B = ca.vertcat(
        ca.MX(18, 27),
        ca.horzcat(Jk, ca.MX(nk, 18)),
        ca.horzcat(Jm, ca.MX(nm, 9), 0.5 * Jm),
        Jr,
    )
    return ca.Function("stage_jac", [Jk, Jm, Jr], [B])


def stage_hessian() -> ca.Function:
    """``(Hk, Hm (9, 9), Hr (27, 27)) -> H (27, 27)``: one stage's Hessian of the
    Lagrangian over ``[q, v, u]`` (knot rows at q, midpoint rows at q + u/2)."""
    Hk, Hm, Hr = ca.MX.sym("Hk", 9, 9), ca.MX.sym("Hm", 9, 9), ca.MX.sym("Hr", 27, 27)
    Z = ca.MX(9, 9)
    H = ca.blockcat(
        [[Hk + Hm, Z, 0.5 * Hm], [Z, Z, Z], [0.5 * Hm, Z, 0.25 * Hm]]
    )  # fmt: skip
    return ca.Function("stage_hess", [Hk, Hm, Hr], [H + Hr])


@functools.lru_cache(maxsize=8)
def stage_nlp(nlp, max_iter: int | None = None) -> StageNlp:
    """The cached :class:`StageNlp` of a :class:`~wbmp.planning.optimise.nlp.CompiledNlp`
    (its default cost weights)."""

    return StageNlp(nlp, NlpWeights(), max_iter)
