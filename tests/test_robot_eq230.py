"""The thesis' printed closed form eq. 2.30 against the product of the MDH matrices.

docs/design.md §2: the matrices win. Findings (stated in the README model notes):

* Eq. 2.24 prints ^2_3 T with third row ``0 0 0 0``; eq. 2.21 with alpha_2 = -90°,
  theta = 0 gives ``0 -1 0 0``.
* The printed eq. 2.30 (both the long form and the "simplified" s23/c23 form) is
  exactly the product computed *with that misprinted* ^2_3 T. It therefore drops
  every term that reaches the first two rows through the y axis of frame 1:
  r_13 lacks ``+ s1 s4 s5``, r_23 lacks ``- c1 s4 s5``, p_x lacks
  ``+ deff s1 s4 s5``, p_y lacks ``- deff c1 s4 s5``; r_11, r_12 lack
  ``+ s1 (s4 c5 c6 + c4 s6)`` and ``+ s1 (c4 c6 - s4 c5 s6)``, r_21, r_22 lack
  ``- c1 (...)`` of the same brackets. The third row (r_31, r_32, r_33, p_z) is right.
  The printed p_x, p_y, r_13, r_23 are right only when s4 s5 = 0.
"""

import numpy as np

# Table 2.1: (alpha_{i-1} deg, d_i mm, theta_i = joint index or None, a_{i-1} mm)
TABLE_2_1 = [
    (0, 290.0, 0, 0.0),
    (90, 108.49, 1, 0.0),
    (-90, 113.0, None, 402.0),
    (90, 0.0, 2, 0.0),
    (90, 389.0, 3, 0.0),
    (-90, 0.0, 4, 0.0),
    (90, 220.0, 5, 0.0),
]

D1, D2, D3, A3, D4, DEFF = 0.290, 0.10849, 0.113, 0.402, 0.389, 0.220


def mdh(alpha, d, theta, a):
    """Eq. 2.21 (alpha, theta in rad; d, a in m)."""
    ca_, sa = np.cos(alpha), np.sin(alpha)
    ct, st = np.cos(theta), np.sin(theta)
    return np.array(
        [
            [ct, -st, 0, a],
            [ca_ * st, ca_ * ct, -sa, -d * sa],
            [sa * st, sa * ct, ca_, d * ca_],
            [0, 0, 0, 1],
        ]
    )


def arm_fk(q):
    """^M_E T (eq. 2.29), the product of the seven matrices of eq. 2.21, m."""
    T = np.eye(4)
    for alpha, d, j, a in TABLE_2_1:
        T = T @ mdh(np.radians(alpha), d / 1000, 0.0 if j is None else q[j], a / 1000)
    return T


def _sc(q):
    s = np.sin(q)
    c = np.cos(q)
    return s, c


def printed_long(q):
    """Eq. 2.30 as printed (long form), q = (q1..q6) rad; returns (3, 4)."""
    (s1, s2, s3, s4, s5, s6), (c1, c2, c3, c4, c5, c6) = _sc(np.asarray(q, float))
    A = c1 * c2 * s3 + c1 * c3 * s2
    B = c1 * c2 * c3 - c1 * s2 * s3
    C = c2 * s1 * s3 + c3 * s1 * s2
    D = c2 * c3 * s1 - s1 * s2 * s3
    E = c2 * c3 - s2 * s3
    F = c2 * s3 + c3 * s2
    r11 = -c6 * (s5 * A - c4 * c5 * B) - s4 * s6 * B
    r12 = s6 * (s5 * A - c4 * c5 * B) - c6 * s4 * B
    r13 = c5 * A + c4 * s5 * B
    r21 = -c6 * (s5 * C - c4 * c5 * D) - s4 * s6 * D
    r22 = s6 * (s5 * C - c4 * c5 * D) - c6 * s4 * D
    r23 = c5 * C + c4 * s5 * D
    r31 = c6 * (s5 * E + c4 * c5 * F) - s4 * s6 * F
    r32 = -s6 * (s5 * E + c4 * c5 * F) - c6 * s4 * F
    r33 = c4 * s5 * F - c5 * E
    px = D2 * s1 + DEFF * (c5 * A + c4 * s5 * B) + D4 * A + A3 * c1 * c2 - c1 * D3 * s2
    py = D4 * C - c1 * D2 + DEFF * (c5 * C + c4 * s5 * D) + A3 * c2 * s1 - D3 * s1 * s2
    pz = D1 + c2 * D3 + A3 * s2 - D4 * E - DEFF * (c5 * E - c4 * s5 * F)
    return np.array([[r11, r12, r13, px], [r21, r22, r23, py], [r31, r32, r33, pz]])


