"""``wbmp bench``: benchmarks (``--mapping``: occupancy integration and SDF rebuild)."""

from __future__ import annotations

NAME = "bench"
HELP = "run benchmarks (--mapping: Kinect frame integration and SDF rebuild)"


def add_arguments(parser) -> None:
    """Register the benchmark selection flags."""
    parser.add_argument("--mapping", action="store_true", help="mapping benchmark")
    parser.add_argument("--repeats", type=int, default=7, help="repeats per figure (median)")


def run(args) -> int:
    """Run the selected benchmarks and print their figures."""
    if not args.mapping:
        print("nothing selected; try: wbmp bench --mapping")
        return 2
    from wbmp.bench.mapping import run_mapping_benchmark

    r = run_mapping_benchmark(repeats=max(1, args.repeats))
    print(
        f"mapping ({r['voxels']} voxels, {r['valid_pixels']} valid pixels, "
        f"{r['primitives']} primitives):\n"
        f"  render frame    {r['render_ms']:7.1f} ms\n"
        f"  integrate frame {r['integrate_ms']:7.1f} ms (goal <= {r['integrate_goal_ms']:.0f})\n"
        f"  rebuild SDF     {r['sdf_ms']:7.1f} ms (goal <= {r['sdf_goal_ms']:.0f})"
    )
    return 0
