"""The result of a run and its ``run.json`` (docs/design.md §4.1)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.planning.execute.tracking import simulate_execution
from wbmp.planning.outputs import motion_metrics
from wbmp.run.true_clearance import contact_warning, has_truth, true_clearances
from wbmp.solution import EndEffectorResult, Metrics, Solution, StageTiming, Status


@dataclass
class ReplanRecord:
    """One replan: simulated time (s), why, measured latency (s), status, the new Solution.

    ``stages`` (s, wall clock): ``fuse`` and ``check`` (the sonar readings into the map
    included; the sensors' simulation is not timed) of the frame that revealed the
    change, the planner's stages (``map``, ``goal``, ``seed``, ``optimise``,
    ``time_parameterise``, ``verify``) and ``other`` (the handover and braking, the
    replan's start problem, the planner's work outside its stages: docs/replan-latency.md).
    ``action``: what the run did with the answer (``taken``; ``took_over_at_speed``:
    taken, the new motion starting from the moving state, no stop, docs/take-over.md;
    ``kept_old``: a failed replan left the still valid old motion going on; ``stopped``:
    it failed, the robot stopped and the tries at rest began; ``failed``: a try at rest
    failed; ``ended``: the last try failed and the run ended with it);
    ``lattice_expansions`` and ``ipopt_iterations`` in :meth:`to_dict`: the counts the
    replan spent of its budgets (:mod:`wbmp.planning.replan`), which decide it; ``tried``:
    the recovery try it was (``""``: a replan on a trigger; ``"look"``: the
    replan after a look, :mod:`wbmp.run.look`; see :mod:`wbmp.run.recovery`).
    """

    t: float
    trigger: str
    latency_s: float
    status: str
    solution: object = field(default=None, repr=False)
    stages: dict = field(default_factory=dict)
    action: str = "taken"
    tried: str = ""

    def to_dict(self) -> dict:
        extra = getattr(getattr(self.solution, "metrics", None), "extra", {}) or {}
        return {
            "t": float(self.t),
            "trigger": self.trigger,
            "latency_s": float(self.latency_s),
            "status": self.status,
            "brake_time_s": float(extra.get("brake_time_s", 0.0)),
            "drive_on_s": float(extra.get("drive_on_s", 0.0)),
            "warm_start": str(extra.get("warm_start", "")),
            "take_over": str(extra.get("take_over", "")),
            "stages_s": {k: float(v) for k, v in self.stages.items()},
            # the counts that bound the replan (its wall clock only reports)
            "lattice_expansions": int(extra.get("lattice_expansions", 0)),
            "ipopt_iterations": int(extra.get("ipopt_iterations", 0)),
            "action": self.action,
            "tried": self.tried,
        }


@dataclass
class RunResult:
    """A run: the first plan, the replans, the stitched commanded motion and its checks.

    Attributes
    ----------
    problem : Problem
    first : Solution
        The plan made at t = 0.
    replans : list of ReplanRecord
    trajectory : Trajectory
        Commanded motion from t = 0, stitched across replans.
    timings : list of dict
        Per Kinect frame: ``fuse_s`` (fusion + SDF update) and ``check_s`` (rest of
        the motion against the map), wall-clock s.
    status, message : str
    true_clearance : ndarray (M,)
        coal distance (m, capped at 0.5) to the obstacles present at each sample time (NaN
        off stride); empty when the problem has no primitives. In ``run.json`` as
        ``true_clearance: {t, clearance_m}``.
    executed : dict
        ``t`` (K,) and ``q`` (K, 9): the simulated robot's tracked poses (encoder odometry,
        Kanayama controller, wheel slip), arm as commanded.
    sensing : dict
        The sonar ring's summary (:meth:`wbmp.run.sonar.RunSonar.summary`) and the unseen
        space the motion entered (:meth:`wbmp.run.unseen.UnseenSteps.summary`), copied
        into ``metrics.extra``.
    warnings : list of str
        A contact with the true scene (:func:`wbmp.run.true_clearance.contact_warning`).
    world : World or None
        The run's map at its end (runtime only, never in ``run.json``).
    sonar_returns : ndarray (E, 4)
        Every sonar echo of the run, ``[t, x, y, z]`` (s, m), where the robot's map put it
        (:meth:`wbmp.run.sonar.RunSonar.returns`). In ``run.json`` as
        ``sonar_returns: {t, xyz}`` (mm precision).
    unseen : ndarray (V,) bool
        Voxels of the map (flat, ``world.grid`` order) no sensor had observed at the end.
    entered_unseen : ndarray (V,) bool
        Voxels the body entered before any sensor had observed them
        (:class:`wbmp.run.unseen.UnseenSteps`).
    """

    problem: object
    first: Solution
    replans: list = field(default_factory=list)
    trajectory: object = None
    timings: list = field(default_factory=list)
    status: str = Status.SOLVED
    message: str = ""
    true_clearance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    executed: dict = field(default_factory=dict)
    wall_time_s: float = 0.0
    sensing: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    world: object = field(default=None, repr=False)
    sonar_returns: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    unseen: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    entered_unseen: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))

    @property
    def success(self) -> bool:
        """True when the goal was reached."""
        return self.status == Status.SOLVED

    @property
    def min_true_clearance(self) -> float:
        """Smallest distance (m) of the commanded motion to the true scene at its time."""
        c = self.true_clearance
        return float(np.nanmin(c)) if len(c) and np.isfinite(c).any() else float("inf")

    def record_knowledge(self, sonar_returns, unseen, entered_unseen) -> None:
        """Keep what the robot knew at the end (see the class attributes) for the run page."""
        self.sonar_returns = np.asarray(sonar_returns, float).reshape(-1, 4)
        self.unseen = np.asarray(unseen, bool).reshape(-1)
        self.entered_unseen = np.asarray(entered_unseen, bool).reshape(-1)

    def finish(
        self, robot, scene, status, message, wall_time_s, stride: int = 1, noise=None
    ) -> None:
        """Set the final status, check the motion against the true scene, simulate tracking.

        A motion that enters an obstacle present at its time is not a success: a warning,
        status ``infeasible`` (when it had reached the goal) and the contact in the message.
        ``noise`` (:class:`~wbmp.planning.execute.tracking.NoiseModel`, default its
        defaults) is the base's wheel noise and slip in ``executed``.
        """

        self.status, self.message, self.wall_time_s = status, message, float(wall_time_s)
        if self.trajectory is None:
            self.trajectory = self.first.trajectory
        tr = self.trajectory
        if len(tr.t) == 0:
            return
        if has_truth(scene):
            self.true_clearance = true_clearances(robot, scene, tr.t, tr.q, stride=stride)
            warning = contact_warning(tr.t, self.true_clearance)
            if warning:
                self.warnings.append(warning)
                if self.status == Status.SOLVED:
                    self.status = Status.INFEASIBLE
                    self.message = f"reached the goal, but {warning}"
                else:
                    self.message = f"{self.message}; {warning}" if self.message else warning
        if len(tr.t) >= 2:

            class _Timed:
                ok, t, q = True, tr.t, tr.q

            kw = {} if noise is None else {"noise": noise}
            rep = simulate_execution(_Timed, robot, seed=int(self.problem.options.seed), **kw)
            q = np.repeat(tr.q[-1:], len(rep.t), axis=0)
            q[: len(tr.q)] = tr.q
            q[:, :3] = rep.true_pose
            self.executed = {"t": rep.t, "q": q}

    def solution(self) -> Solution:
        """The run as a :class:`Solution` (stitched trajectory, final status)."""

        tr = self.trajectory
        last = next((r.solution for r in reversed(self.replans) if r.solution.success), self.first)
        ee = last.end_effector if self.success else EndEffectorResult()
        extra = {
            "replans": len(self.replans),
            "min_clearance_truth_m": self.min_true_clearance,
            "run_wall_time_s": self.wall_time_s,
        }
        extra.update(self.sensing)
        if self.timings:
            fuse = [x["fuse_s"] for x in self.timings]
            chk = [x["check_s"] for x in self.timings]
            extra.update(
                frames=len(fuse),
                fuse_median_s=float(np.median(fuse)),
                check_median_s=float(np.median(chk)),
            )
        m = motion_metrics(tr.t, tr.q, tr.qd) if len(tr.t) else {}
        metrics = Metrics(min_clearance_m=self.min_true_clearance, extra=extra, **m)
        return Solution(
            problem=self.first.problem,
            status=self.status,
            message=self.message,
            path=self.first.path,
            trajectory=tr,
            end_effector=ee,
            metrics=metrics,
            timing_s=self.first.timing_s
            if isinstance(self.first.timing_s, StageTiming)
            else StageTiming(),
            warnings=list(self.warnings),
        )

    def to_dict(self) -> dict:
        """``run.json``: every field of a solution, plus ``replans`` and ``executed``."""
        d = self.solution().to_dict()
        d["replans"] = [r.to_dict() for r in self.replans]
        if self.executed:
            d["executed"] = {
                "t": np.asarray(self.executed["t"]).tolist(),
                "q": np.asarray(self.executed["q"]).tolist(),
            }
        d["scene_events"] = [e.to_dict() for e in self.problem.world.events]
        if len(self.sonar_returns):
            e = np.round(self.sonar_returns, 3)
            d["sonar_returns"] = {"t": e[:, 0].tolist(), "xyz": e[:, 1:].tolist()}
        if len(self.true_clearance):
            d["true_clearance"] = {
                "t": np.asarray(self.trajectory.t).tolist(),
                "clearance_m": np.asarray(self.true_clearance, float).tolist(),
            }
        return d

    def to_json(self, indent: int | None = 2) -> str:
        """``run.json`` text (non-finite numbers as null)."""
        return json.dumps(_finite(self.to_dict()), indent=indent, allow_nan=False)

    def save(self, path) -> Path:
        """Write :meth:`to_json` to ``path``."""
        path = Path(path)
        path.write_text(self.to_json())
        return path


def replan_stages(solution, fuse_s: float, check_s: float, latency_s: float) -> dict:
    """The ``stages`` of a :class:`ReplanRecord` (s): the frame's, the planner's, the rest."""
    ts = getattr(solution, "timing_s", None)
    plan = {}
    if isinstance(ts, StageTiming):
        plan = {
            "map": ts.map,
            "goal": float(ts.extra.get("goal", 0.0)),
            "seed": ts.seed,
            "optimise": ts.optimise,
            "time_parameterise": ts.time_parameterise,
            "verify": ts.verify,
        }
    out = {"fuse": float(fuse_s), "check": float(check_s), **plan}
    out["other"] = max(0.0, float(latency_s) - sum(out.values()))
    return out


def _finite(x):
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x
