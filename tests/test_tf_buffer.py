"""The tf buffer: chains through the frame tree, interpolation between samples, no extrapolation."""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.perception.tf_buffer import TfBuffer, slerp_wxyz
from wbmp.transforms import make_transform, matrix_to_quat_wxyz, rot_x, rot_y, rot_z, rotation_angle

S = 10**9


def add(tf, parent, child, t, T, static=False):
    tf.add(parent, child, t, T[:3, 3], matrix_to_quat_wxyz(T[:3, :3]), static)


def test_slerp_turns_at_a_constant_rate_on_the_shorter_arc():
    q0 = matrix_to_quat_wxyz(rot_z(0.2))
    q1 = matrix_to_quat_wxyz(rot_z(1.4))
    for u in (0.0, 0.25, 0.5, 1.0):
        q = slerp_wxyz(q0, q1, u)
        assert rotation_angle(rot_z(0.2 + 1.2 * u), _R(q)) < 1e-12
    # -q1 is the same rotation: still the 1.2 rad arc, not the 2 pi - 1.2 one
    assert rotation_angle(rot_z(0.8), _R(slerp_wxyz(q0, -q1, 0.5))) < 1e-12


def _R(q):
    from wbmp.transforms import quat_wxyz_to_matrix

    return quat_wxyz_to_matrix(q)


def test_a_dynamic_edge_is_interpolated_and_never_extrapolated():
    tf = TfBuffer()
    add(tf, "odom", "base_link", 10 * S, make_transform(rot_z(0.0), [0, 0, 0]))
    add(tf, "odom", "base_link", 12 * S, make_transform(rot_z(1.0), [2.0, -1.0, 0]))
    T, why = tf.lookup("odom", "base_link", 11 * S + S // 2)  # 3/4 of the way
    assert why is None
    np.testing.assert_allclose(T[:3, 3], [1.5, -0.75, 0.0], atol=1e-12)
    assert rotation_angle(T[:3, :3], rot_z(0.75)) < 1e-12
    T, why = tf.lookup("odom", "base_link", 12 * S)  # the last sample itself
    np.testing.assert_allclose(T[:3, 3], [2.0, -1.0, 0.0], atol=1e-12)
    for t in (10 * S - 1, 12 * S + 1):
        T, why = tf.lookup("odom", "base_link", t)
        assert T is None and "outside the samples" in why


def test_a_chain_with_static_links_from_either_end_and_across_branches():
    tf = TfBuffer()
    T_mo = make_transform(rot_z(0.3), [1.0, 2.0, 0.0])
    T_ob = make_transform(rot_z(-0.7), [0.5, 0.1, 0.0])
    T_bc = make_transform(rot_y(0.35), [0.5, 0.0, 0.9])
    T_cl = make_transform(rot_x(-np.pi / 2) @ rot_z(-np.pi / 2))
    T_bl = make_transform(rot_z(np.pi), [-0.3, 0.0, 0.2])  # a second branch: a lidar
    add(tf, "map", "odom", 0, T_mo)
    add(tf, "map", "odom", 5 * S, T_mo)
    add(tf, "/odom", "base_link", 0, T_ob)  # ROS 1 leading slash: the same frame
    add(tf, "odom", "base_link", 5 * S, T_ob)
    add(tf, "base_link", "camera_link", 0, T_bc, static=True)
    add(tf, "camera_link", "camera_depth_optical_frame", 0, T_cl, static=True)
    add(tf, "base_link", "laser", 0, T_bl, static=True)
    truth = T_mo @ T_ob @ T_bc @ T_cl
    T, _ = tf.lookup("map", "camera_depth_optical_frame", 2 * S)
    np.testing.assert_allclose(T, truth, atol=1e-12)
    T, _ = tf.lookup("camera_depth_optical_frame", "map", 2 * S)
    np.testing.assert_allclose(T, np.linalg.inv(truth), atol=1e-12)
    T, _ = tf.lookup("laser", "camera_depth_optical_frame", 2 * S)
    np.testing.assert_allclose(T, np.linalg.inv(T_bl) @ T_bc @ T_cl, atol=1e-12)
    # the static links hold at any time, the dynamic ones only inside their samples
    assert tf.lookup("base_link", "camera_depth_optical_frame", 10**6 * S)[1] is None
    T, why = tf.lookup("map", "camera_depth_optical_frame", 6 * S)
    assert T is None and "odom -> base_link" in why and "outside the samples" in why


@pytest.mark.parametrize(
    "target, source, words",
    [("map", "nowhere", "no transform names frame 'nowhere'"), ("map", "b", "not connected")],
)
def test_frames_that_cannot_be_looked_up(target, source, words):
    tf = TfBuffer()
    add(tf, "map", "a", 0, np.eye(4), static=True)
    add(tf, "world", "b", 0, np.eye(4), static=True)
    T, why = tf.lookup(target, source, 0)
    assert T is None and words in why
