"""Offline meshcat scenes: record commands without a server, write static HTML.

A :class:`StaticWindow` stands in for meshcat's ``ViewerWindow``: it keeps the
scene tree exactly as ``meshcat-server`` does (``meshcat.servers.tree``; a new
``set_object`` clears the node's properties, ``delete`` drops a subtree) and
renders it into one HTML page holding the meshcat bundle (``main.min.js``) and
the msgpack commands, decoded synchronously so that they are applied in order.
No process, no port and no network access are needed, and the page opens
offline from ``file://``.
"""

from __future__ import annotations

import base64
import functools
from pathlib import Path

import meshcat
import umsgpack
from meshcat.servers.tree import SceneTree, find_node, walk

VIEWER_JS = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"

_TEMPLATE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; height: 100vh; overflow: hidden;}}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{bundle}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
function wbmpCommand(b64) {{
  var raw = atob(b64);
  var bytes = new Uint8Array(raw.length);
  for (var i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
  viewer.handle_command_bytearray(bytes);
}}
var wbmpScene = [
{commands}
];
for (var k = 0; k < wbmpScene.length; k++) wbmpCommand(wbmpScene[k]);
</script>
</body>
</html>
"""


@functools.lru_cache(maxsize=1)
def viewer_bundle() -> str:
    """The meshcat viewer JavaScript bundle (text, about 0.85 MB)."""
    return VIEWER_JS.read_text(encoding="utf-8")


class StaticWindow:
    """Server-less replacement for ``meshcat.visualizer.ViewerWindow``.

    Use as ``meshcat.Visualizer(window=StaticWindow())``; every ``set_object``,
    ``set_transform``, ``set_property``, ``set_animation`` and ``delete`` is kept
    in a scene tree, and :meth:`get_scene` returns the self-contained HTML.
    """

    web_url = None
    server_proc = None

    def __init__(self, title: str = "wbmp"):
        self.title = title
        self.tree = SceneTree()

    def send(self, command) -> None:
        """Apply one meshcat command (the object ``Visualizer`` hands over)."""
        data = command.lower()
        cmd = data["type"]
        path = [p for p in data["path"].split("/") if p]
        blob = umsgpack.packb(data)
        if cmd == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, path)
        if cmd == "set_object":
            node.object = blob
            node.properties = []
        elif cmd == "set_transform":
            node.transform = blob
        elif cmd == "set_property":
            node.properties.append(blob)
        elif cmd == "set_animation":
            node.animation = blob
        else:  # capture_image and friends need a browser
            raise NotImplementedError(f"a static scene cannot handle {cmd!r}")

    def blobs(self) -> list[bytes]:
        """Msgpack commands in the order the server would replay them."""
        out = []
        for node in walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                out.append(node.animation)
        return out

    def get_scene(self) -> str:
        """The scene as one self-contained HTML document (str)."""
        commands = ",\n".join('"' + base64.b64encode(b).decode("ascii") + '"' for b in self.blobs())
        return _TEMPLATE.format(title=self.title, bundle=viewer_bundle(), commands=commands)

    def close(self) -> None:
        """Nothing to release (API parity with a live window)."""


def static_visualizer(title: str = "wbmp") -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` that records into a :class:`StaticWindow`."""
    return meshcat.Visualizer(window=StaticWindow(title))


def html_of(vis: meshcat.Visualizer) -> str:
    """Static HTML of a visualizer (static or live: a live one asks its server)."""
    return vis.static_html()
