"""The served solution JSON (:func:`wbmp.serve.encode.solution_bytes`) is the document
``Solution.to_json`` writes: the same keys in the same order and every float the same
double (signs of zero, tiny and huge exponents included), and the schema accepts it."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from wbmp.serve import encode
from wbmp.serve.encode import solution_bytes
from wbmp.solution import BaseCommand, EndEffectorResult, JointPath, Solution, Trajectory


def _solution(m: int = 60, k: int = 40, seed: int = 7) -> Solution:
    """A solved-looking solution whose arrays hold floats of every magnitude (seeded)."""
    rng = np.random.default_rng(seed)

    def arr(*shape):
        x = rng.standard_normal(shape) * 10.0 ** rng.uniform(-12, 8, shape)
        x.flat[:4] = [0.0, -0.0, 1e-5, 1e16]  # spelt differently by the two encoders
        return x

    t = np.arange(m) * 0.02
    cmd = BaseCommand(v=arr(m), omega=arr(m), wheel_left=arr(m), wheel_right=arr(m))
    return Solution(
        problem="encode_check",
        status="solved",
        path=JointPath(s=np.linspace(0.0, 1.0, k), q=arr(k, 9)),
        trajectory=Trajectory(t=t, q=arr(m, 9), qd=arr(m, 9), qdd=arr(m, 9), base_cmd=cmd),
        end_effector=EndEffectorResult(
            target=[5.2, 3.0, 0.9], reached=[5.2000001, 2.9999999, 0.9], position_error_m=1e-7
        ),
        metrics={"motion_time_s": float(t[-1]), "min_clearance_m": 0.0123456789012345},
        timing_s={"map": 0.001, "optimise": 0.1, "total": 0.2, "goal": 1e-4},
        warnings=["a warning"],
    )


def _same(a, b) -> bool:
    """Equal JSON data, floats bit for bit (``-0.0`` is not ``0.0``), keys in order."""
    if isinstance(a, float) or isinstance(b, float):
        return type(a) is type(b) and math.copysign(1.0, a) == math.copysign(1.0, b) and a == b
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same(a[key], b[key]) for key in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


@pytest.mark.skipif(encode.orjson is None, reason="orjson is not installed")
def test_served_json_is_the_solution_json():
    sol = _solution()
    served, reference = solution_bytes(sol), sol.to_json(indent=None)
    assert served != reference.encode()  # the fast encoder did write it (spacing differs)
    assert _same(json.loads(served), json.loads(reference))
    again = Solution.from_json(served.decode())  # the schema accepts it
    np.testing.assert_array_equal(again.trajectory.qdd, sol.trajectory.qdd)
    assert again.trajectory.q[0, 1] == 0.0 and math.copysign(1.0, again.trajectory.q[0, 1]) < 0


def test_a_non_finite_number_is_refused_as_by_to_json():
    sol = _solution()
    sol.trajectory.qd[3, 4] = np.nan
    with pytest.raises(ValueError):
        sol.to_json(indent=None)
    with pytest.raises(ValueError):  # not written as null: the stdlib encoder refuses it too
        solution_bytes(sol)


def test_a_failure_without_motion():
    sol = Solution.failure("encode_check", "unreachable_goal", "no inverse kinematics")
    assert _same(json.loads(solution_bytes(sol)), json.loads(sol.to_json()))
