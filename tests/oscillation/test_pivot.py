"""Derivatives of a run about one pivot moved to another rotation centre and moment point.

Reference (kinematics, exact for a quasi-steady body): a synthetic body whose body-axis
coefficients about the MRP depend on the incidence and speed of the MRP's own motion relative
to the air and on q_hat, linearly, with known derivatives.  Rotating it about a pivot 0.15
c_ref ahead of the MRP gives the history a run about that pivot would record (moments about
the pivot); :func:`saccon_fdm.oscillation.pivot.derivatives_about` must recover the MRP
derivatives (tolerance 1e-4: at the amplitude of 0.2 deg the second-order terms of the
kinematics do not enter the first harmonic and the third-order ones are of relative size
A^2 = 1.2e-5; measured errors below 1e-5), while the pivot's own derivatives
(the control, no transfer) differ from them by more than 10 %.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from saccon_fdm.conventions.axes import body_forces_to_wind, wind_forces_to_body
from saccon_fdm.oscillation.pivot import derivatives_about
from saccon_fdm.oscillation.run import OscillationSettings, method_derivatives
from saccon_fdm.rans.case import C_REF, MRP

A0, AMP, K = math.radians(10.0), math.radians(0.2), 0.05
# wind-axis model at the MRP: CL, CD, Cm = c0 + c_alpha (alpha - alpha0) + c_q q_hat
MODEL = {"CL": (0.45, 3.0, 2.5), "CD": (0.06, 0.4, 0.1), "Cm": (0.03, 0.2, -1.2)}


def _history(pivot_x, n=64, periods=2):
    """The history of the synthetic body rotating about ``pivot_x`` [m] (V = 1, moments about the pivot)."""
    omega = 2 * K / C_REF
    t = np.arange(1, periods * n + 1) * (2 * math.pi / omega) / n
    theta = A0 + AMP * np.sin(omega * t)
    q = AMP * omega * np.cos(omega * t)
    dx = MRP[0] - pivot_x                              # MRP aft of the pivot [m]
    u, w = np.cos(theta), np.sin(theta) + q * dx       # body-axis velocity of the air at the MRP (x fwd, z down)
    a_eff, v2 = np.arctan2(w, u), u ** 2 + w ** 2
    c = {k: m[0] + m[1] * (a_eff - A0) + m[2] * q * C_REF / 2 for k, m in MODEL.items()}
    zero = np.zeros_like(t)
    cx, _, cz = wind_forces_to_body(c["CL"], c["CD"], zero, a_eff, zero)
    cx, cz, cm = v2 * cx, v2 * cz, v2 * c["Cm"]        # body axes about the MRP, free-stream dynamic pressure
    cl, cd, _ = body_forces_to_wind(cx, zero, cz, theta, zero)
    cm_pivot = cm + (dx / C_REF) * cz                   # Cm_MRP = Cm_P - (dx / c) CZ
    return {"time": t, "CL": cl, "CD": cd, "Cm": cm_pivot, "CX": cx, "CY_body": zero, "CZ": cz, "Cl": zero,
            "Cn": zero}


def _true_mrp():
    """The model's combined derivatives about the MRP in the free-stream wind axes at alpha0."""
    zero = np.zeros(1)
    cxq, _, czq = wind_forces_to_body(MODEL["CL"][2], MODEL["CD"][2], zero, A0, zero)
    clq, cdq, _ = body_forces_to_wind(cxq, zero, czq, A0, zero)
    return {"CLq_bar": float(clq[0]), "CDq_bar": float(cdq[0]), "Cmq_bar": MODEL["Cm"][2]}


@pytest.mark.parametrize("pivot_x", [MRP[0] - 0.15 * C_REF, MRP[0] + 0.2 * C_REF])
def test_transfer_to_the_mrp_recovers_the_model(pivot_x):
    s = OscillationSettings(k=K, amplitude_deg=math.degrees(AMP), alpha0_deg=10.0, steps_per_period=64,
                            pivot_x=pivot_x)
    omega = 2 * K / C_REF
    h = _history(pivot_x)
    moved = derivatives_about(h, s, omega, MRP[0], lambda hh: method_derivatives(hh, s, omega))
    direct = method_derivatives(h, s, omega)
    for name, ref in _true_mrp().items():
        for method in ("single_point", "lrm", "fourier"):
            assert moved[name][method] == pytest.approx(ref, rel=1e-4, abs=1e-4), (name, method)
    for name in ("CLq_bar", "Cmq_bar"):                 # the control: the pivot's own values are off
        assert abs(direct[name]["fourier"] - _true_mrp()[name]) > 0.1 * abs(_true_mrp()[name])


def test_no_shift_returns_the_runs_own_and_yaw_is_refused():
    s = OscillationSettings(k=K, amplitude_deg=0.2, alpha0_deg=10.0, steps_per_period=64)
    omega = 2 * K / C_REF
    h = _history(MRP[0])
    d = derivatives_about(h, s, omega, MRP[0], lambda hh: method_derivatives(hh, s, omega))
    assert d["Cmq_bar"] == method_derivatives(h, s, omega)["Cmq_bar"] and d["dx_from_pivot"] == 0.0
    with pytest.raises(ValueError, match="yaw"):
        derivatives_about(h, OscillationSettings(mode="yaw", k=K), omega, 0.5, lambda hh: {})
