"""Where wbmp finds its bundled files (robot models, problems)."""

from __future__ import annotations

import os
from pathlib import Path

#: Repository root (the package is installed editable: ``pip install -e .``).
ROOT = Path(__file__).resolve().parents[1]


def models_dir() -> Path:
    """Folder holding ``robuter_ulm.urdf`` / ``robuter_ulm.yaml``.

    ``$WBMP_MODELS`` overrides the default ``<repo>/models``.
    """
    return Path(os.environ.get("WBMP_MODELS", ROOT / "models"))


def problems_dir() -> Path:
    """Folder of the bundled problems (``<repo>/problems``)."""
    return ROOT / "problems"
