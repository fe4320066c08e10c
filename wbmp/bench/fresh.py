"""Test splits drawn at evaluation time: ``wbmp bench --fresh N --seed S [--dynamic] [--family F]``.

:func:`draw_split` draws problems of the named families (:data:`STATIC_FAMILIES`,
:data:`CHANGE_FAMILIES`; all of them in turn unless one is named) for a seed, and
keeps a problem only when a planner of the bench witnesses it
(:func:`wbmp.bench.witness.witnessed`; for a changing problem its static twin,
see :mod:`wbmp.bench.changes`). Problems no planner solves are written to
``unsolved/`` and listed in ``manifest.json``, never silently dropped; draws where
no room of the family could be built are counted with their reason.

Seeds in :data:`DEV_SEEDS` made the shipped problem sets the constants were tuned
on; :func:`dev_seed_note` names them so the command can refuse them.
"""

from __future__ import annotations

import copy
import json
import logging
import os
from dataclasses import dataclass, field
from pathlib import Path

from wbmp.bench import changes, families, families_sensed
from wbmp.bench.generate import generate_problem
from wbmp.bench.witness import WITNESS_PLANNERS, witnessed
from wbmp.errors import InputError
from wbmp.problem import Problem, load_problem

log = logging.getLogger("wbmp")

#: seeds used for the dev split (the problem sets constants were tuned on) -> what they made
DEV_SEEDS = {
    1: "problems/bench (wbmp bench generate --rooms 30 --seed 1), problems/bench_dynamic "
    "(generate --dynamic --seed 1), problems/bench_real (generate --map ... --seed 1)",
}


def _rooms(seed, index, out_dir=None):
    gp = generate_problem(seed, index)
    gp.info["family"] = "rooms"
    return gp


#: static family name -> generator (seed, index, out_dir) -> GeneratedProblem | None
STATIC_FAMILIES = {
    "rooms": _rooms,
    "door": families.door,
    "shelf": families.shelf,
    "clutter": families.clutter,
    "kinect_free": families_sensed.kinect_free,
    "kinect_occupied": families_sensed.kinect_occupied,
    "real_map": families_sensed.real_map,
}
#: changing family name -> generator
CHANGE_FAMILIES = {
    "approach_box": changes.approach_box,
    "two_boxes": changes.two_boxes,
    "moved_obstacle": changes.moved_obstacle,
    "box_past_door": changes.box_past_door,
    "door_closes": changes.door_closes,
    "obstacle_removed": changes.obstacle_removed,
}
WITNESS_RULE = (
    "kept when some planner of the bench solves it and the judge accepts the solution; "
    "a changing problem is witnessed by its static twin (every obstacle in every state it "
    "takes, present from the start); door_closes by the problem at t = 0 (its twin is "
    "sealed by construction)"
)


def dev_seed_note(seed: int) -> str | None:
    """What a dev seed made (None when ``seed`` was never used for tuning)."""
    return DEV_SEEDS.get(int(seed))


def family_names(dynamic: bool) -> list:
    """Names of the static or the changing families."""
    return list(CHANGE_FAMILIES if dynamic else STATIC_FAMILIES)


@dataclass
class Draw:
    """Outcome of :func:`draw_split`.

    Attributes
    ----------
    out_dir : Path
    kept, unsolved : list of Path
        Problem files witnessed (the split) and those no planner solved (``unsolved/``).
    dropped : dict
        Reason -> count of draws that gave no problem.
    drawn : int
        Draws made (kept + unsolved + dropped).
    entries : list of dict
        One manifest row per problem written.
    """

    out_dir: Path
    kept: list = field(default_factory=list)
    unsolved: list = field(default_factory=list)
    dropped: dict = field(default_factory=dict)
    drawn: int = 0
    entries: list = field(default_factory=list)

    def summary(self) -> str:
        """One line: drawn, kept, unsolved, dropped and why."""
        why = ", ".join(f"{n} {k}" for k, n in sorted(self.dropped.items())) or "none"
        return (
            f"drew {self.drawn}: kept {len(self.kept)} (witnessed), "
            f"unsolved {len(self.unsolved)} (no planner; in {self.out_dir / 'unsolved'}), "
            f"dropped {sum(self.dropped.values())} ({why})"
        )


