"""A live meshcat viewer bound to 127.0.0.1 (docs/design.md §5: never every interface).

:class:`LocalServer` runs :mod:`wbmp.viz._server_main` as a child process (its
own session, killed on :meth:`LocalServer.close`, on context exit and at
interpreter exit) and connects a ``meshcat.Visualizer`` to it.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import logging
import os
import signal
import subprocess
import sys
import threading
import time
from urllib.parse import urlparse

import meshcat

from wbmp.errors import WbmpError
from wbmp.viz.scene import build_scene

log = logging.getLogger("wbmp")

LOCALHOST = "127.0.0.1"


class LocalServer:
    """meshcat server + visualizer on the loopback interface.

    Parameters
    ----------
    host : str
        Address both the ZeroMQ and the HTTP/WebSocket sockets bind to.
    port : int, optional
        HTTP port (default: the first free one from 7000).
    timeout : float
        Seconds to wait for the server to start.

    Attributes
    ----------
    vis : meshcat.Visualizer
    url : str
        ``http://127.0.0.1:PORT/static/``
    zmq_url : str
    proc : subprocess.Popen
    """

    def __init__(self, host: str = LOCALHOST, port: int | None = None, timeout: float = 20.0):
        args = [sys.executable, "-u", "-m", "wbmp.viz._server_main", "--host", host]
        if port is not None:
            args += ["--port", str(int(port))]
        self.proc = subprocess.Popen(
            args,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=dict(os.environ),
            start_new_session=True,
        )
        atexit.register(self.close)
        lines = {}
        t0 = time.monotonic()
        while len(lines) < 2:
            line = self.proc.stdout.readline().decode("utf-8", "replace").strip()
            if "=" in line:
                key, value = line.split("=", 1)
                lines[key] = value
            if self.proc.poll() is not None or time.monotonic() - t0 > timeout:
                self.close()
                raise WbmpError("the meshcat server did not start")
        self.zmq_url, self.url = lines["zmq_url"], lines["web_url"]
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            self.vis = meshcat.Visualizer(zmq_url=self.zmq_url)
        log.info("viz: meshcat server at %s (pid %d)", self.url, self.proc.pid)

    @property
    def port(self) -> int:
        """HTTP port of the viewer."""
        return int(urlparse(self.url).port)

    def close(self) -> None:
        """Stop the server process (idempotent)."""
        proc = getattr(self, "proc", None)
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
        if proc is not None and proc.stdout is not None:
            proc.stdout.close()
        with contextlib.suppress(Exception):
            atexit.unregister(self.close)

    def __enter__(self) -> LocalServer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def serve(solution=None, world=None, robot=None, block: bool = True, **kwargs):
    """Build the scene in a live viewer on 127.0.0.1 and keep it until Ctrl-C.

    Parameters
    ----------
    solution, world, robot
        As for :func:`wbmp.viz.show`.
    block : bool
        Wait for Ctrl-C, then stop the server and return the URL. With
        ``block=False`` the running :class:`LocalServer` is returned instead
        (the caller closes it).
    kwargs
        ``port`` goes to :class:`LocalServer`, the rest to
        :func:`wbmp.viz.scene.build_scene`.

    Returns
    -------
    str or LocalServer
    """

    server = LocalServer(port=kwargs.pop("port", None))
    try:
        build_scene(server.vis, solution, world, robot, **kwargs)
    except BaseException:
        server.close()
        raise
    log.warning("wbmp viewer: open %s (Ctrl-C to stop)", server.url)
    if not block:
        return server
    restore = _interrupt_on_signals()
    try:
        while server.proc.poll() is None:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    finally:
        server.close()
        restore()
    return server.url


def _interrupt_on_signals():
    """Make SIGINT and SIGTERM raise KeyboardInterrupt (main thread only); returns a restorer.

    A process started in the background by a shell inherits an ignored SIGINT,
    and service managers stop with SIGTERM: both must still shut the server down.
    """

    if threading.current_thread() is not threading.main_thread():
        return lambda: None

    def _raise(signum, frame):
        raise KeyboardInterrupt

    old = {sig: signal.signal(sig, _raise) for sig in (signal.SIGINT, signal.SIGTERM)}

    def restore():
        for sig, handler in old.items():
            signal.signal(sig, handler)

    return restore
