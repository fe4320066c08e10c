"""Execution with a changing scene: ``run()`` (plan, sense, replan) and its result."""

from wbmp.run.loop import run
from wbmp.run.replan import replan
from wbmp.run.result import ReplanRecord, RunResult

__all__ = ["ReplanRecord", "RunResult", "replan", "run"]
