"""Regenerate the walkthrough notebooks (committed without outputs).

    python notebooks/_build_notebooks.py            # write notebooks/*.ipynb
    python notebooks/_build_notebooks.py --execute  # also run them here (outputs kept locally)

``tests/test_notebooks.py`` executes the committed notebooks with nbclient.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

# Shared first code cell: find the repository whatever the working directory is.
SETUP = """\
%matplotlib inline
import numpy as np
import matplotlib.pyplot as plt
from IPython.display import display

import wbmp
from wbmp.paths import ROOT   # repository root (package installed with `pip install -e .`)

plt.rcParams.update({"figure.dpi": 80, "figure.figsize": (9, 3.5), "axes.grid": True})
rng = np.random.default_rng(0)   # every random choice below is seeded
print("wbmp", wbmp.__version__, "from", ROOT)"""


def md(text):
    return new_markdown_cell(text.strip("\n"))


def code(text):
    return new_code_cell(text.strip("\n"))


# --------------------------------------------------------------------------------------
# 01 quickstart
# --------------------------------------------------------------------------------------
NB01 = [
    md("""
# 01 — Quickstart: load a problem, plan, look at the motion

`wbmp` plans one collision-free reaching motion for the RobuTER/ULM mobile
manipulator: the differential-drive base and the 6-axis ULM arm move together
(9 joints, order `[base_x, base_y, base_theta, ulm_q1 … ulm_q6]`, SI units).

This notebook takes a bundled problem file, plans it, prints the result,
shows the motion in an embedded 3-D viewer and plots the joint, velocity and
wheel-speed profiles and the base route over the map.
"""),
    code(SETUP),
    md("""
## 1. Load a problem

A problem is a YAML file (docs/design.md §3): start pose, goal (a tool position here),
the world (bounds, voxel size, obstacles) and planner options. This one uses
`sensing: exact` — the obstacles are voxelised directly, no simulated Kinect —
so it plans in a few seconds. `load_problem` checks every field and raises an
`InputError` naming the file and field when something is wrong.
"""),
    code("""
from wbmp.problem import load_problem

candidates = [ROOT / "problems" / "open_room.yaml", ROOT / "tests" / "data" / "problems" / "minimal.yaml"]
problem_path = next(p for p in candidates if p.is_file())
problem = load_problem(problem_path)
# IPOPT gets the time left of options.time_limit: a generous limit keeps the result the same on a busy machine
problem = problem.with_options(time_limit=60.0)
print(problem.summary())"""),
    md("""
## 2. Plan

`wbmp.planning.plan` runs the whole pipeline: map + signed distance field →
whole-body goal search → lattice seed for the base route → CasADi/IPOPT
trajectory optimisation → TOPP-RA time parameterisation → verification of the
sampled motion with coal against the map and the true obstacles. It never
raises on a planning failure; `solution.status` says what happened.
"""),
    code("""
from wbmp.planning import plan

solution = plan(problem)
print("status:", solution.status, solution.message)
assert solution.success, solution.message"""),
    md("""
## 3. The result in numbers

`solution.metrics` are measured on the final, time-parameterised motion
(clearance by coal on the full collision geometry, not copied from the
optimiser); `solution.timing_s` is wall-clock time per stage;
`solution.end_effector` compares the reached tool point with the target.
"""),
    code("""
m, t, ee = solution.metrics, solution.timing_s, solution.end_effector
print(f"motion time          {m.motion_time_s:7.2f} s")
print(f"base path length     {m.base_path_length_m:7.2f} m")
print(f"arm path length      {m.arm_path_length_rad:7.2f} rad")
print(f"min clearance        {m.min_clearance_m * 1000:7.1f} mm  (asked for {problem.options.clearance * 1000:.0f} mm)")
print(f"tool position error  {ee.position_error_m * 1000:7.3f} mm  (tolerance {problem.goal.end_effector.position_tolerance * 1000:.0f} mm)")
print(f"max lateral speed    {m.max_lateral_speed_mps:7.1e} m/s (a diff-drive base cannot slide sideways)")
print()
print("planning time per stage:")
for stage, seconds in t.to_dict().items():
    print(f"  {stage:18s} {seconds:6.3f} s")"""),
    md("""
## 4. View it

`wbmp.viz.show` builds a meshcat scene (robot, occupied voxels, true obstacles
drawn translucent, target, base and tool paths, the animation) and returns it as
an inline `<iframe>`: it needs no server and stays in a saved notebook. Use the
animation controls at the top right to play the motion; `wbmp.viz.save_html`
writes the same scene to one offline HTML file.
"""),
    code("""
import wbmp.viz

view = wbmp.viz.show(solution, height=450)
display(view)"""),
    md("""
