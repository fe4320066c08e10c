"""PNG screenshots of static meshcat HTML with headless Debian chromium.

GPU flags matter: ``--disable-gpu`` renders WebGL through chromium's software
fallback; ``--use-gl=swiftshader`` gives a blank canvas (LIBRARY_FACTS.md).
"""

from __future__ import annotations

import logging
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from wbmp.errors import WbmpError

log = logging.getLogger("wbmp")

_CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


#: headless chromium on a machine with no network but loopback: without the
#: background-networking flags it keeps trying (and failing) to reach its services
HEADLESS_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
)


def find_chromium() -> str | None:
    """Path of a chromium / chrome executable on ``PATH``, or ``None``."""
    for name in _CANDIDATES:
        exe = shutil.which(name)
        if exe:
            return exe
    return None


def screenshot_html(
    html_path, png_path, size=(1280, 800), budget_ms: int = 8000, timeout: float = 60.0
) -> Path:
    """Render ``html_path`` in headless chromium and save a PNG.

    Parameters
    ----------
    html_path : path-like
        A self-contained HTML file (e.g. from :func:`wbmp.viz.save_html`).
    png_path : path-like
        Output PNG.
    size : (int, int)
        Window width and height, px.
    budget_ms : int
        Virtual time the page gets before the shot, ms.
    timeout : float
        Wall-clock limit, s.

    Returns
    -------
    Path
        ``png_path``.

    Raises
    ------
    WbmpError
        When no chromium is installed or it produced no image.
    """
    exe = find_chromium()
    if exe is None:
        raise WbmpError("no chromium found on PATH (Debian: apt-get install chromium)")
    html_path = Path(html_path).resolve()
    png_path = Path(png_path).resolve()
    png_path.parent.mkdir(parents=True, exist_ok=True)
    png_path.unlink(missing_ok=True)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="wbmp-chromium-") as profile:
        cmd = [
            exe,
            *HEADLESS_FLAGS,
            f"--user-data-dir={profile}",
            f"--screenshot={png_path}",
            f"--window-size={int(size[0])},{int(size[1])}",
            f"--virtual-time-budget={int(budget_ms)}",
            html_path.as_uri(),
        ]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise WbmpError(f"chromium took more than {timeout:.0f} s on {html_path}") from None
    if not png_path.is_file():
        tail = (proc.stderr or "").strip().splitlines()[-3:]
        msg = f"chromium wrote no screenshot (exit {proc.returncode}): {' | '.join(tail)}"
        raise WbmpError(msg)
    log.info("viz: screenshot %s in %.1f s", png_path, time.perf_counter() - t0)
    return png_path
