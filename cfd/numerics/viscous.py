"""Navier-Stokes viscous flux with face gradients.

Cell gradients of ``phi = (u, v, w, T)`` come from the Green-Gauss theorem with
face values averaged from the two neighbour cells.  The face gradient is the
average of the two cell gradients with the directional-derivative correction
along the line joining the cell centres (which gives a compact two-point
stencil for the normal derivative and suppresses odd-even decoupling):

    grad_f = avg + ((phi_R - phi_L) / |d| - avg . t) t,   t = d / |d|.

Non-dimensional stress and heat flux (Sec. 3.1.2 of the thesis):

    tau = mu / Re (grad u + grad u^T - 2/3 div u I),
    q   = -mu / (Re Pr (gamma - 1) M^2) grad T,

and the viscous flux through S is ``(0, tau . S, (tau . u - q) . S)``.  A
turbulence model adds the eddy viscosity: ``mu -> mu + mu_t`` in
tau and ``mu / Pr -> mu / Pr + mu_t / Pr_t`` in q, and appends the diffusion of
its own variables; nothing else here changes.

References
----------
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 5.4 (viscous fluxes).
J. M. Weiss, J. P. Maruszewski, W. A. Smith, Implicit solution of preconditioned
Navier-Stokes equations using algebraic multigrid, AIAA J. 37 (1999) 29-36
(face-gradient correction).
"""
from __future__ import annotations

import numpy as np

from .workspace import Workspace, einsum_into


def green_gauss(phi_pad, S, volume, xp=np):
    """Cell gradients of cell-centred fields by the Green-Gauss theorem.

    Parameters
    ----------
    phi_pad : ndarray, shape (m, nI+4, nJ+4, nK+4)
        Fields with ghost cells (at least one layer filled).
    S : list of three ndarray
        Face area vectors per direction (see :mod:`cfd.grid.metrics`).
    volume : ndarray, shape (nI, nJ, nK)

    Returns
    -------
    ndarray, shape (m, 3, nI, nJ, nK)
    """
    p = phi_pad
    inner = phi_pad[:, 2:-2, 2:-2, 2:-2]
    nI, nJ, nK = inner.shape[1:]
    # phi_f = (phi_L + phi_R) / 2 on the faces of each direction; grad = sum phi_f S_f / V
    fi = 0.5 * (p[:, 1:nI + 2, 2:-2, 2:-2] + p[:, 2:nI + 3, 2:-2, 2:-2])
    fj = 0.5 * (p[:, 2:-2, 1:nJ + 2, 2:-2] + p[:, 2:-2, 2:nJ + 3, 2:-2])
    g = (fi[:, None, 1:] * S[0][None, :, 1:] - fi[:, None, :-1] * S[0][None, :, :-1]
         + fj[:, None, :, 1:] * S[1][None, :, :, 1:] - fj[:, None, :, :-1] * S[1][None, :, :, :-1])
    fk = 0.5 * (p[:, 2:-2, 2:-2, 1:nK + 2] + p[:, 2:-2, 2:-2, 2:nK + 3])
    g = g + (fk[:, None, :, :, 1:] * S[2][None, :, :, :, 1:] - fk[:, None, :, :, :-1] * S[2][None, :, :, :, :-1])
    return g / volume


def face_gradient(gL, gR, phiL, phiR, d, xp=np):
    """Corrected face gradients (m, 3, ...) from cell gradients and values.

    Parameters
    ----------
    gL, gR : ndarray, shape (m, 3, ...)
    phiL, phiR : ndarray, shape (m, ...)
    d : ndarray, shape (3, ...)
        Vector from the left to the right cell centre [L].
    """
    inv = 1.0 / xp.sum(d * d, axis=0)
    avg = 0.5 * (gL + gR)
    # grad_f = avg + ((phiR - phiL) - avg . d) d / |d|^2
    corr = (phiR - phiL) - xp.sum(avg * d[None], axis=1)
    return avg + (corr * inv)[:, None] * d[None]


def viscous_flux(qL, qR, grad, S, gas, mu_t=None, xp=np):
    """Viscous flux through faces, shape (5, ...), positive from left to right.

    Parameters
    ----------
    qL, qR : ndarray, shape (nvar, ...)
        Primitive cell states either side (face values are their average).
    grad : ndarray, shape (4, 3, ...)
        Face gradients of (u, v, w, T).
    S : ndarray, shape (3, ...)
    gas : cfd.physics.gas.PerfectGas
    mu_t : ndarray or None
        Eddy viscosity at the faces (turbulence models).
    """
    qf = 0.5 * (qL[:5] + qR[:5])
    T = gas.temperature(qf[0], qf[4])
    mu = gas.viscosity(T, xp)
    kfac = gas.conductivity_factor()
    if mu_t is None:
        mue, kq = mu, mu * kfac
    else:  # Boussinesq eddy viscosity, turbulent Prandtl number 0.9
        mue, kq = mu + mu_t, (mu + mu_t * gas.prandtl / 0.9) * kfac
    ire = 1.0 / gas.reynolds
    gu = grad[0:3]                                  # gu[i, j] = d u_i / d x_j
    div = gu[0, 0] + gu[1, 1] + gu[2, 2]
    u = qf[1:4]
    out = xp.empty((5,) + S.shape[1:])
    out[0] = 0.0
    energy = 0.0
    for i in range(3):
        # (tau . S)_i = mu/Re [ (du_i/dx_j + du_j/dx_i) S_j - 2/3 div S_i ]
        t = (gu[i, 0] + gu[0, i]) * S[0] + (gu[i, 1] + gu[1, i]) * S[1] + (gu[i, 2] + gu[2, i]) * S[2]
        t = mue * ire * (t - (2.0 / 3.0) * div * S[i])
        out[1 + i] = t
        energy = energy + u[i] * t
    # - q . S = k mu / Re grad T . S
    out[4] = energy + kq * ire * (grad[3, 0] * S[0] + grad[3, 1] * S[1] + grad[3, 2] * S[2])
    return out


