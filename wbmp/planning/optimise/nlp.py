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
* self slot: ``|c_a(q) - c_b(q)| - r_ab >= margin`` for a chosen sphere pair;
* box slot: an arm sphere against the base box, in ``base_link``.

An unused slot has all-zero selectors and ``k = 1`` (always satisfied). The
solver is built once and cached: a new map or goal only changes numbers.
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from wbmp.planning.core.selfcollision import capsule_clearances
from wbmp.robot.casadi_kin import frame_transforms

log = logging.getLogger("wbmp")


@dataclass(frozen=True)
class SlotLayout:
    """Constraint slots per evaluation point.

    ``spheres`` maps a frame to its number of sphere slots (frames rigidly fixed to
    ``base_link`` are merged into it); one self slot exists per pair of merged
    frames that has self-collision sphere pairs, one box slot per arm frame.
    """

    spheres: tuple = (
        ("base_link", 2),
        ("ulm_link1", 1),
        ("ulm_link2", 2),
        ("ulm_link3", 2),
        ("ulm_link4", 1),
        ("ulm_link6", 2),
    )
    circles: int = 6

    def __post_init__(self):
        if self.circles < 0 or any(n < 0 for _, n in self.spheres):
            raise ValueError("SlotLayout counts must be >= 0")


@dataclass(frozen=True)
class NlpWeights:
    """Cost weights: coordinate weights (base xy, heading, arm) and the smoothness factor."""

    coords: tuple = (1.0, 0.2, 0.05)
    smooth: float = 10.0


