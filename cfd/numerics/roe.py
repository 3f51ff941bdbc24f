"""Roe's approximate Riemann solver with Harten's entropy fix and Rieper's low-Mach fix.

The face flux through the area vector S (|S| = A, n = S / A) moving with the
grid flux ``vg = (dx/dt . S)`` is

    F = A [ (F(qL) + F(qR)) / 2 - |A~| (qR - qL) / 2 ],
    F(q) = (rho Vr, rho u Vr + p n, rho H Vr + p Vg)^T,  Vr = V - Vg,

with ``V = u . n`` and ``Vg = vg / A``.  The dissipation ``|A~| dU`` is written with
the wave strengths of the Roe-averaged state (Blazek, Eq. 4.89-4.91):

    d1 = |Vr - c| (dp - rho c z dV) / (2 c^2)
    d3 = |Vr + c| (dp + rho c z dV) / (2 c^2)
    d2 = |Vr| (drho - dp / c^2),  plus the shear waves |Vr| rho (du - n dV).

Low-Mach fix (Rieper 2011): the normal-velocity jump in the acoustic waves is
scaled by ``z = min(1, max(M_loc, M_cut))``, ``M_loc = max(|uL| / cL, |uR| / cR)``, which removes
the O(1/M) pressure dissipation of the Roe scheme and makes the discrete
solution independent of the Mach number as M -> 0 (the flux is otherwise
unchanged above M = 1).  The cut-off ``M_cut`` (a multiple of the free-stream
Mach number, so the scaling with M is kept) keeps some acoustic damping of the
velocity jump at stagnation points, where z -> 0 would leave odd-even modes.  Harten's entropy fix acts on
the acoustic eigenvalues:
``|l| -> (l^2 + d^2) / (2 d)`` where ``|l| < d = eps c``.  With ``linear_fix`` it acts on the
entropy and shear waves too, with the low-Mach scaled width ``d_lin = eps z c`` (about
``eps max(|u|, M_cut c)``, so the added dissipation scales with the flow speed and the
Mach independence is kept).  Without it ``|Vr| -> 0`` leaves these waves undamped at
stagnation points and at a sharp trailing edge (itself a stagnation point of the inviscid
flow): with unlimited MUSCL the inviscid residual then has near-null vorticity/entropy
modes there, the circulation is weakly determined and the implicit iteration cannot use a
large CFL (NACA 0012 at 4 deg, docs/cfd.md).  It is used for inviscid flow only
(``Numerics.linear_entropy_fix``): in a boundary layer it would add a numerical shear
viscosity of order eps |u| h across the wall-parallel faces.

Extra transported scalars (turbulence equations) ride on the mass flux,
``F_k = m+ phi_L + m- phi_R`` (first order upwind in the mass flux), without
changing the mean-flow flux: this is how a turbulence model appends equations.

References
----------
P. L. Roe, Approximate Riemann solvers, parameter vectors, and difference
schemes, J. Comput. Phys. 43 (1981) 357-372.
A. Harten, J. M. Hyman, Self adjusting grid methods for one-dimensional
hyperbolic conservation laws, J. Comput. Phys. 50 (1983) 235-269.
F. Rieper, A low-Mach number fix for Roe's approximate Riemann solver,
J. Comput. Phys. 230 (2011) 5263-5287.
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 4.3.3 and App. A.9.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .workspace import Workspace, einsum_into

_TINY = 1e-300


@dataclass(frozen=True)
class StagnationSensor:
    """Weight of the linear-wave entropy fix that is 1 at stagnation points only.

    ``w = clip((Cp - cp_on) / (1 - cp_on), 0, 1)`` with ``Cp = (p_f - p_inf) / q_inf``
    and ``p_f`` the mean of the two face pressures.  Where the flow is slow because it
    stagnates, the static pressure has recovered (nearly) all of the free-stream dynamic
    pressure (Cp -> 1 for M_inf -> 0); where it is slow because of viscosity (a
    boundary layer away from the stagnation region) the pressure is that of the outer
    flow, Cp < cp_on, and the fix is off, so no numerical shear viscosity is added
    there.  Used for viscous flow (``Numerics.linear_entropy_fix = "stagnation"``),
    where Roe's scheme leaves the entropy and shear waves undamped at the stagnation
    point (|Vr| -> 0) and the implicit iteration can lock into a two-cycle there
    (docs/cfd.md, NACA 0012 SST at 10 deg).

    Parameters
    ----------
    p_inf, q_inf : float
        Free-stream static and dynamic pressure (solver units).
    cp_on : float
        Pressure coefficient below which the fix is off, in [0, 1).
    """

    p_inf: float
    q_inf: float
    cp_on: float = 0.5

    def __post_init__(self):
        if not 0.0 <= self.cp_on < 1.0:
            raise ValueError(f"StagnationSensor.cp_on = {self.cp_on!r}: must be in [0, 1)")
        if not self.q_inf > 0.0:
            raise ValueError(f"StagnationSensor.q_inf = {self.q_inf!r}: must be > 0")

    def weight(self, pL, pR, xp=np, out=None):
        """Weight in [0, 1] per face from the left and right pressures."""
        scale = 1.0 / (self.q_inf * (1.0 - self.cp_on))     # w = (p_f - p_inf - cp_on q_inf) * scale
        w = xp.add(pL, pR, out=out)
        w *= 0.5 * scale
        w -= (self.p_inf + self.cp_on * self.q_inf) * scale
        xp.maximum(w, 0.0, out=w)                              # clip to [0, 1] (np.clip is slower)
        return xp.minimum(w, 1.0, out=w)


def _dot3(xp, a, b, res):
    """``res = a . b`` over the leading axis of length 3 (one pass)."""
    return einsum_into(xp, "i...,i...->...", a, b, res)


@dataclass
class RoeAverages:
    """Face states and Roe averages on a set of faces (arrays of face shape).

    ``dq`` (5, ...) the primitive jumps ``qR - qL``; ``wr = sqrt(rR) / (sqrt(rL) + sqrt(rR))``
    the Roe weight; ``rho``, ``U`` (3, ...), ``h``, ``k = |U|^2 / 2``, ``c``, ``ic = 1 / c``,
    ``vn = U . n`` and ``vr = vn - Vg`` the averaged density, velocity, total enthalpy,
    kinetic energy, speed of sound and normal velocities; ``kL, kR``, ``prL, prR``
    (``p / rho``) and ``hL, hR`` of the two face states.
    """

    dq: object
    wr: object
    rho: object
    U: object
    kL: object
    kR: object
    prL: object
    prR: object
    hL: object
    hR: object
    h: object
    k: object
    c: object
    ic: object
    vn: object
    vr: object


def roe_averages(qL, qR, n, vgn, gamma, xp, B) -> RoeAverages:
    """Stage 1: primitive jumps and Roe-averaged state (Roe 1981; Blazek Eq. 4.89).

    ``phi~ = phiL + w (phiR - phiL)`` with ``w = sqrt(rR) / (sqrt(rL) + sqrt(rR))`` for the
    velocity and the total enthalpy ``h = gamma/(gamma-1) p/rho + |u|^2/2``; ``rho~ = sqrt(rL rR)``
    and ``c~^2 = (gamma - 1)(h~ - |u~|^2 / 2)`` (floored at 1e-30).

    Parameters
    ----------
    qL, qR : ndarray, shape (nvar, ...)
        Primitive face states.
    n : ndarray, shape (3, ...)
        Unit normals.
    vgn : ndarray, float or None
        Normal grid speed ``vg / A``; None for a fixed grid.
    B : callable
        ``B(name, k=None)``: a work buffer of face shape (with a leading axis of k).
    """
    g = gamma
    gm1 = g - 1.0
    rL, rR, pL, pR = qL[0], qR[0], qL[4], qR[4]
    vL, vR = qL[1:4], qR[1:4]
    dq = B("dq", 5)
    xp.subtract(qR[:5], qL[:5], out=dq)                  # primitive jumps
    sL, sR, wr = B("sL"), B("sR"), B("wr")
    xp.sqrt(rL, out=sL)
    xp.sqrt(rR, out=sR)
    xp.add(sL, sR, out=wr)
    xp.divide(sR, wr, out=wr)
    rho = sL
    rho *= sR                                             # rho~ = sqrt(rL rR)
    U = B("U", 3)
    xp.multiply(dq[1:4], wr, out=U)
    U += vL
    # kinetic energies k = |u|^2 / 2, p / rho and total enthalpies h = gamma/(gamma-1) p/rho + k
    kL, kR, prL, prR, hL, hR = B("kL"), B("kR"), B("prL"), B("prR"), B("hL"), B("hR")
    for vel, k_, r_, p_, pr, h_ in ((vL, kL, rL, pL, prL, hL), (vR, kR, rR, pR, prR, hR)):
        _dot3(xp, vel, vel, k_)
        k_ *= 0.5
        xp.divide(p_, r_, out=pr)
        xp.multiply(pr, g / gm1, out=h_)
        h_ += k_
    h = B("h")
    xp.subtract(hR, hL, out=h)
    h *= wr
    h += hL
    k = B("k")
    _dot3(xp, U, U, k)
    k *= 0.5
    c2, c = B("c2"), B("c")
    xp.subtract(h, k, out=c2)                             # c~^2 = (gamma-1)(h~ - k~)
    c2 *= gm1
    xp.maximum(c2, 1e-30, out=c2)
    xp.sqrt(c2, out=c)
    ic = B("ic")
    xp.divide(1.0, c, out=ic)                             # 1 / c~
    vn = _dot3(xp, U, n, B("vn"))
    if vgn is None:
        vr = vn
    else:
        vr = B("vr")
        xp.subtract(vn, vgn, out=vr)
    return RoeAverages(dq, wr, rho, U, kL, kR, prL, prR, hL, hR, h, k, c, ic, vn, vr)


def relative_kinetic_energies(qL, qR, grid_velocity, xp, B):
    """``|u - u_g|^2 / 2`` of the two states relative to the moving faces (velocity
    ``grid_velocity`` (3, ...)): the low-Mach factor of a moving grid uses the Mach number
    relative to the face, so a grid translating through still air sees the flux of the
    fixed grid (Galilean invariance).
    """
    out = []
    t3 = B("rk_t3", 3)
    for q, name in ((qL, "rk_L"), (qR, "rk_R")):
        k = B(name)
        xp.subtract(q[1:4], grid_velocity, out=t3)
        _dot3(xp, t3, t3, k)
        k *= 0.5
        out.append(k)
    return tuple(out)


def roe_eigenvalues(av: RoeAverages, pL, pR, gamma, entropy_fix, low_mach, mach_cut, linear_fix, xp, B,
                    kinetic=None):
    """Stage 2: eigenvalues ``|Vr - c|, |Vr|, |Vr + c|`` with the entropy and low-Mach fixes.

    Harten (1983) on the acoustic waves: ``|l| -> (l^2 + d^2) / (2 d) = l + min(l - d, 0)^2 / (2 d)``
    with ``d = eps c``.  Rieper (2011): ``z = min(1, max(M_loc, M_cut))``,
    ``M_loc^2 = max(|u|^2 rho / (gamma p))`` over the two states.  With ``linear_fix``, Harten on
    the entropy and shear waves too, width ``eps z c`` (times the
    :class:`StagnationSensor` weight when it is one).

    Returns
    -------
    l1, l2, l3 : ndarray
        Eigenvalue magnitudes (face shape).
    z : ndarray or None
        Low-Mach factor; None without the fix (z = 1).

    ``kinetic``: (kL, kR) to use in ``M_loc`` instead of the averages' own (moving grids:
    :func:`relative_kinetic_energies`).
    """
    c, ic, vr = av.c, av.ic, av.vr
    t = B("t")
    l1, l2, l3 = B("l1"), B("l2"), B("l3")
    xp.abs(vr, out=l2)
    xp.subtract(vr, c, out=l1)
    xp.abs(l1, out=l1)
    xp.add(vr, c, out=l3)
    xp.abs(l3, out=l3)
    if entropy_fix > 0:
        dd, i2d = B("dd"), B("i2d")
        xp.multiply(c, entropy_fix, out=dd)
        xp.multiply(ic, 0.5 / entropy_fix, out=i2d)       # 1 / (2 d)
        for lam in (l1, l3):
            xp.subtract(lam, dd, out=t)
            xp.minimum(t, 0.0, out=t)
            t *= t
            t *= i2d
            lam += t
    z = None
    if low_mach:                                          # M_loc^2 = max(2 k / (gamma p/rho))
        z = B("z")
        kL, kR = (av.kL, av.kR) if kinetic is None else kinetic
        xp.divide(kL, av.prL, out=z)
        xp.divide(kR, av.prR, out=t)
        xp.maximum(z, t, out=z)
        z *= 2.0 / gamma
        xp.sqrt(z, out=z)
        xp.maximum(z, mach_cut, out=z)
        xp.minimum(z, 1.0, out=z)
    if entropy_fix > 0 and linear_fix:
        # |Vr| -> 0 at stagnation points and the trailing edge otherwise leaves them undamped
        dl, idl = B("dl"), B("idl")
        xp.multiply(c, entropy_fix, out=dl)
        if z is not None:
            dl *= z
        if isinstance(linear_fix, StagnationSensor):
            dl *= linear_fix.weight(pL, pR, xp, out=B("wst"))
        xp.maximum(dl, _TINY, out=dl)
        xp.divide(0.5, dl, out=idl)                       # 1 / (2 d_lin)
        xp.subtract(l2, dl, out=t)
        xp.minimum(t, 0.0, out=t)
        t *= t
        t *= idl
        l2 += t
    return l1, l2, l3, z


@dataclass
class RoeWaves:
    """Wave strengths of the dissipation ``|A~| dU`` (arrays of face shape).

    ``d2 = l2 (drho - dp / c^2)`` (entropy), ``rl = l2 rho~`` (shear), ``dsum = d1 + d3`` and
    ``ddif = (d3 - d1) c`` of the acoustic waves ``d1, d3 = l1,3 (dp -+ z rho~ c~ dVn) / (2 c^2)``,
    ``a0 = dsum + d2`` (the dissipation of mass), ``dvn = dV . n`` the normal-velocity jump.
    """

    d2: object
    rl: object
    dsum: object
    ddif: object
    a0: object
    dvn: object


def roe_waves(av: RoeAverages, n, l1, l2, l3, z, drho, dvel, dp, xp, B) -> RoeWaves:
    """Stage 3: wave strengths of the jumps ``drho, dvel (3, ...), dp`` (Blazek Eq. 4.91, with
    Rieper's factor z on the normal-velocity jump of the acoustic waves; z None = 1).
    """
    c, rho = av.c, av.rho
    dvn = _dot3(xp, dvel, n, B("dvn"))
    zc = B("zc")
    xp.multiply(rho, c, out=zc)
    if z is not None:
        zc *= z
    zc *= dvn                                             # z rho~ c~ dVn
    hic2, d1, d2, d3 = B("hic2"), B("d1"), B("d2"), B("d3")
    xp.multiply(av.ic, av.ic, out=hic2)                   # 1 / (2 c~^2)
    hic2 *= 0.5
    xp.subtract(dp, zc, out=d1)
    d1 *= l1
    d1 *= hic2
    xp.add(dp, zc, out=d3)
    d3 *= l3
    d3 *= hic2
    xp.multiply(dp, hic2, out=d2)
    d2 *= -2.0
    d2 += drho
    d2 *= l2
    rl = B("rl")
    xp.multiply(l2, rho, out=rl)                          # shear-wave strength l2 rho~
    dsum = B("dsum")
    xp.add(d1, d3, out=dsum)
    ddif = B("ddif")
    xp.subtract(d3, d1, out=ddif)
    ddif *= c                                             # (d3 - d1) c~
    a0 = B("a0")
    xp.add(dsum, d2, out=a0)                              # dissipation of mass
    return RoeWaves(d2, rl, dsum, ddif, a0, dvn)


def _assemble_flux(qL, qR, n, vgn, ha, av: RoeAverages, wv: RoeWaves, f, xp, B):
    """Stage 4: ``F = (fL + fR - |A~| dU) A / 2`` into f (nvar, ...), and the transported
    scalars upwind in the mass flux.
    """
    rL, rR, pL, pR = qL[0], qR[0], qL[4], qR[4]
    vL, vR = qL[1:4], qR[1:4]
    dvel = av.dq[1:4]
    t3, t = B("t3", 3), B("t")
    # mass fluxes mL,R = rho (V - Vg) . n
    mL, mR = B("mL"), B("mR")
    for vel, r_, m_ in ((vL, rL, mL), (vR, rR, mR)):
        _dot3(xp, vel, n, m_)
        if vgn is not None:
            m_ -= vgn
        m_ *= r_
    xp.add(mL, mR, out=f[0])
    f[0] -= wv.a0
    cn = B("cn")                                          # normal part: pL + pR - ddif + rl dVn
    xp.multiply(wv.rl, wv.dvn, out=cn)
    cn -= wv.ddif
    cn += pL
    cn += pR
    # momentum: mL uL + mR uR - a0 u~ - rl du + cn n = f0 uL + (mR - a0 w - rl) du + cn n,
    # with u~ = uL + w du, uR = uL + du and f0 = mL + mR - a0 the mass flux
    beta = B("beta")
    xp.multiply(wv.a0, av.wr, out=beta)
    beta += wv.rl
    xp.subtract(mR, beta, out=beta)
    fm = f[1:4]
    xp.multiply(vL, f[0], out=fm)
    xp.multiply(dvel, beta, out=t3)
    fm += t3
    xp.multiply(n, cn, out=t3)
    fm += t3
    fe = f[4]                    # mL hL + mR hR - dsum h~ - ddif Vn~ - d2 k~ - rl (u~ . du - Vn~ dVn)
    xp.multiply(mL, av.hL, out=fe)
    xp.multiply(mR, av.hR, out=t)
    fe += t
    xp.multiply(wv.dsum, av.h, out=t)
    fe -= t
    xp.multiply(wv.ddif, av.vn, out=t)
    fe -= t
    xp.multiply(wv.d2, av.k, out=t)
    fe -= t
    _dot3(xp, av.U, dvel, t)
    u2 = B("u2")
    xp.multiply(av.vn, wv.dvn, out=u2)
    t -= u2
    t *= wv.rl
    fe -= t
    if vgn is not None:                                   # + (pL + pR) Vg
        xp.add(pL, pR, out=t)
        t *= vgn
        fe += t
    f5 = f[:5]
    f5 *= ha
    if qL.shape[0] > 5:  # transported scalars: upwind in the mass flux
        m = f[0]
        xp.maximum(m, 0.0, out=t)
        xp.multiply(qL[5:], t, out=f[5:])
        xp.minimum(m, 0.0, out=t)
        f[5:] += qR[5:] * t
    return f


@dataclass
class RoeState:
    """Roe-averaged state and eigenvalues on a set of faces (arrays of face shape)."""

    rho: object
    u: object
    v: object
    w: object
    h: object
    c: object
    vn: object
    nx: object
    ny: object
    nz: object
    l1: object
    l2: object
    l3: object
    z: object


def roe_state(qL, qR, nx, ny, nz, vgn, gamma, entropy_fix, low_mach, xp=np, mach_cut=0.0, linear_fix=False,
              grid_velocity=None):
    """Roe averages, eigenvalues and the low-Mach factor (stages 1 and 2 of :func:`roe_flux`).

    Parameters
    ----------
    qL, qR : ndarray, shape (nvar, ...)
        Primitive face states.
    nx, ny, nz : ndarray
        Unit normal components.
    vgn : ndarray or float
        Normal grid speed [V_inf].
    linear_fix : bool or StagnationSensor
        Also apply Harten's fix to the entropy and shear waves, with the low-Mach
        scaled width ``eps z c`` (see the module docstring).
    """
    shp = np.broadcast_shapes(np.shape(qL[0]), np.shape(nx), np.shape(ny), np.shape(nz))
    n = xp.stack(xp.broadcast_arrays(*(xp.asarray(a, dtype=float) for a in (nx, ny, nz))))
    B = Workspace(xp).buffers("roe_", tuple(shp))
    av = roe_averages(qL, qR, n, vgn, gamma, xp, B)
    kin = None if grid_velocity is None else relative_kinetic_energies(qL, qR, grid_velocity, xp, B)
    l1, l2, l3, z = roe_eigenvalues(av, qL[4], qR[4], gamma, entropy_fix, low_mach, mach_cut, linear_fix, xp, B,
                                    kin)
    return RoeState(av.rho, av.U[0], av.U[1], av.U[2], av.h, av.c, av.vn, n[0], n[1], n[2], l1, l2, l3,
                    1.0 if z is None else z)


def roe_dissipation(st: RoeState, drho, du, dv, dw, dp, xp=np):
    """Dissipation |A~| dU (5, ...) for primitive jumps (Blazek Eq. 4.91, Rieper fix), with
    the wave strengths of stage 3 of :func:`roe_flux`.
    """
    shp = np.shape(st.c)
    B = Workspace(xp).buffers("roe_", tuple(shp))
    U = xp.stack([st.u, st.v, st.w])
    n = xp.stack([st.nx, st.ny, st.nz])
    ic = xp.divide(1.0, st.c)
    av = RoeAverages(None, None, st.rho, U, None, None, None, None, None, None, st.h, None, st.c, ic, st.vn, None)
    dvel = xp.stack(xp.broadcast_arrays(*(xp.asarray(a, dtype=float) + xp.zeros(shp) for a in (du, dv, dw))))
    z = None if np.isscalar(st.z) and st.z == 1.0 else st.z
    wv = roe_waves(av, n, st.l1, st.l2, st.l3, z, drho, dvel, dp, xp, B)
    k = 0.5 * (st.u ** 2 + st.v ** 2 + st.w ** 2)
    out = [None] * 5
    out[0] = wv.a0.copy()
    out[1] = wv.dsum * st.u + wv.ddif * st.nx + wv.d2 * st.u + wv.rl * (du - st.nx * wv.dvn)
    out[2] = wv.dsum * st.v + wv.ddif * st.ny + wv.d2 * st.v + wv.rl * (dv - st.ny * wv.dvn)
    out[3] = wv.dsum * st.w + wv.ddif * st.nz + wv.d2 * st.w + wv.rl * (dw - st.nz * wv.dvn)
    out[4] = (wv.dsum * st.h + wv.ddif * st.vn + wv.d2 * k
              + wv.rl * (st.u * du + st.v * dv + st.w * dw - st.vn * wv.dvn))
    return xp.stack(out)


def physical_flux(q, nx, ny, nz, vgn, gamma, xp=np):
    """Inviscid flux per unit area through a moving face, shape (5, ...)."""
    rho, u, v, w, p = q[0], q[1], q[2], q[3], q[4]
    vn = u * nx + v * ny + w * nz
    m = rho * (vn - vgn)
    e = p * (gamma / (gamma - 1.0)) + 0.5 * rho * (u * u + v * v + w * w)  # rho H
    return xp.stack([m, m * u + p * nx, m * v + p * ny, m * w + p * nz, e * (vn - vgn) + p * vgn])


def roe_flux(qL, qR, S, area, vg=None, gamma=1.4, entropy_fix=0.1, low_mach=True, xp=np, mach_cut=0.0,
             *, linear_fix=False, normal=None, half_area=None, out=None, work=None, grid_velocity=None):
    """Roe flux through faces.

    One pass over the faces in four named stages, each writing into work buffers:
    :func:`roe_averages` (jumps and Roe averages), :func:`roe_eigenvalues` (entropy and
    low-Mach fixes), :func:`roe_waves` (wave strengths) and the assembly of the flux with
    both physical fluxes.  The reference functions :func:`roe_state` and
    :func:`roe_dissipation` (used by the implicit operator) call the same first three
    stages, so a change of a fix is made in one place.

    Parameters
    ----------
    qL, qR : ndarray, shape (nvar, ...)
        Primitive states left and right of the faces.
    S : ndarray, shape (3, ...)
        Face area vectors [L^2], pointing from left to right.
    area : ndarray
        |S| [L^2].
    vg : ndarray or None
        Grid flux dx/dt . S [L^3 / T]; None for a fixed grid.
    linear_fix : bool or StagnationSensor
        Harten's fix also on the entropy and shear waves (width ``eps z c``).
    normal, half_area : ndarray, optional
        Cached ``S / area`` (3, ...) and ``area / 2``; computed when not given.
    grid_velocity : ndarray, shape (3, ...), optional
        Face velocity [V_inf] of a moving grid: the low-Mach factor then uses the Mach number
        relative to the face (:func:`relative_kinetic_energies`); None = a fixed grid.
    out : ndarray, shape (nvar, ...), optional
        Result buffer.
    work : cfd.numerics.workspace.Workspace, optional
        Work buffers (``roe_*``); temporaries are allocated without one.

    Returns
    -------
    ndarray, shape (nvar, ...)
        Flux through each face [per unit time], positive from left to right.
    """
    B = (Workspace(xp) if work is None else work).buffers("roe_", qL.shape[1:])
    n = S / area if normal is None else normal
    ha = 0.5 * area if half_area is None else half_area
    vgn = None if vg is None else vg / xp.where(area > 0, area, 1.0)   # collapsed faces: vg = 0
    f = xp.empty(qL.shape) if out is None else out
    av = roe_averages(qL, qR, n, vgn, gamma, xp, B)
    kin = None if grid_velocity is None else relative_kinetic_energies(qL, qR, grid_velocity, xp, B)
    l1, l2, l3, z = roe_eigenvalues(av, qL[4], qR[4], gamma, entropy_fix, low_mach, mach_cut, linear_fix, xp, B,
                                    kin)
    wv = roe_waves(av, n, l1, l2, l3, z, av.dq[0], av.dq[1:4], av.dq[4], xp, B)
    return _assemble_flux(qL, qR, n, vgn, ha, av, wv, f, xp, B)


def flux_jacobian(q, nx, ny, nz, gamma, xp=np):
    """Jacobian dF.n/dU of the inviscid flux, shape (..., 5, 5) (Blazek App. A.9).

    ``n`` may be scaled (an area vector): the Jacobian is linear in it.
    """
    g = gamma
    rho, u, v, w, p = q[0], q[1], q[2], q[3], q[4]
    q2 = u * u + v * v + w * w
    phi = 0.5 * (g - 1.0) * q2
    h = g / (g - 1.0) * p / rho + 0.5 * q2
    V = u * nx + v * ny + w * nz
    A = xp.empty(q.shape[1:] + (5, 5))
    z = xp.zeros_like(u)
    A[..., 0, 0] = z
    A[..., 0, 1] = nx
    A[..., 0, 2] = ny
    A[..., 0, 3] = nz
    A[..., 0, 4] = z
    for r, (vel, nr) in enumerate(((u, nx), (v, ny), (w, nz)), start=1):
        A[..., r, 0] = phi * nr - vel * V
        A[..., r, 1] = vel * nx - (g - 1.0) * u * nr
        A[..., r, 2] = vel * ny - (g - 1.0) * v * nr
        A[..., r, 3] = vel * nz - (g - 1.0) * w * nr
        A[..., r, r] += V
        A[..., r, 4] = (g - 1.0) * nr
    A[..., 4, 0] = V * (phi - h)
    A[..., 4, 1] = h * nx - (g - 1.0) * u * V
    A[..., 4, 2] = h * ny - (g - 1.0) * v * V
    A[..., 4, 3] = h * nz - (g - 1.0) * w * V
    A[..., 4, 4] = g * V
    return A


def dissipation_matrix(qL, qR, nx, ny, nz, vgn, gamma, entropy_fix, low_mach, xp=np, mach_cut=0.0,
                       linear_fix=False, grid_velocity=None):
    """Matrix |A~| (..., 5, 5) of the Roe dissipation, frozen Roe state.

    Built column by column by applying :func:`roe_dissipation` to the primitive
    jumps ``dW = (dW/dU) e_k`` of unit conservative jumps at the Roe state.
    """
    st = roe_state(qL, qR, nx, ny, nz, vgn, gamma, entropy_fix, low_mach, xp, mach_cut, linear_fix, grid_velocity)
    ir = 1.0 / st.rho
    g1 = gamma - 1.0
    q2h = 0.5 * (st.u ** 2 + st.v ** 2 + st.w ** 2)
    zero = xp.zeros_like(ir)
    # columns: d(rho, u, v, w, p)/dU_k at the Roe state
    cols = [
        (1.0 + zero, -st.u * ir, -st.v * ir, -st.w * ir, g1 * q2h),
        (zero, ir, zero, zero, -g1 * st.u),
        (zero, zero, ir, zero, -g1 * st.v),
        (zero, zero, zero, ir, -g1 * st.w),
        (zero, zero, zero, zero, g1 + zero),
    ]
    D = xp.empty(qL.shape[1:] + (5, 5))
    for k, dw in enumerate(cols):
        D[..., :, k] = xp.moveaxis(roe_dissipation(st, *dw, xp=xp), 0, -1)
    return D
