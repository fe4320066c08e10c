"""``python -m wbmp.viz._server_main``: meshcat-server listening on one address only.

meshcat 0.3.2's ``ZMQWebSocketBridge`` binds its ZeroMQ socket to ``host``
but its HTTP/WebSocket server (``app.listen(port)``) to every interface; this
entry point passes ``address=host`` to ``listen`` as well. It prints the same
``zmq_url=`` / ``web_url=`` lines as ``meshcat-server`` on stdout.
"""

from __future__ import annotations

import argparse
import functools

from meshcat.servers.zmqserver import ZMQWebSocketBridge


class LocalBridge(ZMQWebSocketBridge):
    """A ``ZMQWebSocketBridge`` whose web server listens on ``host`` only."""

    def make_app(self):
        app = super().make_app()
        app.listen = functools.partial(app.listen, address=self.host)
        return app


def main(argv=None) -> None:
    """Parse ``--host``, ``--zmq-url``, ``--port``; serve until killed."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--zmq-url", default=None)
    parser.add_argument("--port", type=int, default=None)
    args = parser.parse_args(argv)
    bridge = LocalBridge(zmq_url=args.zmq_url, host=args.host, port=args.port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)  # noqa: T201 - protocol with the parent
    print(f"web_url={bridge.web_url}", flush=True)  # noqa: T201
    bridge.run()


if __name__ == "__main__":
    main()