## 5. Joint profiles

`solution.trajectory` is sampled every `options.sample_dt` (10 ms): `t` (M,),
`q`, `qd`, `qdd` (M, 9). The dashed lines are the robot's velocity limits that
TOPP-RA respected.
"""),
    code("""
from wbmp.robot import load_robot

robot = load_robot(problem.robot)
tr = solution.trajectory
names = solution.joint_names
lim = robot.limits

fig, ax = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
for j in range(3):
    ax[0, 0].plot(tr.t, tr.q[:, j], label=names[j])
    ax[1, 0].plot(tr.t, tr.qd[:, j], label=names[j])
for j in range(3, 9):
    ax[0, 1].plot(tr.t, tr.q[:, j], label=names[j])
    ax[1, 1].plot(tr.t, tr.qd[:, j], label=names[j])
ax[1, 1].axhline(max(lim.arm_speed), ls="--", c="k", lw=0.8)
ax[1, 1].axhline(-max(lim.arm_speed), ls="--", c="k", lw=0.8)
ax[0, 0].set(title="base pose", ylabel="position (m, rad)")
ax[0, 1].set(title="arm joints", ylabel="angle (rad)")
ax[1, 0].set(ylabel="velocity (m/s, rad/s)", xlabel="t (s)")
ax[1, 1].set(ylabel="velocity (rad/s)", xlabel="t (s)")
for a in ax.ravel():
    a.legend(fontsize=7, ncol=2)
fig.tight_layout()
plt.show()"""),
    md("""
## 6. Base commands and wheel speeds

`trajectory.base_cmd` holds what a diff-drive controller needs: forward speed
`v` (m/s), yaw rate `omega` (rad/s) and the wheel speeds (rad/s,
`(v ∓ l·ω) / r` with half-track `l` = 0.28 m and wheel radius `r` = 0.125 m).
The dashed line is the rim-speed limit expressed as a wheel speed.
"""),
    code("""
cmd = tr.base_cmd
wheel_limit = lim.wheel_rim_speed / robot.wheel_radius   # rad/s
fig, ax = plt.subplots(1, 2, figsize=(11, 3.5), sharex=True)
ax[0].plot(tr.t, cmd.v, label="v (m/s)")
ax[0].plot(tr.t, cmd.omega, label="ω (rad/s)")
ax[0].set(title="base command", xlabel="t (s)")
ax[1].plot(tr.t, cmd.wheel_left, label="left wheel")
ax[1].plot(tr.t, cmd.wheel_right, label="right wheel")
for s in (1, -1):
    ax[1].axhline(s * wheel_limit, ls="--", c="k", lw=0.8)
ax[1].set(title="wheel speeds", xlabel="t (s)", ylabel="rad/s")
for a in ax:
    a.legend(fontsize=8)
fig.tight_layout()
plt.show()
peak = max(np.abs(cmd.wheel_left).max(), np.abs(cmd.wheel_right).max())
print(f"peak wheel speed {peak:.2f} rad/s of {wheel_limit:.2f} rad/s allowed")
assert peak <= wheel_limit * 1.01"""),
    md("""
## 7. The base route over the map

`solution.world` is the World the planner used: a 3-D occupancy grid and its
signed distance field. `slice_grid` collapses the height band the base body
occupies (0.05–0.45 m) into a 2-D map; over it we draw the base route, the base
footprint (`robot.base_box`) at the start and the end, the tool path and the
target.
"""),
    code("""
from wbmp.perception import slice_grid

world = solution.world
band = slice_grid(world.grid, (0.05, 0.45))          # (nx, ny): 1 occupied, 0 free, -1 unknown
(x0, y0, _), (x1, y1, _) = world.bounds

def footprint(q):
    lo, hi = robot.base_box
    c = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]], [lo[0], lo[1]]])
    R = np.array([[np.cos(q[2]), -np.sin(q[2])], [np.sin(q[2]), np.cos(q[2])]])
    return c @ R.T + q[:2]

tool = np.array([robot.tool_pose(q)[:3, 3] for q in tr.q[::5]])
from matplotlib.colors import ListedColormap

states = ListedColormap(["#c8c8c8", "white", "black"])     # unknown, free, occupied
fig, ax = plt.subplots(figsize=(8, 6))
ax.imshow(band.T, origin="lower", extent=(x0, x1, y0, y1), cmap=states, vmin=-1, vmax=1)
ax.grid(False)
ax.plot(tr.q[:, 0], tr.q[:, 1], "b-", lw=2, label="base route")
for q, c, lab in ((tr.q[0], "g", "start footprint"), (tr.q[-1], "r", "end footprint")):
    f = footprint(q)
    ax.plot(f[:, 0], f[:, 1], c, lw=1.5, label=lab)
