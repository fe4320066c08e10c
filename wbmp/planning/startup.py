"""The process's start-up before its first plan (``timing_s.process_start``).

A new process pays for the interpreter and its imports (numpy, scipy, CasADi,
pinocchio, coal, toppra, …: about a second) before it plans anything. That is
neither planning nor the optimiser's set-up (``timing_s.nlp_build``), so it is booked
apart: the first plan of a process reports it once, as

* ``process_start``: wall seconds from the process's start to the start of that plan
  (Linux: the start time in ``/proc/self/stat`` against ``CLOCK_BOOTTIME``, 10 ms
  ticks; left out where that is not available);
* ``process_start_cpu``: CPU seconds the process had used by then
  (:func:`time.process_time`; idle waiting costs none).

Both include whatever the process did before it planned (a command's argument parsing,
loading the problem). Neither is in ``timing_s.total`` or ``options.time_limit``.
"""

from __future__ import annotations

import os
import time

_reported = False


def process_age() -> float | None:
    """Wall seconds since this process started; None where the OS does not tell.

    Reads the start time (field 22, clock ticks after boot) of ``/proc/self/stat`` and
    compares it with ``CLOCK_BOOTTIME`` (the clock it is counted on); resolution one
    tick, 10 ms on Linux.
    """
    try:
        with open("/proc/self/stat", "rb") as f:
            stat = f.read()
        # fields after the command name (which may hold spaces) start at field 3
        start_ticks = int(stat[stat.rindex(b")") + 2 :].split()[19])
        now = time.clock_gettime(time.CLOCK_BOOTTIME)
        return max(0.0, now - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError, AttributeError):
        return None


def first_plan_startup() -> dict:
    """``{"process_start": s, "process_start_cpu": s}`` on the first call in a process
    (``process_start`` left out where :func:`process_age` is None); ``{}`` afterwards."""
    global _reported
    if _reported:
        return {}
    _reported = True
    out = {"process_start_cpu": time.process_time()}
    age = process_age()
    if age is not None:
        out["process_start"] = age
    return out
