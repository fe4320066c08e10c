"""Import toppra without paying for ``matplotlib.pyplot``.

toppra imports ``matplotlib.pyplot`` at import time for its plotting helpers only (about
0.6 s of a ``wbmp solve``). When pyplot is not loaded yet, a stand-in module takes its
place during toppra's import; the stand-in imports the real pyplot the first time any
attribute of it is used, so toppra's plots still work.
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
        import toppra
        import toppra.algorithm

        return toppra
    stub = _LazyPyplot("matplotlib.pyplot")
    sys.modules["matplotlib.pyplot"] = stub
    try:
        import toppra
        import toppra.algorithm
    finally:
        if sys.modules.get("matplotlib.pyplot") is stub:
            del sys.modules["matplotlib.pyplot"]
    return toppra


toppra = _import()
algo = toppra.algorithm