ax.plot(tool[:, 0], tool[:, 1], "m:", lw=1.5, label="tool path")
ax.plot(*ee.target[:2], "r*", ms=14, label="target")
ax.set(xlabel="x (m)", ylabel="y (m)", title=f"{problem.name}: occupancy at 0.05–0.45 m", aspect="equal")
ax.legend(loc="upper left", fontsize=8)
plt.show()"""),
    md("""
## Next

- `wbmp solve problems/open_room.yaml -o solution.json --csv traj.csv --html view.html`
  does the same from the shell.
- `02_kinect_to_sdf.ipynb`: how real Kinect depth frames become the map.
- `03_python_api.ipynb`: problems built in code, options, failures.
"""),
]

# --------------------------------------------------------------------------------------
# 02 Kinect to SDF
# --------------------------------------------------------------------------------------
NB02 = [
    md("""
# 02 — From Kinect depth frames to a signed distance field

The planner keeps the robot away from obstacles with a signed distance field
(SDF) computed from a 3-D occupancy grid, and the grid is built from depth
frames. This notebook walks through each step on **five real Kinect v1 frames**
(slambook2 ch5, shipped in `problems/data/kinect_room/`, with camera poses in a
level world frame: z up, floor at z = 0), then renders a **simulated** Kinect
frame of a primitive scene with the disparity noise model.
"""),
    code(SETUP),
    md("""
## 1. Read the depth frames and camera poses

The depth images are 16-bit PGM in millimetres (0 = no return); `read_depth`
returns metres. `read_pose_list` reads `tx ty tz qx qy qz qw` lines as (N, 4, 4)
camera-to-world transforms of the optical frame (x right, y down, z forward).
The intrinsics are the data set's own (fx = 518, fy = 519, cx = 325.5, cy = 253.5),
with the Kinect v1's valid range 0.8–4.0 m.
"""),
    code("""
from wbmp.perception import KinectIntrinsics, read_depth, read_pose_list

DATA = ROOT / "problems" / "data" / "kinect_room"
intr = KinectIntrinsics(fx=518.0, fy=519.0, cx=325.5, cy=253.5)
poses, _ = read_pose_list(DATA / "poses_level.txt")                 # (5, 4, 4)
depths = [read_depth(DATA / "depth" / f"{i + 1}.pgm") for i in range(len(poses))]
print(len(depths), "frames of", depths[0].shape, "px; camera heights",
      np.round(poses[:, 2, 3], 2).tolist(), "m")"""),
    code("""
d = depths[0]
valid = (d >= intr.min_range) & (d <= intr.max_range)
fig, ax = plt.subplots(1, 2, figsize=(11, 3.8), gridspec_kw={"width_ratios": [1.4, 1]})
im = ax[0].imshow(np.where(d > 0, d, np.nan), cmap="viridis")
fig.colorbar(im, ax=ax[0], label="depth Z (m)")
ax[0].set(title="frame 1 (white: no return)", xlabel="u (px)", ylabel="v (px)")
ax[0].grid(False)
ax[1].hist(d[d > 0].ravel(), bins=80, color="0.4")
ax[1].axvspan(intr.min_range, intr.max_range, color="g", alpha=0.15, label="valid 0.8–4.0 m")
ax[1].set(title="depth histogram", xlabel="Z (m)", ylabel="pixels")
ax[1].legend()
fig.tight_layout()
plt.show()
print(f"no return: {np.mean(d == 0):.1%} of pixels; in range: {valid.mean():.1%}")"""),
    md("""
## 2. Back-project to point clouds

`backproject` applies the pinhole model (thesis eq. 3.6, P = Z·K⁻¹·[u, v, 1]ᵀ)
to the valid pixels and moves the points into the world with the camera pose.
Seen from above the five clouds overlap into one room; the arrows are the camera
headings.
"""),
    code("""
from wbmp.perception import backproject

clouds = [backproject(d, intr, T) for d, T in zip(depths, poses)]
cloud = np.vstack(clouds)
print(f"{len(cloud):,} points; x {cloud[:, 0].min():.2f}..{cloud[:, 0].max():.2f}, "
      f"y {cloud[:, 1].min():.2f}..{cloud[:, 1].max():.2f}, z {cloud[:, 2].min():.2f}..{cloud[:, 2].max():.2f} m")

