"""The user cache: things built once and kept between processes (a compiled optimiser).

Where: ``$WBMP_CACHE_DIR`` when set, else the platform's user cache directory
(``platformdirs.user_cache_dir("wbmp")``, e.g. ``~/.cache/wbmp`` on Linux). An entry is
a folder ``<kind>/<name>-<key>/`` whose key is a hash of everything the entry depends
on; it holds the artefact and a ``meta.json`` with the artefact's SHA-256 and the
key's inputs. Entries are written into a temporary folder and moved into place with
``os.replace``, so a reader never sees half an entry; an entry whose checksum or
metadata does not match is removed and rebuilt, never trusted. Clearing the cache is
deleting the folder (``wbmp model build --clear-cache`` does it).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

log = logging.getLogger("wbmp")

#: flags of the shared libraries the cache compiles (``-O1``: a third of ``-O2``'s
#: compile time for the same evaluation speed on these generated sources)
CFLAGS = ("-O1", "-fPIC", "-shared")


def cache_dir() -> Path:
    """The cache root: ``$WBMP_CACHE_DIR``, else the platform's user cache dir."""
    env = os.environ.get("WBMP_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    # lazy: platformdirs loads only without $WBMP_CACHE_DIR
    import platformdirs

    return Path(platformdirs.user_cache_dir("wbmp"))


def digest(parts: dict) -> str:
    """A 16-hex-digit key of a JSON-serialisable dict of inputs."""
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def c_compiler() -> str | None:
    """The C compiler to use (``$CC``, else ``cc``/``gcc`` on PATH), or None when there is none."""
    cc = os.environ.get("CC")
    candidates = [cc] if cc else ["cc", "gcc", "clang"]
    for c in candidates:
        path = shutil.which(c)
        if path:
            return path
    return None


def entry_dir(kind: str, name: str, parts: dict) -> Path:
    """Folder of the cache entry ``name`` of ``kind`` for the key inputs ``parts``."""
    return cache_dir() / kind / f"{name}-{digest(parts)}"


def load_entry(kind: str, name: str, parts: dict, artefact: str) -> tuple[Path, dict] | None:
    """The artefact's path and metadata when a valid entry exists, else None.

    An entry whose metadata names other inputs or whose checksum does not match is
    removed (and logged) so that the caller rebuilds it.
    """
    d = entry_dir(kind, name, parts)
    meta_path, art = d / "meta.json", d / artefact
    if not meta_path.exists():
        return None
    try:
        meta = json.loads(meta_path.read_text())
        ok = meta.get("key") == json.loads(json.dumps(parts, default=str)) and meta.get(
            "sha256"
        ) == file_sha256(art)
    except (OSError, ValueError):
        ok = False
    if not ok:
        log.warning("cache entry %s is corrupted or stale: rebuilding it", d)
        remove_entry(d)
        return None
    return art, meta


def remove_entry(d: Path) -> None:
    """Remove one cache entry folder (missing is fine)."""
    shutil.rmtree(d, ignore_errors=True)


def store_entry(kind: str, name: str, parts: dict, files: dict, artefact: str, extra: dict) -> Path:
    """Write an entry atomically: ``files`` (name -> source Path) are copied into a
    temporary folder beside the entry, ``meta.json`` (checksum of ``artefact``, the key
    inputs and ``extra``) is added, and the folder is moved into place."""
    d = entry_dir(kind, name, parts)
    d.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{d.name}.", dir=d.parent))
    try:
        for fname, src in files.items():
            shutil.copyfile(src, tmp / fname)
        meta = {"key": parts, "sha256": file_sha256(tmp / artefact), **extra}
        (tmp / "meta.json").write_text(json.dumps(meta, default=str))
        remove_entry(d)
        os.replace(tmp, d)
    except OSError:
        shutil.rmtree(tmp, ignore_errors=True)
        if not (d / "meta.json").exists():  # another process may have won the race
            raise
    return d


def compile_shared(c_file: Path, out: Path, cc: str) -> float:
    """Compile ``c_file`` into the shared library ``out`` with ``cc``; the seconds it took.

    Raises
    ------
    RuntimeError
        When the compiler fails (its stderr is in the message).
    """
    t0 = time.perf_counter()
    cmd = [cc, *CFLAGS, str(c_file), "-o", str(out), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {res.stderr.strip()[:500]}")
    return time.perf_counter() - t0


def clear(kind: str | None = None) -> Path:
    """Delete the cache (or one ``kind`` of it); the folder removed."""
    d = cache_dir() if kind is None else cache_dir() / kind
    shutil.rmtree(d, ignore_errors=True)
    return d
