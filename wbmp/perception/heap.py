"""Keep freed heap memory in the process while frames are rendered and fused.

A Kinect frame's pipeline (render, noise, fusion, back-projection) allocates and frees
tens of MB of temporary numpy arrays. With glibc's default ``M_TOP_PAD`` the freed top
of the heap goes back to the kernel after each frame, so the next frame page-faults
the same memory in again: 4 000–16 000 minor faults a frame, about a third of its CPU
time in a seven-view room. :func:`retain_heap` raises ``M_TOP_PAD`` (``mallopt``), so
that up to ``pad`` bytes stay mapped when the heap is trimmed. The pages are reused
instead of faulted in again, and the process keeps at most that much more resident
memory. The setting is process-wide. It is made once, on the first frame, and only
where glibc provides ``mallopt``; elsewhere nothing changes.
"""

from __future__ import annotations

import ctypes
import logging

log = logging.getLogger("wbmp")

#: glibc's ``M_TOP_PAD`` parameter number (malloc.h)
_M_TOP_PAD = -2
#: bytes of heap kept past its top (a few frames' temporaries)
PAD = 64 << 20
_done: list = []


def retain_heap(pad: int = PAD) -> bool:
    """Ask glibc to keep ``pad`` bytes past the heap top (once per process); True if set."""
    if _done:
        return _done[0]
    ok = False
    try:
        libc = ctypes.CDLL(None)
        if hasattr(libc, "gnu_get_libc_version") and hasattr(libc, "mallopt"):
            ok = bool(libc.mallopt(ctypes.c_int(_M_TOP_PAD), ctypes.c_int(int(pad))))
    except (OSError, AttributeError, ValueError):
        ok = False
    log.debug("heap top pad %s", f"set to {pad} bytes" if ok else "unchanged (no glibc)")
    _done.append(ok)
    return ok
