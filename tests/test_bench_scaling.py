"""`wbmp bench --scaling`: one case of the room-size series, timed like the bench."""

from wbmp.bench.scaling import room_problem, run_case
from wbmp.planning import Planner


def test_room_case_solves_and_its_stages_fit_in_the_planning_time():
    row = run_case(room_problem(8, 6), Planner())
    assert row["status"] == "solved"
    assert row["voxels"] == 160 * 120 * 40  # 8 x 6 x 2 m at 5 cm
    staged = sum(row["stages"].values())
    # stages are inside the timed plan call; the set-up (NLP build) and the post-planning
    # evaluations are not in it
    assert 0.0 < staged <= row["plan_s"] + 1e-6
    assert row["motion_s"] > 0.0 and row["map_s"] > 0.0
