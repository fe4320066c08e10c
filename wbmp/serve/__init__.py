"""wbmp.serve: warm planner processes behind HTTP (``wbmp serve``, docs/design.md §4.4).

- :mod:`~wbmp.serve.limits` — :class:`ServeOptions` (host, port, workers, root, caps)
- :mod:`~wbmp.serve.request` — a request body to a validated, confined problem
- :mod:`~wbmp.serve.workers` — the planner processes (child side)
- :mod:`~wbmp.serve.pool` — the processes behind one bounded queue (server side)
- :mod:`~wbmp.serve.app` — the FastAPI application (needs the ``serve`` extra)
- :mod:`~wbmp.serve.page`, :mod:`~wbmp.serve.scene` — the page at ``/`` and its scenes
- :mod:`~wbmp.serve.loadtest` — ``python -m wbmp.serve.loadtest``

Only :mod:`~wbmp.serve.app` imports FastAPI; the rest needs the main install.
"""

from wbmp.serve.limits import ServeOptions

__all__ = ["ServeOptions"]
