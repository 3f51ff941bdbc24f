"""Plan -> grid motion: the similarity, the two kinematics, the pose table and the time-step rule.

References: the similarity of :mod:`saccon_fdm.replay.scale` (Mach, reduced rates and reduced
time matched; thesis App. B), the kinematics of :mod:`saccon_fdm.replay.kinematics` (thesis
Eq. B.1-B.4 and the full rigid motion), quaternion kinematics (Stevens, Lewis & Johnson,
Sec. 1.3).  Tolerances are stated per test.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from cfd.motion.attitude import AttitudeTable, euler_from_matrix, matrix_from_quaternion, quaternion_from_matrix
from cfd.motion.rigid import attitude_matrix
from saccon_fdm.conventions.reference import FULL_SCALE, MODEL_SCALE
from saccon_fdm.replay.kinematics import relative_wind, replay_motion, time_step
from saccon_fdm.replay.scale import ModelScale
from tests.replay._synthetic import loop_plan, turn_plan


def test_scale_matches_mach_reduced_rates_and_reduced_time():
    """Mach = V0 / a(h0); q c / 2V, p b / 2V and t V / c equal at both scales (to 1e-12)."""
    s = ModelScale(80.0, 305.0)
    assert s.mach == pytest.approx(80.0 / 339.11, rel=2e-3)            # ISA a(305 m) = 339.1 m/s
    q = math.radians(10.0)                                               # full scale [rad/s]
    assert s.cfd_rate(q) * MODEL_SCALE.chord / 2.0 == pytest.approx(q * FULL_SCALE.chord / (2 * 80.0), rel=1e-12)
    assert s.cfd_rate(q) * MODEL_SCALE.span / 2.0 == pytest.approx(q * FULL_SCALE.span / (2 * 80.0), rel=1e-12)
    t = 15.0
    assert s.cfd_time(t) / MODEL_SCALE.chord == pytest.approx(t * 80.0 / FULL_SCALE.chord, rel=1e-12)
    assert s.full_time(s.cfd_time(t)) == pytest.approx(t, rel=1e-14)
    assert s.cfd_length(FULL_SCALE.span) == pytest.approx(MODEL_SCALE.span, rel=1e-12)
    with pytest.raises(ValueError, match="v0"):
        ModelScale(0.0)


def test_quaternions_round_trip_and_euler_angles():
    """Matrix -> quaternion -> matrix to 1e-14 for random attitudes; Euler angles recovered to 1e-12."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        e = rng.uniform([-3, -1.5, -3], [3, 1.5, 3])
        R = attitude_matrix(*e)
        assert np.abs(matrix_from_quaternion(quaternion_from_matrix(R)) - R).max() < 1e-14
        assert np.abs(euler_from_matrix(R) - e).max() < 1e-12


def test_attitude_table_rates_are_the_derivative_of_the_pose():
    """omega of the table against the central difference of R: [omega]x = R_dot R^T, to 1e-6 (h = 1e-4)."""
    t = np.linspace(0.0, 4.0, 21)
    R = np.array([attitude_matrix(0.3 * s, 1.2 * np.sin(s), 0.5 * s * s) for s in t])
    pos = np.stack([np.sin(t), t * t, np.cos(t)], axis=1)
    m = AttitudeTable(t, pos, R)
    h = 1e-4
    for s in (0.7, 2.1, 3.3):
        p = m.pose(s)
        W = (m.pose(s + h).R - m.pose(s - h).R) / (2 * h) @ p.R.T
        assert np.abs(np.array([W[2, 1], W[0, 2], W[1, 0]]) - p.omega).max() < 1e-6
        assert np.abs((m.pose(s + h).d - m.pose(s - h).d) / (2 * h) - p.d_dot).max() < 1e-6