def merged_frames(robot) -> tuple[list, np.ndarray]:
    """Each sphere's frame, with frames rigid on ``base_link`` merged into it, and its centre
    (S, 3) expressed in that merged frame."""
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

    Per evaluation point the slots are, in order: sphere slots per frame
    (``layout.spheres``), ``layout.circles`` footprint slots, one exact capsule
    clearance per pair of :attr:`self_slots` (no parameters) and one box slot per
    entry of :attr:`box_slots`.
    """

    def __init__(
        self,
        robot,
        n_knots: int,
        layout: SlotLayout,
        weights: NlpWeights,
        self_margin: float = 0.01,
    ):
        from wbmp.planning.core.kin import planner_kinematics

        t0 = time.perf_counter()
        self.robot, self.N, self.layout = robot, int(n_knots), layout
        self.M = 2 * self.N - 1
        self.self_margin = float(self_margin)
        self.sphere_frame, self.sphere_local = merged_frames(robot)
        kin = planner_kinematics(robot)
        sf = self.sphere_frame
        #: capsule pairs: one exact clearance expression each (no parameters)
        self.self_slots = list(kin.pairs)
        self.box_slots = sorted({sf[i] for i in kin.box_spheres})
        self.sphere_slots = [f for f, n in layout.spheres for _ in range(n)]
        # self-collision rows exist at the knots only (the arm moves little between knots,
        # and the exact verification covers the rest)
        n_map = len(self.sphere_slots) + layout.circles
        n_self = len(self.self_slots) + len(self.box_slots)
        sizes = [n_map + (n_self if m % 2 == 0 else 0) for m in range(self.M)]
        #: first constraint row of each evaluation point (M + 1,)
        self.offsets = np.r_[0, np.cumsum(sizes)]
        self._build(weights)
        self.build_time = time.perf_counter() - t0
        log.debug(
            "trajopt NLP built in %.2f s (%d knots, %d constraints)",
            self.build_time,
            self.N,
            self.ng,
        )

    def _param_size(self) -> int:
        per = 7 * len(self.sphere_slots) + 5 * self.layout.circles
        return self.M * per + self.N * 4 * len(self.box_slots) + 3 + 9 + 1 + 3 + 9 * self.N + 1

    # ----------------------------------------------------------------- build
    def _build(self, weights: NlpWeights):
        robot, N, M = self.robot, self.N, self.M
        X = ca.SX.sym("Q", 9, N)
        P = ca.SX.sym("p", self._param_size())
        self._off = 0
        g = []
        for m in range(M):
            k, half = divmod(m, 2)
            q = X[:, k] if not half else 0.5 * (X[:, k] + X[:, k + 1])
            g.append(self._slots(q, P, with_self=not half))
        n_slots = sum(e.shape[0] for e in g)
        target, Rt, cos_tol, base_goal = (self._take(P, n) for n in (3, 9, 1, 3))
        Xprev, mu = self._take(P, 9 * N), self._take(P, 1)
        dX = X[:, 1:] - X[:, :-1]
        thm = 0.5 * (X[2, 1:] + X[2, :-1])
        g.append((-ca.sin(thm) * dX[0, :] + ca.cos(thm) * dX[1, :]).T)
        qN = X[:, N - 1]
        T = robot.casadi.tool_pose(qN)
        Rt = ca.reshape(Rt, 3, 3)
        g += [T[:3, 3] - target, ca.trace(Rt.T @ T[:3, :3]) - cos_tol, qN[:3] - base_goal]
        c = weights.coords
        W = ca.DM([c[0], c[0], c[1], *([c[2]] * 6)])
        d2 = X[:, 2:] - 2 * X[:, 1:-1] + X[:, :-2]
        cost = weights.smooth * ca.sum2(ca.sum1(W * d2**2)) + ca.sum2(ca.sum1(W * dX**2))
        cost += mu * ca.sumsqr(ca.vec(X) - Xprev)
        nlp = {"x": ca.vec(X), "p": P, "f": cost, "g": ca.vertcat(*g)}
        opts = {
            "ipopt": {
                "print_level": 0,
                "mu_strategy": "adaptive",
                "max_iter": 200,
                "tol": 1e-4,
                "acceptable_tol": 1e-4,
                "acceptable_iter": 5,
                "constr_viol_tol": 1e-6,
                "sb": "yes",
            },
            "print_time": False,
        }
        self.solver = ca.nlpsol("wbmp_trajopt", "ipopt", nlp, opts)
        self.n_slots, self.ng, self.np = n_slots, int(nlp["g"].shape[0]), int(P.shape[0])
        self.nonholo = (n_slots, n_slots + N - 1)

    def _take(self, P, n):
        out = P[self._off : self._off + n]
        self._off += n
        return out

    def _slots(self, q, P, with_self: bool = True):
        from wbmp.planning.core.kin import box_signed_distance

        robot = self.robot
        tf = frame_transforms(robot.model, q)
        fid = {f.name: i for i, f in enumerate(robot.model.frames)}
        Rb, pb = tf[fid["base_link"]]

        def point(frame, loc):
            R, p = tf[fid[frame]]
            return R @ loc + p

        out = []
        for f in self.sphere_slots:
            loc, gr, k = (self._take(P, n) for n in (3, 3, 1))
            out.append(ca.dot(gr, point(f, loc)) + k)
        for _ in range(self.layout.circles):
            loc, gr, k = (self._take(P, n) for n in (2, 2, 1))
            th = q[2]
            px = q[0] + ca.cos(th) * loc[0] - ca.sin(th) * loc[1]
            py = q[1] + ca.sin(th) * loc[0] + ca.cos(th) * loc[1]
            out.append(gr[0] * px + gr[1] * py + k)
        if not with_self:
            return ca.vertcat(*out)
        jt = {}
        fid_joint = {j: fid[robot.model.names[j]] for j in range(robot.model.njoints)}
        out.append(
            capsule_clearances(robot, lambda j: jt.setdefault(j, tf[fid_joint[j]]), self.self_slots)
        )
        lo, hi = robot.base_box
        for f in self.box_slots:
            loc, rr = self._take(P, 3), self._take(P, 1)
            out.append(box_signed_distance(Rb.T @ (point(f, loc) - pb), lo, hi) - rr)
        return ca.vertcat(*out)

    # ----------------------------------------------------------------- solve
    def bounds(self, goal, relax=None):
        """Constraint bounds (lbg, ubg) for a goal (position/rotation/base may be None)."""
        lbg = np.zeros(self.ng)
        ubg = np.full(self.ng, np.inf)
        ns = len(self.sphere_slots) + self.layout.circles
        for m in range(0, self.M, 2):
            o = self.offsets[m] + ns
            lbg[o : o + len(self.self_slots)] = self.self_margin
        if relax is not None:
            lbg[: self.n_slots] -= relax
        a, b = self.nonholo
        ubg[a:b] = 0.0
        o = b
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


@functools.lru_cache(maxsize=8)
def compiled_nlp(
    robot, n_knots: int, layout: SlotLayout = SlotLayout(), weights: NlpWeights = NlpWeights()
) -> CompiledNlp:
    """The cached :class:`CompiledNlp` for a robot and knot count."""
    return CompiledNlp(robot, n_knots, layout, weights)
