"""wbmp.viz: meshcat scenes of the robot, the map and the planned motion.

- :func:`show` — inline in Jupyter (static iframe) or into a given Visualizer
- :func:`save_html` — one self-contained offline HTML file
- :func:`serve` — live viewer on 127.0.0.1 until Ctrl-C
- :func:`scene_html` — HTML text of any scene (map-only with just a world)
- :func:`screenshot_html` — PNG of an HTML file via headless chromium
"""

from wbmp.viz.scene import SceneOptions, build_scene, map_data, save_html, scene_html, show
from wbmp.viz.screenshot import find_chromium, screenshot_html
from wbmp.viz.server import LocalServer, serve

__all__ = [
    "LocalServer",
    "SceneOptions",
    "build_scene",
    "find_chromium",
    "map_data",
    "save_html",
    "scene_html",
    "screenshot_html",
    "serve",
    "show",
]