def test_full_kinematics_of_a_loop_through_vertical():
    """A loop to theta 124 deg: the relative wind at the CG gives the plan's alpha (1e-4 rad) and
    V / V0 = 1 (1e-5); the body pitch rate is the plan's q mapped to the model (0.1 %); no roll
    or yaw (1e-9).  Reference: the analytic loop (tests/replay/_synthetic.py).
    """
    rp = loop_plan(duration=12.0)
    s = ModelScale(80.0)
    m = replay_motion(rp, s, "full")
    for t in np.linspace(0.0, 12.0, 25):
        p = m.pose(s.cfd_time(t))
        v, a, b = relative_wind(p)
        assert abs(a - math.radians(4.0)) < 1e-4 and abs(b) < 1e-9 and abs(v - 1.0) < 1e-5
        pr, qr, rr = p.body_rates
        assert qr == pytest.approx(s.cfd_rate(math.radians(10.0)), rel=1e-3)
        assert abs(pr) < 1e-9 and abs(rr) < 1e-9
    assert np.degrees(euler_from_matrix(m.pose(s.cfd_time(12.0)).R))[1] < 90.0   # wrapped past vertical


def test_thesis_kinematics_keeps_alpha_and_speed_but_drops_the_path_rate():
    """Thesis Eq. B.1-B.4: alpha of the relative wind = plan alpha (1e-9), V / V0 from the x
    translation = plan V / V0 (1e-6) with a speed change, and the pitch rate is alpha-dot (0 here)
    instead of q: the missing rate of the thesis kinematics.
    """
    rp = loop_plan(duration=6.0, dv=0.02)
    s = ModelScale(80.0)
    m = replay_motion(rp, s, "thesis")
    for t in np.linspace(0.0, 6.0, 13):
        p = m.pose(s.cfd_time(t))
        v, a, b = relative_wind(p)
        assert abs(a - math.radians(4.0)) < 1e-9 and abs(b) < 1e-12
        assert v == pytest.approx(1.0 + 0.02 * t, abs=1e-6)
        assert abs(p.body_rates[1]) < 1e-9


def test_full_kinematics_of_a_turn_has_roll_pitch_and_yaw_rates():
    """A level turn banked 30 deg: body rates p, q, r of the plan mapped to the model (0.5 %) and the
    relative wind's alpha and beta equal to the plan's (2e-4 rad).
    """
    rp = turn_plan()
    s = ModelScale(80.0)
    m = replay_motion(rp, s, "full")
    sp = rp.spline()
    for t in (1.0, 5.0, 9.0):
        p = m.pose(s.cfd_time(t))
        v, a, b = relative_wind(p)
        assert abs(a - sp.value("alpha", t)) < 2e-4 and abs(b - sp.value("beta", t)) < 2e-4
        for k, got in zip("pqr", p.body_rates):
            assert got == pytest.approx(s.cfd_rate(sp.value(k, t)), rel=5e-3, abs=1e-9)


def test_time_step_keeps_the_attitude_change_per_step_below_one_degree():
    """Thesis Sec. 5.4 rule: the largest attitude change over any step <= 1 deg (+1e-9), and one step
    fewer would exceed it (the rule is tight to the rounding).
    """
    rp = loop_plan(duration=8.0, q_deg_s=10.0)
    s = ModelScale(80.0)
    m = replay_motion(rp, s, "full")
    T = s.cfd_time(8.0)
    dt, n, w = time_step(m, T, 1.0)
    assert n in (80, 81)                       # 10 deg/s for 8 s at 1 deg per step (spline rate 10 deg/s + 1e-5)
    assert w == pytest.approx(s.cfd_rate(math.radians(10.0)), rel=1e-4)
    ang = []
    for k in range(n):
        Ra, Rb = m.pose(k * dt).R, m.pose((k + 1) * dt).R
        ang.append(math.degrees(math.acos(np.clip((np.trace(Rb @ Ra.T) - 1) / 2, -1, 1))))
    assert max(ang) <= 1.0 + 1e-6
    assert max(ang) * n / (n - 1) > 1.0
    dt2, n2, _ = time_step(m, T, 0.5)
    assert n2 in (2 * n - 1, 2 * n)
