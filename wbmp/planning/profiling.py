"""Per-stage profiles of the planner (``wbmp bench --profile``).

When enabled, every timed stage of a plan (map, goal, seed, optimise,
time_parameterise, verify, …) runs under its own :class:`cProfile.Profile`, kept
across plans; :func:`report` prints each stage's top functions by own time. Off by
default: a stage then costs one global lookup.
"""

from __future__ import annotations

import cProfile
import io
import pstats

_profiles: dict | None = None
_active: list = []


def enable() -> None:
    """Start collecting per-stage profiles (clears earlier ones)."""
    global _profiles
    _profiles = {}


def disable() -> dict:
    """Stop collecting; the profiles collected, ``{stage: cProfile.Profile}``."""
    global _profiles
    out, _profiles = _profiles or {}, None
    return out


def start(stage: str):
    """Profile ``stage`` until :func:`stop` (nested stages count towards the outer one)."""
    if _profiles is None or _active:
        return None
    prof = _profiles.setdefault(stage, cProfile.Profile())
    prof.enable()
    _active.append(prof)
    return prof


def stop(prof) -> None:
    """End a profile started by :func:`start` (None: nothing to do)."""
    if prof is not None:
        prof.disable()
        _active.remove(prof)


def report(profiles: dict, top: int = 8) -> str:
    """Text: for each stage, the ``top`` functions by own time (tottime, cumtime in s)."""
    out = io.StringIO()
    for stage, prof in sorted(profiles.items()):
        buf = io.StringIO()
        st = pstats.Stats(prof, stream=buf)
        total = sum(v[2] for v in st.stats.values())
        out.write(f"\n== stage {stage}: {total:.3f} s own time in total ==\n")
        rows = sorted(st.stats.items(), key=lambda kv: kv[1][2], reverse=True)[:top]
        out.write(f"{'tottime':>9} {'cumtime':>9} {'calls':>8}  function\n")
        for (file, line, fn), (_cc, nc, tt, ct, _callers) in rows:
            where = f"{_short(file)}:{line}({fn})" if line else fn
            out.write(f"{tt:9.3f} {ct:9.3f} {nc:8d}  {where}\n")
    return out.getvalue()


def _short(path: str) -> str:
    for key in ("site-packages/", "wbmp/"):
        if key in path:
            return (key if key == "wbmp/" else "") + path.split(key, 1)[1]
    return path
