"""``--bag PATH`` of ``wbmp solve`` and ``wbmp run``: the motion as a ROS 2 bag
(docs/design.md §4.3).

The options, their check before planning (a bad path fails in a second, not
after the plan), and the write; the bag itself is :mod:`wbmp.plan_bag`.
"""

from __future__ import annotations

import sys

from wbmp.errors import InputError


def add_bag_arguments(parser) -> None:
    """Register ``--bag``, ``--bag-stamp``, ``--bag-frame`` and ``--bag-storage``."""
    group = parser.add_argument_group("ROS 2 bag output (docs/design.md §4.3)")
    group.add_argument(
        "--bag", metavar="PATH", help="also write the motion as a ROS 2 bag folder here"
    )
    group.add_argument(
        "--bag-stamp",
        type=float,
        default=0.0,
        metavar="S",
        help="stamp of t = 0 in s since the epoch (default 0; e.g. $(date +%%s))",
    )
    group.add_argument(
        "--bag-frame", default="map", help="frame_id of /wbmp/base_path (default: map)"
    )
    group.add_argument(
        "--bag-storage",
        choices=("sqlite3", "mcap"),
        default="sqlite3",
        help="ROS 2 storage plugin (default: sqlite3)",
    )


def check_bag_arguments(args, batch: bool = False) -> None:
    """Raise InputError (exit 2) for bag options that cannot be honoured; before planning."""
    if not getattr(args, "bag", None):
        return
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.plan_bag import check_bag_target, stamp_ns

    if batch:
        raise InputError("writes the bag of one problem; give a single problem", field="--bag")
    stamp_ns(args.bag_stamp, "--bag-stamp")
    if not str(args.bag_frame).strip() or any(c.isspace() for c in args.bag_frame):
        raise InputError(f"expected a frame name, got {args.bag_frame!r}", field="--bag-frame")
    check_bag_target(args.bag)


def write_bag(args, trajectory, success: bool = True) -> str | None:
    """Write the bag when ``--bag`` was given; returns its path, or None (nothing written)."""
    if not getattr(args, "bag", None):
        return None
    if not success or len(trajectory) == 0:
        print(f"wbmp: note: no motion to write; {args.bag} not written", file=sys.stderr)
        return None
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.plan_bag import write_plan_bag

    path = write_plan_bag(
        trajectory, args.bag, args.bag_stamp, frame_id=args.bag_frame, storage=args.bag_storage
    )
    return str(path)
