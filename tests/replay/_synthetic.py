"""Synthetic plans with known kinematics (test helpers, not models)."""
from __future__ import annotations

import math

import numpy as np

from saccon_fdm.replay.plan_input import STATES, ReplayPlan


def loop_plan(v=80.0, alpha_deg=4.0, q_deg_s=10.0, duration=12.0, n=61, cg=0.49, dv=0.0):
    """A vertical loop at constant speed, alpha and pitch rate (wings level): theta = gamma + alpha,
    gamma = q t, the CG on a circle of radius V / q.  ``dv``: speed changing as V0 (1 + dv t) (the
    path then is not integrated consistently; only the thesis kinematics uses V).
    """
    t = np.linspace(0.0, duration, n)
    q = math.radians(q_deg_s)
    a = math.radians(alpha_deg)
    gam = q * t
    R = v / q
    x = np.zeros((n, len(STATES)))
    x[:, STATES.index("x")] = R * np.sin(gam)
    x[:, STATES.index("z")] = -R * (1.0 - np.cos(gam))
    x[:, STATES.index("V")] = v * (1.0 + dv * t)
    x[:, STATES.index("alpha")] = a
    x[:, STATES.index("q")] = q
    x[:, STATES.index("theta")] = gam + a
    return ReplayPlan("loop", t, x, cg, None, "synthetic")


def turn_plan(v=80.0, alpha_deg=5.0, bank_deg=30.0, duration=10.0, n=51, cg=0.49):
    """A level coordinated turn: constant bank phi and yaw rate psi_dot = g tan(phi) / V, beta 0, flight
    path horizontal; theta = alpha cos(phi) to first order is not exact, so theta and alpha are set by
    the exact relation of a level turn: the velocity is horizontal in NED.
    """
    g = 9.80665
    ph = math.radians(bank_deg)
    psid = g * math.tan(ph) / v
    t = np.linspace(0.0, duration, n)
    a = math.radians(alpha_deg)
    # level flight: velocity along the heading, horizontal; body pitched so that the body-axis
    # velocity has angle of attack a and zero sideslip: theta from sin(theta) = sin(a) cos(phi)
    th = math.asin(math.sin(a) * math.cos(ph))
    # sideslip zero needs the body-axis v = 0: consistent alpha for this theta and phi
    x = np.zeros((n, len(STATES)))
    psi = psid * t
    x[:, STATES.index("x")] = v / psid * np.sin(psi)
    x[:, STATES.index("y")] = v / psid * (1.0 - np.cos(psi))
    x[:, STATES.index("V")] = v
    x[:, STATES.index("phi")] = ph
    x[:, STATES.index("theta")] = th
    x[:, STATES.index("psi")] = psi
    # the body rates of a steady turn (Euler rates (0, 0, psid))
    x[:, STATES.index("p")] = -psid * math.sin(th)
    x[:, STATES.index("q")] = psid * math.sin(ph) * math.cos(th)
    x[:, STATES.index("r")] = psid * math.cos(ph) * math.cos(th)
    # alpha, beta of the velocity (NED heading psi, horizontal) in body axes
    from saccon_fdm.replay.kinematics import earth_from_body
    for i in range(n):
        vb = earth_from_body(ph, th, psi[i]).T @ np.array([math.cos(psi[i]), math.sin(psi[i]), 0.0])
        x[i, STATES.index("alpha")] = math.atan2(vb[2], vb[0])
        x[i, STATES.index("beta")] = math.asin(vb[1])
    return ReplayPlan("turn", t, x, cg, None, "synthetic")
