"""Import toppra without paying for ``matplotlib.pyplot``.

toppra imports ``matplotlib.pyplot`` at import time for its plotting helpers only (about
0.6 s of a ``wbmp solve``, of which ~0.2 s is the ``matplotlib`` package itself). When
matplotlib is not loaded yet, stand-in modules take the place of ``matplotlib`` and
``matplotlib.pyplot`` during toppra's import; the pyplot stand-in imports the real
pyplot the first time any attribute of it is used, so toppra's plots still work.
"""

from __future__ import annotations

import importlib
import sys
import types


class _LazyPyplot(types.ModuleType):
    """Stand-in for ``matplotlib.pyplot`` that imports the real module on first use."""

    def __getattr__(self, name):
        if sys.modules.get("matplotlib.pyplot") is self:
            del sys.modules["matplotlib.pyplot"]
        return getattr(importlib.import_module("matplotlib.pyplot"), name)


def _import():
    if "matplotlib.pyplot" in sys.modules or "toppra" in sys.modules:
        # lazy: toppra's first import takes ~0.3 s
        import toppra

        # lazy: toppra's first import takes ~0.3 s
        import toppra.algorithm

        return toppra
    stub = _LazyPyplot("matplotlib.pyplot")
    stubs = {"matplotlib.pyplot": stub}
    if "matplotlib" not in sys.modules:
        # ``import matplotlib.pyplot as plt`` imports the package first, then reads its
        # ``pyplot`` attribute: a bare package stand-in holding the pyplot stand-in
        parent = types.ModuleType("matplotlib")
        parent.pyplot = stub
        stubs["matplotlib"] = parent
    sys.modules.update(stubs)
    try:
        # lazy: toppra's first import takes ~0.3 s
        import toppra

        # lazy: toppra's first import takes ~0.3 s
        import toppra.algorithm
    finally:
        for name, mod in stubs.items():
            if sys.modules.get(name) is mod:
                del sys.modules[name]
    return toppra


toppra = _import()
algo = toppra.algorithm