sub = cloud[rng.choice(len(cloud), 40000, replace=False)]
fig, ax = plt.subplots(figsize=(7, 6))
sc = ax.scatter(sub[:, 0], sub[:, 1], c=sub[:, 2], s=0.5, cmap="turbo", vmin=0, vmax=2)
fig.colorbar(sc, label="height z (m)")
ax.quiver(poses[:, 0, 3], poses[:, 1, 3], poses[:, 0, 2], poses[:, 1, 2], color="k", scale=8, label="cameras")
ax.set(xlabel="x (m)", ylabel="y (m)", title="fused cloud, top view", aspect="equal")
ax.legend(loc="lower right")
plt.show()"""),
    md("""
## 3. Floor plane

The planner drives on z = 0, so the data's world frame must be level. The shipped
`poses_level.txt` was made by `wbmp.perception.align.level_frame_from_frames`:
RANSAC (`fit_plane_ransac`, hypotheses limited to normals near the cameras' up
direction, then least squares on the inliers) on the fused cloud, then a frame
change that maps the floor to z = 0. Fitting again in the level frame must give
n ≈ (0, 0, 1) and d ≈ 0; the same fit in the data set's original frame
(`pose.txt`) shows how tilted that frame is.
"""),
    code("""
from wbmp.perception import fit_plane_ransac

n, dist, inliers = fit_plane_ransac(cloud, threshold=0.03, seed=0, normal_hint=[0, 0, 1])
tilt = np.degrees(np.arccos(abs(n[2])))
print(f"level frame:    n = {np.round(n, 4)}, d = {dist:+.4f} m, tilt {tilt:.2f} deg, "
      f"{inliers.mean():.1%} of the points on the floor")
assert tilt < 1.0 and abs(dist) < 0.02

raw_poses, _ = read_pose_list(DATA / "pose.txt")
raw = np.vstack([backproject(d, intr, T) for d, T in zip(depths, raw_poses)])
up = -raw_poses[:, :3, 1].mean(axis=0)                  # optical y points down
n_raw, d_raw, _ = fit_plane_ransac(raw, threshold=0.03, seed=0, normal_hint=up)
print(f"original frame: n = {np.round(n_raw, 4)}, d = {d_raw:+.4f} m, "
      f"tilt {np.degrees(np.arccos(abs(n_raw @ [0, 0, 1]))):.1f} deg from its z axis")

fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
ax[0].hist(cloud[:, 2], bins=np.arange(-0.2, 2.2, 0.02), color="0.4")
ax[0].axvspan(-0.03, 0.03, color="g", alpha=0.3, label="floor inliers (±3 cm)")
ax[0].set(xlabel="z (m)", ylabel="points", title="heights in the level frame", yscale="log")
ax[0].legend()
side = np.flatnonzero(inliers)[:: max(1, inliers.sum() // 5000)]
ax[1].scatter(cloud[side, 0], cloud[side, 2] * 1000, s=1)
ax[1].set(xlabel="x (m)", ylabel="z (mm)", title="floor inliers, side view")
fig.tight_layout()
plt.show()"""),
    md("""
## 4. Occupancy grid

`OccupancyGrid` stores log-odds per 5 cm voxel. `integrate_depth` casts each
frame projectively: voxels in front of the measured depth become free (a miss),
the voxels holding the returns become occupied (a hit). Returns below
`floor_height` = 0.05 m are not inserted (the floor is not an obstacle), readings
beyond 4 m only clear space. States: 1 occupied, 0 free, −1 unknown (never seen).
"""),
    code("""
import time
from wbmp.perception import OccupancyGrid

bounds = [[0, 0, 0], [6.5, 6.0, 2.0]]
grid = OccupancyGrid.from_bounds(bounds, 0.05)
t0 = time.perf_counter()
for d, T in zip(depths, poses):
    grid.integrate_depth(d, intr, T, floor_height=0.05)
print(f"{grid.shape} voxels, {len(depths)} frames integrated in {time.perf_counter() - t0:.2f} s")
print(grid.counts())"""),
    code("""
from matplotlib.colors import ListedColormap

state = grid.state()
zc = grid.axis_centres(2)
cmap3 = ListedColormap(["#c8c8c8", "white", "black"])      # unknown, free, occupied
ext = (0, 6.5, 0, 6.0)
heights = (0.3, 0.8, 1.4)
fig, ax = plt.subplots(1, 3, figsize=(13, 4.2))
for a, h in zip(ax, heights):
    k = int(np.argmin(abs(zc - h)))
    a.imshow(state[:, :, k].T, origin="lower", extent=ext, cmap=cmap3, vmin=-1, vmax=1)
    a.plot(poses[:, 0, 3], poses[:, 1, 3], "r^", ms=5)
    a.set(title=f"z = {zc[k]:.3f} m", xlabel="x (m)", aspect="equal")
    a.grid(False)
ax[0].set_ylabel("y (m)")
fig.suptitle("occupancy slices (black occupied, white free, grey unknown; red: cameras)")
fig.tight_layout()
plt.show()"""),
    md("""
## 5. Signed distance field

`SignedDistanceField.from_occupancy` turns an obstacle mask into metres to the
nearest obstacle surface (> 0 outside, < 0 inside), queried with exact trilinear
interpolation (`sdf.query`, `sdf.query_with_gradient`). Here unknown voxels
count as free — a problem chooses with `world.unknown: free | occupied`.
The contours are drawn at the distances the planner cares about (the 5 cm
default clearance, then 0.25 and 0.5 m).
"""),
    code("""
from matplotlib.colors import TwoSlopeNorm
from wbmp.perception import SignedDistanceField

t0 = time.perf_counter()
sdf = SignedDistanceField.from_occupancy(grid.occupied_mask(unknown_as="free"), grid.origin, grid.resolution)
print(f"SDF {sdf.values.shape} in {time.perf_counter() - t0:.2f} s, "
      f"range {sdf.values.min():.2f} .. {sdf.values.max():.2f} m")

xs, ys = sdf.axis_centres(0), sdf.axis_centres(1)
X, Y = np.meshgrid(xs, ys, indexing="ij")
fig, ax = plt.subplots(1, 3, figsize=(13, 4.2))
for a, h in zip(ax, heights):
    P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, h)], axis=1)
    D = sdf.query(P).reshape(X.shape)
    im = a.imshow(D.T, origin="lower", extent=ext, cmap="RdBu", norm=TwoSlopeNorm(vcenter=0.0, vmin=-0.3, vmax=1.0))
    cs = a.contour(X, Y, D, levels=[0.0, 0.05, 0.25, 0.5], colors=["k", "orange", "0.3", "0.6"], linewidths=0.8)
    a.clabel(cs, fmt="%.2f", fontsize=6)
    a.set(title=f"SDF at z = {h} m", xlabel="x (m)", aspect="equal")
    a.grid(False)
