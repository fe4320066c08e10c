"""A count shared by every search of one planning request (lattice pops, IPOPT iterations).

Each search has its own bound (``SeedOptions.max_expansions``, the repairs'
``REPAIR_EXPANSIONS``, ``TrajoptOptions.max_rounds`` × ``max_iter``), but one request
runs many of them: per goal candidate a chain of local repairs, a whole-route search
and one with finer headings, then an optimisation per seed variant; a replan adds the
repair of the old motion. When the route is blocked at one tight spot every one of
them exhausts its bound there, so the worst case was the sum of all the bounds (a
replan of ``problems/bench_dynamic/dyn_1_001`` ran 13 lattice searches, 25 000 pops,
3 s). A :class:`CountBudget` caps that sum: each search is granted at most what is
left, and once it is spent the request's later searches fail at once, naming the
budget. A count, never a time: the same request gives the same result on any machine.
"""

from __future__ import annotations

import contextlib


class CountBudget:
    """A count of work (``unit``) left for one planning request.

    Parameters
    ----------
    total : int or None
        Work over all the request's searches; None: unbounded (each search keeps only
        its own bound; the budget only counts).
    unit : str
        What is counted, for messages ("lattice expansions", "IPOPT iterations").

    Attributes
    ----------
    spent : int
        Work booked so far.
    """

    def __init__(self, total: int | None = None, unit: str = "lattice expansions"):
        if total is not None and int(total) < 0:
            raise ValueError(f"CountBudget: total must be >= 0 or None, got {total}")
        self.total = None if total is None else int(total)
        self.unit = str(unit)
        self.spent = 0

    @property
    def left(self) -> int | None:
        """Work left (None: unbounded)."""
        return None if self.total is None else max(0, self.total - self.spent)

    @property
    def exhausted(self) -> bool:
        """True once the request has nothing left."""
        return self.total is not None and self.spent >= self.total

    def grant(self, want: int) -> int:
        """What a search that asks for ``want`` may take (``want`` at most)."""
        left = self.left
        return int(want) if left is None else min(int(want), left)

    def spend(self, n: int) -> None:
        """Book ``n`` taken by a search."""
        self.spent += int(n)

    def reason(self) -> str:
        """`` within the request's N <unit>`` once exhausted, else ``""`` (for messages)."""
        return f" within the request's {self.total} {self.unit}" if self.exhausted else ""

    @contextlib.contextmanager
    def portion(self, cap: int, unit: str | None = None):
        """A budget of at most ``cap`` of what is left here (``cap`` when this one is
        unbounded), for one part of the request; what the part spends is booked here when
        the ``with`` block ends. ``unit`` (default: this budget's) names it in messages."""
        left = self.left
        part = CountBudget(int(cap) if left is None else min(left, int(cap)), unit or self.unit)
        try:
            yield part
        finally:
            self.spend(part.spent)
