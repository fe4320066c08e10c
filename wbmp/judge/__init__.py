"""The judge: an independent verdict on any motion for a problem (docs/design.md §4.2).

``from wbmp.judge import judge, Verdict, Violation, JudgeOptions``::

    verdict = judge(problem, json.loads(Path("S.json").read_text()))
    verdict.ok, verdict.violations, verdict.figures["min_clearance_truth_m"]

It shares no code with the planner: nothing here imports :mod:`wbmp.planning`
or :mod:`wbmp.run` (closed-form shapes, pinocchio forward kinematics, exact
separating-axis and golden-section contact tests). ``wbmp verify P.yaml S.json``
is its command; docs/judge.md lists the checks and tolerances.
"""

from wbmp.judge.core import FIGURES, judge
from wbmp.judge.options import JudgeOptions
from wbmp.judge.scene import JudgeContext
from wbmp.judge.verdict import CHECKS, Verdict, Violation

__all__ = ["CHECKS", "FIGURES", "JudgeContext", "JudgeOptions", "Verdict", "Violation", "judge"]