fig.colorbar(im, ax=ax, label="signed distance (m)", shrink=0.8)
ax[0].set_ylabel("y (m)")
plt.show()

p = poses[0, :3, 3]
dist, grad = sdf.query_with_gradient(p[None])
print(f"camera 1 at {np.round(p, 2)} m is {dist[0]:.2f} m from the nearest obstacle, "
      f"gradient {np.round(grad[0], 2)}")"""),
    md("""
## 6. The same in one call: `build_world`

The planner does all of the above from a problem's `world.depth_frames`
(`problems/data/kinect_room/depth_frames.yaml` is a ready block of that section).
`build_world` also keeps the floor layer out of the SDF unless it is known to be
occupied. Its grid matches ours voxel for voxel.
"""),
    code("""
import yaml
from wbmp.perception import build_world
from wbmp.problem import Problem

frames = yaml.safe_load((DATA / "depth_frames.yaml").read_text())["depth_frames"]
problem = Problem.from_dict(
    {
        "name": "kinect_room",
        "start": {"base": [1.5, 2.5, 0.0]},
        "goal": {"base": [2.0, 2.5, 0.0]},
        "world": {"bounds": bounds, "resolution": 0.05, "depth_frames": frames, "unknown": "free"},
    },
    source=ROOT / "problems" / "kinect_room.yaml",     # anchors the relative paths in `frames`
)
world = build_world(problem)
print({k: round(v, 3) for k, v in world.timings.items()}, "s")
same = np.mean(world.grid.state() == state)
print(f"states agree on {same:.4%} of the voxels")
assert same > 0.999"""),
    md("""
## 7. A simulated Kinect frame

For problems with primitive obstacles and `sensing: kinect`, the planner renders
depth frames from the robot's own Kinect (mounted 0.9 m high, pitched 20° down)
with `render_depth`: analytic ray casting on boxes, cylinders, spheres and the
floor, then the disparity noise model of `KinectNoise` (Khoshelham & Elberink 2012):
1/Z = c1·δ + c0 with Gaussian disparity noise σ_d = 0.5 units, rounded to whole
units. Pixels that hit nothing within 0.8–4 m read 0.
"""),
    code("""
from wbmp.perception import Box, Cylinder, KinectNoise, Sphere, render_depth
from wbmp.robot import load_robot
from wbmp.transforms import make_transform, rot_z

