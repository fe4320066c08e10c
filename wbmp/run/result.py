"""The result of a run and its ``run.json`` (docs/design.md §4.1)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.planning.execute.tracking import simulate_execution
from wbmp.planning.outputs import motion_metrics
from wbmp.run.true_clearance import true_clearances
from wbmp.solution import EndEffectorResult, Metrics, Solution, StageTiming, Status


@dataclass
class ReplanRecord:
    """One replan: simulated time (s), why, measured latency (s), status, the new Solution.

    ``stages`` (s, wall clock): ``fuse`` and ``check`` of the frame that revealed the
    change, the planner's stages (``map``, ``goal``, ``seed``, ``optimise``,
    ``time_parameterise``, ``verify``) and ``other`` (braking, stitching, the rest).
    ``action``: what the run did with the answer (``taken``; ``kept_old``: a failed
    replan left the still valid old motion going on; ``stopped``: it failed, the robot
    stopped and the tries at rest began; ``failed``: a try at rest failed; ``ended``:
    the last try failed and the run ended with it)
    and ``tried``: the recovery try it was (``""``: a replan on a trigger; see
    :mod:`wbmp.run.recovery`).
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
            "stages_s": {k: float(v) for k, v in self.stages.items()},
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
        coal distance (m, capped) to the obstacles present at each sample time (NaN off stride).
    executed : dict
        ``t`` (K,) and ``q`` (K, 9): the simulated robot's tracked poses (encoder odometry,
        Kanayama controller, wheel slip), arm as commanded.
    world : World or None
        The run's map at its end (runtime only, never in ``run.json``).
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
    world: object = field(default=None, repr=False)

    @property
    def success(self) -> bool:
        """True when the goal was reached."""
        return self.status == Status.SOLVED

    @property
    def min_true_clearance(self) -> float:
        """Smallest distance (m) of the commanded motion to the true scene at its time."""
        c = self.true_clearance
        return float(np.nanmin(c)) if len(c) and np.isfinite(c).any() else float("inf")

    def finish(self, robot, scene, status, message, wall_time_s, stride: int = 2) -> None:
        """Set the final status, check the motion against the true scene, simulate tracking."""

        self.status, self.message, self.wall_time_s = status, message, float(wall_time_s)
        if self.trajectory is None:
            self.trajectory = self.first.trajectory
        tr = self.trajectory
        if len(tr.t) == 0:
            return
        self.true_clearance = true_clearances(robot, scene, tr.t, tr.q, stride=stride)
        if len(tr.t) >= 2:

            class _Timed:
                ok, t, q = True, tr.t, tr.q

            rep = simulate_execution(_Timed, robot, seed=int(self.problem.options.seed))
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
