"""The RobuTER/ULM numbers as printed in the thesis (units as printed).

Everything the model generator needs is here, in one place, with its source.
Millimetres and degrees are kept as in the thesis; :mod:`wbmp.robot.model_gen`
converts them to SI.
"""

from __future__ import annotations

#: Table 2.1 — Modified DH rows ``(alpha_{i-1} deg, d_i mm, theta_i, a_{i-1} mm)``.
#: ``theta_i`` is a joint name or ``None`` for the fixed row 3. The table's
#: column is headed ``a_i`` but eq. 2.21 uses ``a_{i-1}``; its only non-zero entry
#: (402 mm, row 3) is applied as ``a_{i-1}`` of row 3, as eq. 2.24 prints it.
MDH_ROWS = (
    (0.0, 290.0, "ulm_q1", 0.0),
    (90.0, 108.49, "ulm_q2", 0.0),
    (-90.0, 113.0, None, 402.0),
    (90.0, 0.0, "ulm_q3", 0.0),
    (90.0, 389.0, "ulm_q4", 0.0),
    (-90.0, 0.0, "ulm_q5", 0.0),
    (90.0, 220.0, "ulm_q6", 0.0),
)

#: Table 2.1 — joint limits in degrees ``(Q_min, Q_max)``.
ARM_LIMITS_DEG = {
    "ulm_q1": (-95.0, 96.0),
    "ulm_q2": (-24.0, 88.0),
    "ulm_q3": (-2.0, 160.0),
    "ulm_q4": (-50.0, 107.0),
    "ulm_q5": (-73.0, 40.0),
    "ulm_q6": (-91.0, 91.0),
}

#: Table 1.2 — length, width, height of the base in cm; max speed in m/s.
BASE_SIZE_CM = (102.5, 68.0, 44.0)
BASE_MAX_SPEED = 1.0

#: I.3.3 — drive wheel diameter in mm.
WHEEL_DIAMETER_MM = 250.0

#: Table 3.1 — Kinect v1.
KINECT = {"width": 640, "height": 480, "min_range": 0.8, "max_range": 4.0}

#: Table 3.3 — ultrasonic sensors ``(id, X mm, Y mm, Z mm, Theta deg)`` in the
#: thesis' axes (Table 3.2: X forward, Y up, Z to the right, origin at the middle
#: of the drive-wheel axis, theta counter-clockwise from X).
SONARS = (
    (1, 285.96, 428.50, -278.50, 90),
    (2, 535.98, 428.50, -265.10, 60),
    (3, 572.60, 428.50, -228.48, 30),
    (4, 586.00, 428.50, -178.46, 0),
    (5, 586.00, 428.50, -90.00, 0),
    (6, 586.00, 428.50, -30.00, 0),
    (7, 586.00, 428.50, 30.00, 0),
    (8, 586.00, 428.50, 60.00, 0),
    (9, 586.00, 428.50, 178.46, 0),
    (10, 572.60, 428.50, 228.48, 330),
    (11, 535.98, 428.50, 265.10, 300),
    (12, 485.96, 428.50, 278.50, 270),
    (13, -39.96, 428.50, 278.50, 270),
    (14, -89.98, 428.50, 265.10, 240),
    (15, -126.60, 428.50, 228.48, 210),
    (16, -140.00, 428.50, 178.46, 180),
    (17, -140.00, 428.50, 90.00, 180),
    (18, -140.00, 428.50, 30.00, 180),
    (19, -140.00, 428.50, -30.00, 180),
    (20, -140.00, 428.50, -90.00, 180),
    (21, -140.00, 428.50, -178.46, 180),
    (22, -126.60, 428.50, -228.48, 150),
    (23, -89.98, 428.50, -265.10, 120),
    (24, -39.96, 428.50, -278.50, 90),
)

#: Table 3.4 — encoder points per revolution.
ENCODER_POINTS_PER_REV = 500