robot = load_robot("robuter_ulm")
T_cam = robot.camera_pose(robot.home(base=(0.0, 0.0, 0.0)))     # robot at the origin facing +x
scene = [
    Box(size=[0.8, 1.2, 0.75], T=make_transform(rot_z(0.3), [2.5, 0.4, 0.375])),
    Cylinder(radius=0.2, height=1.6, T=make_transform(np.eye(3), [2.0, -0.9, 0.8])),
    Sphere(radius=0.3, T=make_transform(np.eye(3), [3.3, -0.2, 1.1])),
]
kinect = KinectIntrinsics.from_any(robot.kinect)
clean = render_depth(scene, T_cam, kinect, noise=None)
noisy = render_depth(scene, T_cam, kinect, noise=KinectNoise(), seed=0)

fig, ax = plt.subplots(1, 2, figsize=(12, 4))
im = ax[0].imshow(np.where(noisy > 0, noisy, np.nan), cmap="viridis")
fig.colorbar(im, ax=ax[0], label="Z (m)")
ax[0].set(title="simulated noisy frame (robot Kinect)")
err = np.where((clean > 0) & (noisy > 0), noisy - clean, np.nan) * 1000
im = ax[1].imshow(err, cmap="RdBu", vmin=-40, vmax=40)
fig.colorbar(im, ax=ax[1], label="noisy − exact (mm)")
ax[1].set(title="depth error: grows with Z², steps from disparity rounding")
for a in ax:
    a.grid(False)
fig.tight_layout()
plt.show()"""),
    md("""
### σ(Z): the noise model against a measurement

The model's depth standard deviation is σ_Z = c1·σ_d·Z² (1.4 mm at 1 m, 2.3 cm
at 4 m). We check it by rendering a flat wall facing the camera at several
distances and measuring the spread of the noisy depth over the image. Rounding
the disparity adds its own uniform error (variance 1/12 unit²), so the measured
spread sits at √(σ_d² + 1/12)/σ_d ≈ 1.15 times the Gaussian part.
"""),
    code("""
noise = KinectNoise()
cam = make_transform(np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], float), [0, 0, 1.0])   # level camera looking along +x
Zs = np.arange(1.0, 3.51, 0.5)       # (at 4 m the noisy readings beyond max_range drop out)
measured = []
for i, Z in enumerate(Zs):
    wall = Box(size=[0.02, 20, 20], T=make_transform(np.eye(3), [Z + 0.01, 0, 1.0]))
    dn = render_depth([wall], cam, kinect, floor=False, noise=noise, seed=i)
    d0 = render_depth([wall], cam, kinect, floor=False, noise=None)
    ok = (dn > 0) & (d0 > 0)
    measured.append(np.std(dn[ok] - d0[ok]))
measured = np.array(measured)

zz = np.linspace(0.8, 4.0, 100)
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(zz, noise.sigma_z(zz) * 1000, label="model σ_Z = c1 σ_d Z²")
ax.plot(zz, noise.sigma_z(zz) * 1000 * np.sqrt(1 + 1 / 12 / noise.sigma_d**2), "--", label="with disparity rounding")
ax.plot(zz, noise.c1 * zz**2 * 1000, ":", label="depth step c1 Z²")
ax.plot(Zs, measured * 1000, "ko", label="measured on a rendered wall")
ax.set(xlabel="Z (m)", ylabel="mm", title="Kinect v1 depth noise")
ax.legend()
plt.show()
ratio = measured / noise.sigma_z(Zs)
print("measured / model:", np.round(ratio, 2))
assert np.all((ratio > 0.9) & (ratio < 1.4))"""),
]

# --------------------------------------------------------------------------------------
# 03 Python API
# --------------------------------------------------------------------------------------
NB03 = [
    md("""
# 03 — The Python API: problems in code, options, failures

Everything the `wbmp` command does is a plain Python call. This notebook builds a
problem from the dataclasses of `wbmp.problem`, solves it with a reusable
`Planner`, changes the clearance and compares the two motions, and shows how a
failure is reported.
"""),
    code(SETUP),
    md("""
## 1. A problem built in code

The same structure as a YAML file (docs/design.md §3), as frozen, validated
dataclasses: `Start`, `Goal` / `EndEffectorGoal`, `WorldSpec` with `ObstacleSpec`
primitives (poses `[x, y, z, qw, qx, qy, qz]`), `PlanOptions`. A 6 × 4 m room
with a table and a pillar between the robot and the target; `sensing: exact`
voxelises the obstacles directly (no simulated Kinect), which keeps it fast.
"""),
    code("""
from wbmp.problem import EndEffectorGoal, Goal, ObstacleSpec, PlanOptions, Problem, SensingSpec, Start, WorldSpec

def box(size, x, y):
    return ObstacleSpec(type="box", size=size, pose=[x, y, size[2] / 2, 1, 0, 0, 0])

walls = [box([6.0, 0.1, 2.0], 3.0, 0.05), box([6.0, 0.1, 2.0], 3.0, 3.95),
         box([0.1, 4.0, 2.0], 0.05, 2.0), box([0.1, 4.0, 2.0], 5.95, 2.0)]