def printed_simplified(q):
    """Eq. 2.30 as printed ("final simplified format", with s23 = sin(q2+q3) ...)."""
    (s1, s2, _, s4, s5, s6), (c1, c2, _, c4, c5, c6) = _sc(np.asarray(q, float))
    s23, c23 = np.sin(q[1] + q[2]), np.cos(q[1] + q[2])
    r11 = c6 * c4 * c1 * c23 * c5 - c6 * c1 * s23 * s5 - s6 * s4 * c1 * c23
    r12 = s6 * c1 * s23 * s5 - s6 * c4 * c1 * c23 * c5 - c6 * s4 * c1 * c23
    r13 = c1 * s23 * c5 + c4 * c1 * c23 * s5
    r21 = c6 * c4 * s1 * c23 * c5 - c6 * s1 * s23 * s5 - s6 * s4 * s1 * c23
    r22 = s6 * s1 * s23 * s5 - s6 * c4 * s1 * c23 * c5 - c6 * s4 * s1 * c23
    r23 = s1 * s23 * c5 + c4 * s1 * c23 * s5
    r31 = c6 * s5 * c23 + c6 * c4 * c5 * s23 - s4 * s6 * s23
    r32 = -s6 * s5 * c23 - s6 * c4 * c5 * s23 - c6 * s4 * s23
    r33 = c4 * s23 * s5 - c23 * c5
    px = D2 * s1 + DEFF * (c5 * c1 * s23 + c4 * s5 * c1 * c23) + D4 * c1 * s23
    px += A3 * c1 * c2 - c1 * D3 * s2
    py = D4 * s1 * s23 - c1 * D2 + DEFF * (c5 * s1 * s23 + c4 * s5 * s1 * c23)
    py += A3 * c2 * s1 - D3 * s1 * s2
    pz = D1 + c2 * D3 + A3 * s2 - D4 * c23 - DEFF * (c5 * c23 - c4 * s5 * s23)
    return np.array([[r11, r12, r13, px], [r21, r22, r23, py], [r31, r32, r33, pz]])


def missing_terms(q):
    """True minus printed, as derived symbolically (sympy) — the terms the print drops."""
    (s1, _, _, s4, s5, s6), (c1, _, _, c4, c5, c6) = _sc(np.asarray(q, float))
    u = s4 * c5 * c6 + c4 * s6
    v = c4 * c6 - s4 * c5 * s6
    w = s4 * s5
    return np.array(
        [
            [s1 * u, s1 * v, s1 * w, DEFF * s1 * w],
            [-c1 * u, -c1 * v, -c1 * w, -DEFF * c1 * w],
            [0, 0, 0, 0],
        ]
    )


def arm_qs(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (n, 6))


def test_long_and_simplified_forms_agree():
    for q in arm_qs(500, 10):
        np.testing.assert_allclose(printed_simplified(q), printed_long(q), atol=1e-12)


def test_third_row_of_eq_2_30_is_correct():
    """p_z, r_31, r_32, r_33 (both forms) equal the matrix product."""
    for q in arm_qs(500, 11):
        T = arm_fk(q)
        for form in (printed_long, printed_simplified):
            np.testing.assert_allclose(form(q)[2], T[2, :4], atol=1e-12)


def test_p_x_p_y_r_13_are_wrong_by_the_s4_s5_terms():
    worst = 0.0
    for q in arm_qs(500, 12):
        T = arm_fk(q)[:3]
        for form in (printed_long, printed_simplified):
            P = form(q)
            np.testing.assert_allclose(T - P, missing_terms(q), atol=1e-12)
            worst = max(worst, float(np.linalg.norm(T[:, 3] - P[:, 3])))
    # the position error is deff |s4 s5|, up to 0.22 m
    assert 0.2 < worst <= DEFF + 1e-12
    # a concrete case: q4 = q5 = 90° -> p_x off by deff·s1, p_y by -deff·c1
    q = np.radians([30, 10, 40, 90, 90, 0])
    d = arm_fk(q)[:3, 3] - printed_long(q)[:, 3]
    np.testing.assert_allclose(d, [DEFF * np.sin(q[0]), -DEFF * np.cos(q[0]), 0], atol=1e-12)


def test_print_is_right_when_s4_s5_vanish():
    """With q4 = 0 or q5 = 0 the printed position and approach vector (r_13, r_23, r_33)."""
    for q in arm_qs(200, 13):
        for k in (3, 4):
            qq = q.copy()
            qq[k] = 0.0
            np.testing.assert_allclose(printed_long(qq)[:, 2:], arm_fk(qq)[:3, 2:], atol=1e-12)


def test_eq_2_24_misprint_and_its_propagation_into_eq_2_30():
    alpha, d, _, a = TABLE_2_1[2]
    T23 = mdh(np.radians(alpha), d / 1000, 0.0, a / 1000)
    # eq. 2.21 gives third row (0, -1, 0, 0); eq. 2.24 prints (0, 0, 0, 0)
    np.testing.assert_allclose(T23[2], [0, -1, 0, 0], atol=1e-15)
    printed_T23 = T23.copy()
    printed_T23[2] = 0.0
    assert abs(np.linalg.det(printed_T23[:3, :3])) < 1e-15  # not a rotation
    # the printed closed form is *exactly* the product with the misprinted matrix
    for q in arm_qs(300, 14):
        M = np.eye(4)
        for i, (al, dd, j, aa) in enumerate(TABLE_2_1):
            Ti = mdh(np.radians(al), dd / 1000, 0.0 if j is None else q[j], aa / 1000)
            M = M @ (printed_T23 if i == 2 else Ti)
        np.testing.assert_allclose(printed_long(q), M[:3], atol=1e-12)


def test_a3_column_heading_does_not_matter():
    """Table 2.1 heads the column a_i, eq. 2.21 uses a_{i-1}; applying 402 mm as a_{i-1}
    of row 3 or of row 4 gives the same chain (both neighbours rotate about x)."""
    for q in arm_qs(100, 15):
        M = np.eye(4)
        for i, (al, dd, j, aa) in enumerate(TABLE_2_1):
            a = {2: 0.0, 3: 0.402}.get(i, aa / 1000)
            M = M @ mdh(np.radians(al), dd / 1000, 0.0 if j is None else q[j], a)
        np.testing.assert_allclose(M, arm_fk(q), atol=1e-12)
