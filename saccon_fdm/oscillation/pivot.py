"""Dynamic derivatives of a forced oscillation about another rotation centre and moment point.

A run rotates the body about its pivot P (``pivot_x``, on the centre line) and gives the
moments about P.  The derivatives for rotations about, and moments about, another point B
on the centre line a distance ``dx = x_B - x_P`` aft of P (CFD x aft, both from the apex)
follow in two steps.

1. Moment point.  The history's moments are moved from P to B at every sample
   (:func:`saccon_fdm.conventions.transfer.transfer_moment_coefficients` with the body-axis
   forces ``CX``, ``CY_body``, ``CZ`` of the moving body, x forward, z down):
   ``Cm_B(t) = Cm_P(t) - (dx / c_ref) CZ(t)``, ``Cn_B = Cn_P + (dx / b_ref) CY``, ``Cl_B = Cl_P``;
   then the three methods of :mod:`saccon_fdm.oscillation.derivatives` give ``C_bar_q'`` and
   the in-phase ``C_bar_alpha`` of the transferred history (exact: the transfer is linear and
   instantaneous).
2. Rotation centre.  A rotation ``q`` about P is the same rotation about B plus a plunge of
   B with the body-axis velocity ``w_B = q dx`` (B aft of P moves down when the nose rises),
   i.e. ``d alpha = (q dx / V) cos(alpha)`` and ``d(V^2) / V^2 = 2 (q dx / V) sin(alpha)``.
   Quasi-steadily (the plunge's response taken as the static one, ``C_bar_alpha`` of the run
   itself) a body-axis coefficient changes by ``(2 dx / c_ref) q_hat (cos(alpha) C_alpha +
   2 sin(alpha) C)``, ``q_hat = q c_ref / 2V``, so

       C_bar_q(B) = C_bar_q'(P) - (2 dx / c_ref) (cos(alpha0) C_bar_alpha + 2 sin(alpha0) C_0)

   in body axes, the wind-axis CL and CD from them at alpha0
   (:func:`saccon_fdm.conventions.transfer.transfer_rate_derivatives`); for small alpha0
   ``C_bar_Lq(B) = C_bar_Lq(P) - (2 dx / c_ref) C_bar_Lalpha`` and
   ``C_bar_mq(B) = C_bar_mq(P) + (dx / c_ref) C_bar_Lq(P) - (2 dx / c_ref) C_bar_malpha(B)``.
   The in-phase parts are unchanged by the centre shift (the plunge velocity is in phase
   with q).  Roll about the body x axis: a pivot shift along x leaves the axis unchanged, so
   only the moment point moves.  Yaw: the centre shift needs the sideslip derivatives, which
   a yaw run does not give; refused.

The quasi-steady step neglects the plunge's own unsteadiness: its lift deficiency and
apparent mass differ from those of the pitch run's in-phase part by terms of relative size
O(k) (Theodorsen's C(k) = F + iG: the pitch in-phase part carries F - k G (1/2 - a), the
plunge's out-of-phase part F), so the error of ``C_bar_q(B)`` is of order
``(2 dx / c_ref) k |G / F| C_alpha``.

References
----------
Etkin & Reid, Dynamics of Flight (1996), Sec. 4.2 and 5.5 (velocities of a rigid body's
points, the q derivatives).
T. Theodorsen, General theory of aerodynamic instability and the mechanism of flutter, NACA
Report 496, 1935 (pitch about different axes, plunge).
Ghoreyshi, thesis (SACCON dynamic derivatives from RANS), Sec. 5.3 (rotations about the CG).
"""
from __future__ import annotations

import math

import numpy as np

from saccon_fdm.conventions.transfer import transfer_moment_coefficients, transfer_rate_derivatives

__all__ = ["moments_about", "derivatives_about"]


def moments_about(h: dict, dx_aft: float, chord: float, span: float) -> dict:
    """A copy of the history ``h`` with ``Cl``, ``Cm``, ``Cn`` about a point ``dx_aft`` [m] aft
    of the run's moment point (body axes of the moving body, forces ``CX``, ``CY_body``, ``CZ``).
    """
    out = dict(h)
    zero = np.zeros_like(np.asarray(h["CX"], float))

    def get(k):
        return np.asarray(h[k], float) if k in h else zero
    cy = get("CY_body")
    out["Cl"], out["Cm"], out["Cn"] = transfer_moment_coefficients(get("Cl"), get("Cm"), get("Cn"), get("CX"), cy,
                                                                   get("CZ"), dx_aft, chord, span)
    return out


def derivatives_about(h: dict, settings, omega: float, x_to: float, derivatives) -> dict:
    """The combined derivatives of the run for rotations about, and moments about, ``x = x_to`` [m].

    Parameters
    ----------
    h : dict of ndarray
        History columns of the run (``time``, the coefficients, ``CX``, ``CY_body``, ``CZ``).
    settings : saccon_fdm.oscillation.run.OscillationSettings
    omega : float
        Angular frequency [V_inf / m].
    x_to : float
        x of the new rotation centre and moment point [m, aft of the apex].
    derivatives : callable
        ``derivatives(h) -> {name: {method: value}}`` (the run's three methods,
        :func:`saccon_fdm.oscillation.run.derivatives_from_history`'s).

    Returns
    -------
    dict
        ``{"x": x_to, "dx_from_pivot": dx, name: {method: value}, ...}``, names as the run's.

    Raises
    ------
    ValueError
        A yaw run about another point.
    """
    from saccon_fdm.rans.case import B_REF, C_REF, MRP

    px = MRP[0] if settings.pivot_x is None else float(settings.pivot_x)
    dx = float(x_to) - px
    out = {"x": float(x_to), "dx_from_pivot": dx}
    if dx == 0.0:
        return {**out, **derivatives(h)}
    if settings.mode == "yaw":
        raise ValueError(f"oscillation.pivot_x = {px!r}: moving a yaw run's derivatives to x = {x_to:g} m needs the "
                         f"sideslip derivatives; run the yaw oscillation about that point")
    h2 = moments_about(h, dx, C_REF, B_REF)
    d = derivatives(h2)
    out.update(d)
    if settings.mode != "pitch":
        return out                           # roll about the body x axis: the axis does not move
    n = settings.steps_per_period
    static = {c: float(np.mean(np.asarray(h2[c], float)[-n:])) if c in h2 else 0.0
              for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")}
    slopes = {c: 0.0 for c in static}
    for c in ("CL", "CD", "Cm"):
        slopes[c] = d[f"{c}a_bar"]["fourier"]
    zeros = {c: 0.0 for c in static}
    for method in d["CLq_bar"]:
        q = {f"{c}_q": d[f"{c}q_bar"][method] for c in ("CL", "CD", "Cm")}
        moved = transfer_rate_derivatives(q, static, slopes, zeros, math.radians(settings.alpha0_deg), dx, C_REF,
                                          B_REF)
        for c in ("CL", "CD", "Cm"):
            out[f"{c}q_bar"][method] = float(moved[f"{c}_q"])
    return out
