"""Per-stage profiles (``wbmp bench --profile``)."""

from __future__ import annotations

from wbmp.planning import profiling


def _busy(n):
    return sum(i * i for i in range(n))


def test_stage_profiles_name_the_functions_of_each_stage():
    profiling.enable()
    try:
        p = profiling.start("optimise")
        inner = profiling.start("verify")  # nested: counted towards the outer stage
        _busy(20000)
        profiling.stop(inner)
        profiling.stop(p)
        assert inner is None
    finally:
        profiles = profiling.disable()
    assert set(profiles) == {"optimise"}
    text = profiling.report(profiles)
    assert "== stage optimise" in text and "_busy" in text
    assert profiling.start("optimise") is None, "disabled: stages are not profiled"
