"""wbmp: whole-body motion planning for the RobuTER/ULM mobile manipulator.

Data flows forward: ``Problem -> World/SDF -> seed -> trajopt -> timing ->
verify -> Solution``. See ``README.md`` and ``docs/design.md`` for the contracts.
"""

from __future__ import annotations

import logging

from wbmp.version import __version__

logging.getLogger("wbmp").addHandler(logging.NullHandler())


def plan(problem, **kwargs):
    """Plan a whole-body reaching motion for ``problem`` (see :func:`wbmp.planning.plan`)."""
    # lazy: `import wbmp` stays light; the planning stack loads on first use
    from wbmp.planning import plan as _plan

    return _plan(problem, **kwargs)


__all__ = ["__version__", "plan"]
