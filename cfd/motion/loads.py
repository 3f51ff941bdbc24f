"""Force and moment coefficients of a moving body.

From the wall fluxes of :meth:`cfd.solver.system.FlowSystem.residual` (forces on the
wall faces in the CFD frame, x aft, y starboard, z up) and the body's pose
(:class:`cfd.motion.rigid.Pose`, rotation ``R`` body -> CFD frame):

- wind axes of the free stream (angles alpha, beta of the undisturbed flow relative to
  the CFD frame, :func:`cfd.forces.wind_axes`): ``CL``, ``CD``, ``CY``;
- body axes of the moving body (flight convention, x forward, y starboard, z down):
  forces ``CX``, ``CY_body`` (also as ``CY_b``), ``CZ``; moments about the moving reference point
  (``R (point - pivot) + pivot + d``) ``Cl``, ``Cm``, ``Cn``, with the sign conventions of
  :mod:`cfd.forces` applied to the body-frame moment ``R^T M``;
- the same moments in the fixed CFD axes ``Cl_i``, ``Cm_i``, ``Cn_i``.

With no motion (pose None) ``Cl, Cm, Cn`` equal those of :func:`cfd.forces.coefficients`.
"""
from __future__ import annotations

import numpy as np

from ..forces import wind_axes
from .rigid import P


def moving_coefficients(system, walls, ref, alpha, beta, pose=None):
    """Coefficients of the moving body (see the module docstring).

    Parameters
    ----------
    system : FlowSystem
    walls : dict
        ``{bc index: (pressure force, viscous force)}`` from ``residual(record=True)``.
    ref : cfd.forces.Reference
        Reference area, length, span and the moment point in the body at rest [L].
    alpha, beta : float
        Free-stream angles [rad].
    pose : cfd.motion.rigid.Pose or None

    Returns
    -------
    dict of float
    """
    Fp, Fv, M = np.zeros(3), np.zeros(3), np.zeros(3)
    r0 = np.asarray(ref.point, float)
    R = np.eye(3) if pose is None else pose.R
    if pose is not None:
        r0 = pose.apply(r0[:, None])[:, 0]
    for k, (pf, vf) in walls.items():
        bc = system.bcs[k]
        pf, vf = np.asarray(pf).reshape(3, -1), np.asarray(vf).reshape(3, -1)
        Fp += pf.sum(1)
        Fv += vf.sum(1)
        r = np.asarray(bc.xf).reshape(3, -1) - r0[:, None]
        M += np.cross(r.T, (pf + vf).T).sum(0)
    qS = 0.5 * ref.area
    F = Fp + Fv
    eD, eY, eL = wind_axes(alpha, beta)
    Fb = P @ R.T @ F                        # flight body axes
    Mb = R.T @ M                            # body frame, CFD-style axes
    return {"CL": float(F @ eL / qS), "CD": float(F @ eD / qS), "CY": float(F @ eY / qS),
            "CL_p": float(Fp @ eL / qS), "CD_p": float(Fp @ eD / qS),
            "CX": float(Fb[0] / qS), "CY_body": float(Fb[1] / qS),
            "CY_b": float(Fb[1] / qS), "CZ": float(Fb[2] / qS),
            "Cl": float(-Mb[0] / (qS * ref.span)), "Cm": float(Mb[1] / (qS * ref.length)),
            "Cn": float(-Mb[2] / (qS * ref.span)),
            "Cl_i": float(-M[0] / (qS * ref.span)), "Cm_i": float(M[1] / (qS * ref.length)),
            "Cn_i": float(-M[2] / (qS * ref.span))}