def viscous_flux_faces(wL, wR, phiL, phiR, gL, gR, S, d, d_s, d_inv, gas, mu_t=None, xp=np, out=None,
                       work=None):
    """Viscous flux through faces from cell gradients in one fused pass, shape (5, ...).

    The same flux as :func:`face_gradient` followed by :func:`viscous_flux`, but
    the corrected face-gradient tensor ``G = avg + corr d^T / |d|^2`` is never
    formed: only its contractions enter the flux,

        G S = avg S + corr (d . S) / |d|^2,
        G^T S = avg^T S + d (corr . S) / |d|^2,
        div = tr(avg) + corr . d / |d|^2,

    with ``corr = (phi_R - phi_L) - avg . d``.

    Parameters
    ----------
    wL, wR : ndarray, shape (nvar, ...)
        Primitive cell states either side.
    phiL, phiR : ndarray, shape (4, ...)
        Cell values of (u, v, w, T) either side.
    gL, gR : ndarray, shape (4, 3, ...)
        Cell gradients either side.
    S : ndarray, shape (3, ...)
        Face area vectors [L^2].
    d : ndarray, shape (3, ...)
        Vector from the left to the right cell centre [L].
    d_s : ndarray
        ``(d . S) / |d|^2`` [L].
    d_inv : ndarray, shape (3, ...)
        ``d / |d|^2`` [1/L].
    mu_t : ndarray or None
        Eddy viscosity at the faces (turbulence models).
    out : ndarray, shape (5, ...), optional
    work : cfd.numerics.workspace.Workspace, optional
    """
    ws = Workspace(xp) if work is None else work
    shp = S.shape[1:]
    f = xp.empty((5,) + shp) if out is None else out

    B = ws.buffers("visc_", shp)

    def ein(spec, a, b, res):
        return einsum_into(xp, spec, a, b, res)

    # every gradient quantity is kept doubled (2 avg, 2 corr, 2 G S, ...): the factor 1/2
    # goes into mu, which saves a scaling pass per quantity
    gs = B("gs", 4, 3)
    xp.add(gL, gR, out=gs)                                # 2 avg
    # 2 corr = 2 dphi - 2 avg . d
    corr, t4 = B("corr", 4), B("t4", 4)
    ein("vj...,j...->v...", gs, d, corr)
    xp.subtract(phiR, phiL, out=t4)
    t4 += t4
    xp.subtract(t4, corr, out=corr)
    # 2 G S = 2 avg S + 2 corr (d . S)/|d|^2 for (u, v, w, T)
    gS = B("gS", 4)
    ein("vj...,j...->v...", gs, S, gS)
    xp.multiply(corr, d_s, out=t4)
    gS += t4
    # 2 G^T S = 2 avg^T S + d/|d|^2 (2 corr . S) for the velocities, into f[1:4]
    tS = f[1:4]
    ein("ji...,j...->i...", gs[:3], S, tS)
    t, t3 = B("t"), B("t3", 3)
    ein("j...,j...->...", corr[:3], S, t)
    xp.multiply(d_inv, t, out=t3)
    tS += t3
    tS += gS[:3]
    # 2 div = 2 tr(avg) + 2 corr . d/|d|^2;  tau S = mu/(2 Re) (2 G S + 2 G^T S - 2/3 2 div S)
    div = B("div")
    ein("j...,j...->...", corr[:3], d_inv, div)
    xp.add(gs[0, 0], gs[1, 1], out=t)
    t += gs[2, 2]
    div += t
    div *= 2.0 / 3.0
    xp.multiply(S, div, out=t3)
    tS -= t3
    # face values: T_f = gamma M^2 p_f / rho_f, Sutherland mu(T_f)
    T, mu = B("T"), B("mu")
    xp.add(wL[4], wR[4], out=T)
    xp.add(wL[0], wR[0], out=t)
    T /= t
    T *= gas.gamma * gas.mach ** 2
    s = gas.sutherland_ratio
    xp.sqrt(T, out=mu)
    mu *= T
    xp.add(T, s, out=t)
    mu /= t
    mu *= 0.5 * (1.0 + s) / gas.reynolds                   # mu / (2 Re)
    kfac = gas.conductivity_factor()
    kq = B("kq")                                          # 2 k mu / (2 Re), applied to 2 G S below
    if mu_t is None:
        xp.multiply(mu, 2.0 * kfac, out=kq)
        tS *= mu
    else:  # Boussinesq eddy viscosity, turbulent Prandtl number 0.9
        mt = mu_t * (0.5 / gas.reynolds)
        xp.multiply(mt, gas.prandtl / 0.9, out=kq)
        kq += mu
        kq *= 2.0 * kfac
        xp.add(mu, mt, out=t)
        tS *= t
    # energy: u_f . (tau S) + k mu / Re grad T . S = ((uL + uR) . tau S + 2 k mu/(2 Re) 2 G S_T) / 2
    uf = t3
    xp.add(wL[1:4], wR[1:4], out=uf)
    ein("j...,j...->...", uf, tS, f[4])
    xp.multiply(kq, gS[3], out=t)
    f[4] += t
    f[4] *= 0.5
    f[0] = 0.0
    return f