table = box([0.8, 1.2, 0.75], 4.8, 2.0)
pillar = ObstacleSpec(type="cylinder", radius=0.25, height=2.0, pose=[2.8, 2.0, 1.0, 1, 0, 0, 0])

problem = Problem(
    name="table_behind_pillar",
    start=Start(base=[1.0, 2.0, 0.0], arm="home"),
    goal=Goal(end_effector=EndEffectorGoal(position=[4.3, 2.0, 1.0])),
    world=WorldSpec(bounds=[[0, 0, 0], [6, 4, 2]], resolution=0.05,
                    obstacles=(*walls, table, pillar), sensing=SensingSpec(mode="exact")),
    options=PlanOptions(clearance=0.05, time_limit=60.0, seed=0),
)
print(problem.summary())"""),
    md("""
`Problem.from_dict` reads the same content as plain data (what `yaml.safe_load`
of a problem file gives); `to_dict` goes the other way:
"""),
    code("""
same = Problem.from_dict(problem.to_dict())
print(same.goal.end_effector.position, len(same.world.obstacles), "obstacles,",
      "clearance", same.options.clearance, "m")"""),
    md("""
## 2. Solve with a reusable `Planner`

`Planner` keeps the robot model and its CasADi kinematics between calls, so a
second problem on the same robot skips that set-up. `plan(problem, world=...)`
also accepts a World already built for the same world spec, skipping the map
stage.
"""),
    code("""
from wbmp.planning import Planner

planner = Planner()
sol_a = planner.plan(problem)
print(sol_a.status, sol_a.message)
assert sol_a.success, sol_a.message
print(f"motion {sol_a.metrics.motion_time_s:.2f} s, planned in {sol_a.timing_s.total:.2f} s")"""),
    md("""
## 3. Ask for more clearance

`with_options` returns a copy with some options changed (problems are
immutable). The clearance is a hard constraint of the optimiser and is checked
again by verification: every part of the robot stays at least that far from
the map along the whole sampled motion. With 0.20 m instead of 0.05 m the route
past the pillar and the approach over the table change (the two routes may
even pass the pillar on different sides); the motion time can go either way, since the optimiser only needs *a* fast motion inside the tighter
free space. The map does not depend on the clearance, so the first solve's World
is reused, and the second solve is quicker than the first because the `Planner`
has its kinematics set up already.
"""),
    code("""
wide = problem.with_options(clearance=0.20)
sol_b = planner.plan(wide, world=sol_a.world)
print(sol_b.status, sol_b.message)
assert sol_b.success, sol_b.message
print(f"motion {sol_b.metrics.motion_time_s:.2f} s, planned in {sol_b.timing_s.total:.2f} s "
      f"(map stage {sol_b.timing_s.map:.2f} s: reused)")

print(f"\\n{'clearance asked':>16s} {'motion time':>12s} {'base path':>10s} {'min clearance':>14s}")
for p, s in ((problem, sol_a), (wide, sol_b)):
    m = s.metrics
    print(f"{p.options.clearance:14.2f} m {m.motion_time_s:10.2f} s {m.base_path_length_m:8.2f} m {m.min_clearance_m:12.3f} m")
assert sol_b.metrics.min_clearance_m >= 0.20 - 0.01 > sol_a.metrics.min_clearance_m"""),
    code("""
from wbmp.perception import slice_grid
from wbmp.robot import load_robot

robot = load_robot(problem.robot)
world = sol_a.world
from matplotlib.colors import ListedColormap

band = slice_grid(world.grid, (0.05, 0.45))           # 1 occupied, 0 free, -1 unknown
(x0, y0, _), (x1, y1, _) = world.bounds
states = ListedColormap(["#c8c8c8", "white", "black"])

fig, ax = plt.subplots(1, 2, figsize=(13, 4.5), gridspec_kw={"width_ratios": [1.3, 1]})
ax[0].imshow(band.T, origin="lower", extent=(x0, x1, y0, y1), cmap=states, vmin=-1, vmax=1)
ax[0].grid(False)
for s, c, lab in ((sol_a, "tab:blue", "clearance 0.05 m"), (sol_b, "tab:orange", "clearance 0.20 m")):
    q = s.trajectory.q
    tool = np.array([robot.tool_pose(qi)[:3, 3] for qi in q[::5]])
    ax[0].plot(q[:, 0], q[:, 1], "-", c=c, lw=2, label=f"base, {lab}")
    ax[0].plot(tool[:, 0], tool[:, 1], ":", c=c, lw=1.5, label=f"tool, {lab}")
    ax[1].plot(s.trajectory.t, s.trajectory.base_cmd.v, c=c, label=lab)
