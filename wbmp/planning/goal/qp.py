"""The small dense QP of one IK step, solved exactly by a dual active-set method.

    min ½ xᵀ H x + fᵀ x   s.t.  lb ≤ x ≤ ub,   A x ≥ l

with x of size n (9) and m (32) rows, solved with DAQP (Arnström et al. 2022,
"A dual active-set solver for embedded quadratic programming using recursive
LDLᵀ updates", IEEE TAC) through CasADi's ``conic`` interface: about 0.1 ms
for the IK step, and exact (OSQP's ADMM needed ~200 iterations and still left
steps 0.1 rad off on these ill-conditioned, redundant problems). When the rows
cannot all hold (a start in collision), the step is the ℓ1 exact-penalty form
(as in TrajOpt, Schulman et al. 2014)

    min ½ xᵀ H x + fᵀ x + ρ Σ s + ½ ε |s|²   s.t.  bounds,  A x + s ≥ l,  s ≥ 0.
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

#: weight of the slack's tiny quadratic term (keeps the soft QP strictly convex)
SLACK_REG = 1e-4


@functools.lru_cache(maxsize=8)
def _conic(n: int, m: int) -> ca.Function:
    plugin = "daqp" if ca.has_conic("daqp") else "qpoases"
    opts = {"error_on_fail": False}
    if plugin == "qpoases":
        opts["printLevel"] = "none"
    sp = {"h": ca.Sparsity.dense(n, n), "a": ca.Sparsity.dense(m, n)}
    return ca.conic(f"ik_step_{n}_{m}", plugin, sp, opts)


def solve_step(H, f, lb, ub, A, l, penalty: float):
    """Solve the step QP; the rows soft (ℓ1 penalty ``penalty``) only when they cannot hold.

    Parameters
    ----------
    H : ndarray (n, n), positive definite
    f, lb, ub : ndarray (n,)
    A : ndarray (m, n)
    l : ndarray (m,)
    penalty : float
        ρ of the soft form, per unit of row violation.

    Returns
    -------
    x : ndarray (n,) or None
        None when neither form was solved.
    hard : bool
        True when every row holds (the hard form was feasible).
    """
    m, n = A.shape
    S = _conic(n, m)
    sol = S(h=H, g=f, a=A, lba=l, uba=np.inf, lbx=lb, ubx=ub)
    if S.stats()["success"]:
        return np.asarray(sol["x"]).ravel(), True
    Hs = np.zeros((n + m, n + m))
    Hs[:n, :n] = H
    Hs[n:, n:] = SLACK_REG * np.eye(m)
    As = np.hstack([A, np.eye(m)])
    S = _conic(n + m, m)
    sol = S(
        h=Hs,
        g=np.r_[f, np.full(m, penalty)],
        a=As,
        lba=l,
        uba=np.inf,
        lbx=np.r_[lb, np.zeros(m)],
        ubx=np.r_[ub, np.full(m, np.inf)],
    )
    if not S.stats()["success"]:
        return None, False
    return np.asarray(sol["x"]).ravel()[:n], False