def _write(gp, folder) -> Path:
    """Write ``gp`` into ``folder`` (a map path made relative to it)."""
    folder.mkdir(parents=True, exist_ok=True)
    data = copy.deepcopy(gp.data)
    m = data["world"].get("occupancy_map")
    if m:
        src = Path(m) if Path(m).is_absolute() else Path(gp.info["map_abs"])
        data["world"]["occupancy_map"] = os.path.relpath(src, folder.resolve())
    out = type(gp)(gp.name, data, gp.header, gp.approach, gp.kind, gp.info)
    path = folder / f"{gp.name}.yaml"
    path.write_text(out.to_yaml(), encoding="utf-8")
    return path


def _witness_problem(gp, path):
    twin = gp.info.get("twin")
    if twin is None:
        return load_problem(path)
    return Problem.from_dict(twin, source=path)


def _entry(gp, path, status, w) -> dict:
    route = list(w.base_route[:: max(1, len(w.base_route) // 60)]) if w is not None else []
    keys = ("family", "door", "far_side", "changes", "expect", "map", "clutter", "sealed")
    row = {"name": gp.name, "file": str(path), "status": status}
    row.update({k: gp.info[k] for k in keys if gp.info.get(k) is not None})
    if w is not None:
        row.update(witness=w.planner, tried=w.tried, witness_cpu_s=round(w.cpu_s, 2))
        row["witness_route"] = [list(p) for p in route]
    return row


def draw_split(
    n: int,
    seed: int,
    out_dir,
    dynamic: bool = False,
    family: str | None = None,
    planners=WITNESS_PLANNERS,
    progress=None,
    max_draws: int | None = None,
) -> Draw:
    """Draw until ``n`` problems are witnessed (or ``max_draws``, default 3 n + 10, draws).

    Parameters
    ----------
    n : int
    seed : int
    out_dir : path-like
        The split's folder (``manifest.json``, kept problems; ``unsolved/``).
    dynamic : bool
        Changing problems (:data:`CHANGE_FAMILIES`) instead of static ones.
    family : str, optional
        One family; all of them in turn when None.
    planners : sequence of str
        The witnesses, asked in order.
    progress : callable(str), optional
        Called with one line per draw.
    """

    table = CHANGE_FAMILIES if dynamic else STATIC_FAMILIES
    if family is not None and family not in table:
        raise InputError(
            f"unknown family {family!r}; expected one of {', '.join(table)}", field="--family"
        )
    names = [family] if family else list(table)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    draw = Draw(out)
    limit = 3 * int(n) + 10 if max_draws is None else int(max_draws)
    while len(draw.kept) < n and draw.drawn < limit:
        index = draw.drawn
        name = names[index % len(names)]
        draw.drawn += 1
        try:
            gp = table[name](seed, index, out)
        except RuntimeError as exc:  # a generator that found no room at all
            gp, reason = None, f"{name}: {exc}"
        else:
            reason = f"{name}: no room of the family drawn"
        if gp is None:
            draw.dropped[reason] = draw.dropped.get(reason, 0) + 1
            continue
        if gp.data["world"].get("occupancy_map"):
            gp.info["map_abs"] = str((out / gp.data["world"]["occupancy_map"]).resolve())
        path = _write(gp, out)
        w = witnessed(_witness_problem(gp, path), planners)
        what = "its static twin" if "twin" in gp.info else "it"
        if name == "door_closes":
            what = "it at t = 0 (the closed door seals the goal side)"
        gp.header += (
            f"# Witness: {w.planner} solves {what}, judged.\n"
            if w.ok
            else f"# Unsolved: no planner solves {what} ({', '.join(planners) or 'none asked'}).\n"
        )
        if w.ok:
            path = _write(gp, out)
            draw.kept.append(path)
            draw.entries.append(_entry(gp, path, "kept", w))
        else:
            path.unlink()
            path = _write(gp, out / "unsolved")
            draw.unsolved.append(path)
            draw.entries.append(_entry(gp, path, "unsolved", w))
        if progress is not None:
            progress(f"  {gp.name}: {draw.entries[-1]['status']} ({w.planner or w.tried})")
    manifest = {
        "seed": int(seed),
        "dynamic": bool(dynamic),
        "families": names,
        "witness_planners": list(planners),
        "witness_rule": WITNESS_RULE,
        "drawn": draw.drawn,
        "kept": len(draw.kept),
        "unsolved": len(draw.unsolved),
        "dropped": draw.dropped,
        "problems": draw.entries,
    }
    (out / "manifest.json").write_text(json.dumps(manifest, indent=1, default=float))
    return draw