ax[0].plot(*problem.goal.end_effector.position[:2], "r*", ms=14, label="target")
ax[0].set(xlabel="x (m)", ylabel="y (m)", aspect="equal", title="routes over the 0.05–0.45 m occupancy slice")
ax[0].legend(fontsize=7, loc="lower left")
ax[1].set(xlabel="t (s)", ylabel="v (m/s)", title="base forward speed")
ax[1].legend()
fig.tight_layout()
plt.show()"""),
    md("""
The trajectory can be written for other tools: `sol_b.save("motion.json")`
(docs/design.md §4), `sol_b.to_csv("motion.csv")` (one row per 10 ms sample), and read
back with `Solution.load`:
"""),
    code("""
import json
from wbmp.solution import Solution

doc = json.loads(sol_b.to_json())
print(sorted(doc))
back = Solution.from_json(sol_b.to_json())
print(back.status, back.trajectory.q.shape, "samples x joints")"""),
    md("""
## 4. When there is no solution

`plan` does not raise when planning fails; it returns a `Solution` whose
`success` is False, whose `status` is one of the words of
`wbmp.solution.Status` and whose `message` explains it in words. Cheap checks
run first, so these come back quickly:

- the start pose overlaps an obstacle → `start_in_collision`,
- the target point lies inside an obstacle → `goal_in_collision`,
- the target is enclosed so no collision-free configuration reaches it (here: a
  closed cabinet around the target) → `unreachable_goal`.
"""),
    code("""
from wbmp.solution import Status

print("statuses:", ", ".join(Status.ALL))
cabinet = [box([0.9, 0.1, 1.2], 4.3, 1.55), box([0.9, 0.1, 1.2], 4.3, 2.45),      # sides
           box([0.1, 1.0, 1.2], 3.85, 2.0), box([0.1, 1.0, 1.2], 4.75, 2.0),
           ObstacleSpec(type="box", size=[1.0, 1.0, 0.1], pose=[4.3, 2.0, 1.25, 1, 0, 0, 0])]  # top
cases = {
    "start inside the pillar": problem.with_start(base=[2.8, 2.0, 0.0]),
    "target inside the table": problem.with_goal(end_effector=EndEffectorGoal(position=[4.8, 2.0, 0.5])),
    "target in a closed cabinet": problem.with_world(obstacles=(*walls, pillar, *cabinet)),
}
results = {}
for label, p in cases.items():
    s = planner.plan(p)
    results[label] = s.status
    print(f"{label:28s} success={s.success!s:5s} status={s.status:20s} ({s.timing_s.total:.2f} s) {s.message}")
assert results["start inside the pillar"] == Status.START_IN_COLLISION
assert results["target inside the table"] == Status.GOAL_IN_COLLISION
assert results["target in a closed cabinet"] == Status.UNREACHABLE_GOAL"""),
    md("""
A mistake in the problem itself is not a planning failure: the dataclasses
raise `wbmp.errors.InputError` at construction, naming the field (with the file
when read from YAML). The `wbmp solve` command turns it into one line on stderr
and exit code 2.
"""),
    code("""
from wbmp.errors import InputError

try:
    problem.with_start(base=[7.0, 2.0, 0.0])        # outside world.bounds
except InputError as exc:
    print("InputError:", exc)
try:
    PlanOptions(clearance=-0.1)
except InputError as exc:
    print("InputError:", exc)"""),
]

NOTEBOOKS = {
    "01_quickstart.ipynb": NB01,
    "02_kinect_to_sdf.ipynb": NB02,
    "03_python_api.ipynb": NB03,
}


def build() -> list[Path]:
    paths = []
    for name, cells in NOTEBOOKS.items():
        nb = new_notebook(cells=cells)
        for i, cell in enumerate(nb.cells):  # stable ids: regenerating gives no diff
            cell.id = f"{name[:2]}-{i:02d}"
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nb.metadata["language_info"] = {"name": "python"}
        path = HERE / name
        nbformat.write(nb, path)
        paths.append(path)
    return paths


def execute(path: Path):
    import time

    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    NotebookClient(nb, kernel_name="python3", timeout=300, resources={"metadata": {"path": str(HERE)}}).execute()
    return nb, time.perf_counter() - t0


if __name__ == "__main__":
    for p in build():
        print("wrote", p)
        if "--execute" in sys.argv:
            nb, dt = execute(p)
            out = p.with_suffix(".executed.ipynb")
            nbformat.write(nb, out)
            print(f"  executed in {dt:.1f} s -> {out} ({out.stat().st_size / 1e6:.2f} MB)")
