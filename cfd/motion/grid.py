"""The moving grid: node coordinates in time, swept volumes and GCL-consistent grid fluxes.

Node coordinates at time t: the rest grid ``x0``, optionally deformed by a user
function ``deformation(t) -> [x per block]`` (e.g. a control-surface deflection by
transfinite interpolation, given in the body frame at rest), then moved rigidly by the
motion's pose (:mod:`cfd.motion.rigid`).

Grid fluxes from swept volumes.  ``dV_f(a, b)`` is the volume swept by face f when its
four nodes move from ``x^a`` to ``x^b`` (the hexahedron with the face at a and at b,
whose volume is computed by the same divergence formula as the cells,
:func:`cfd.grid.metrics.cell_volumes`, so that ``V^b - V^a = sum_f dV_f`` over the six
outward faces of every cell to round-off).  With the physical-time scheme

- BDF1 (first step):  ``vg_f = dV_f(n, n+1) / dt``,
- BDF2:               ``vg_f = (3/2 dV_f(n, n+1) - 1/2 dV_f(n-1, n)) / dt``
  (after a step of another size ``(a_{n+1} dV_f(n, n+1) - a_{n-1} dV_f(n-1, n)) / dt`` with the
  variable-step weights of :func:`bdf_weights`),

the discrete geometric conservation law ``(3 V^{n+1} - 4 V^n + V^{n-1}) / (2 dt) =
sum_f vg_f`` (resp. ``(V^{n+1} - V^n) / dt``) holds exactly, so a uniform flow stays a
solution of the discrete unsteady equations on any moving or deforming grid.

Face velocities (for the moving walls): the same BDF formula applied to the face centres;
the walls replace its normal component by ``vg_f / A_f`` so that the wall's normal speed
is the one the flux sees.

References
----------
P. D. Thomas, C. K. Lombard, Geometric conservation law and its application to flow
computations on moving grids, AIAA J. 17 (1979) 1030-1037.
H. Guillard, C. Farhat, On the significance of the geometric conservation law for flow
computations on moving meshes, Comput. Methods Appl. Mech. Engrg. 190 (2000) 1467-1482.
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 6.1.3 (dual time stepping,
GCL).
"""
from __future__ import annotations

import numpy as np

from ..grid.metrics import cell_centres, cell_volumes, face_vectors

BDF = {1: (1.0, -1.0, 0.0), 2: (1.5, -2.0, 0.5)}
"""Weights (a_{n+1}, a_n, a_{n-1}) of ``dU/dt ~ (a_{n+1} U^{n+1} + a_n U^n + a_{n-1} U^{n-1}) / dt``."""


def bdf_weights(order, ratio=1.0):
    """BDF weights ``(a_{n+1}, a_n, a_{n-1})`` of a step ``dt`` after a step ``dt_old = dt / ratio``.

    ``dU/dt(t^{n+1}) ~ (a_{n+1} U^{n+1} + a_n U^n + a_{n-1} U^{n-1}) / dt`` with, for BDF2, the
    derivative at t^{n+1} of the quadratic through the three points (exact for quadratics):

        a_{n+1} = (1 + 2 w) / (1 + w),   a_n = -(1 + w),   a_{n-1} = w^2 / (1 + w),   w = dt / dt_old,

    (3/2, -2, 1/2) for w = 1 (returned as :data:`BDF`'s numbers, bit for bit); BDF1 ignores the ratio.
    The weights sum to 0, so ``a_{n+1} V^{n+1} + a_n V^n + a_{n-1} V^{n-1} = a_{n+1} (V^{n+1} - V^n)
    - a_{n-1} (V^n - V^{n-1})``: the GCL grid fluxes below use the same two weights.

    References
    ----------
    E. Hairer, S. P. Norsett, G. Wanner, Solving Ordinary Differential Equations I, 2nd ed.,
    1993, Sec. III.5 (variable step size BDF, Eq. 5.13-5.14).
    """
    w = float(ratio)
    if order == 1 or w == 1.0:
        return BDF[order]
    if not w > 0:
        raise ValueError(f"step ratio dt / dt_old = {w!r}: must be > 0")
    return (1 + 2 * w) / (1 + w), -(1 + w), w * w / (1 + w)


def swept_volumes(xa, xb):
    """Volumes swept by the faces of a block moving from nodes xa to xb [L^3].

    Parameters
    ----------
    xa, xb : ndarray, shape (3, ni, nj, nk)

    Returns
    -------
    list of 3 ndarrays
        i-faces (nI+1, nJ, nK), j-faces (nI, nJ+1, nK), k-faces (nI, nJ, nK+1); positive
        when the face moves along its area vector (towards increasing index).
    """
    out = []
    ni, nj, nk = xa.shape[1:]
    for d in range(3):
        fshape = [ni - 1, nj - 1, nk - 1]
        fshape[d] += 1
        X = np.empty((3, 2, 2, 2) + tuple(fshape))
        for p in (0, 1):
            for q in (0, 1):
                for t, x in ((0, xa), (1, xb)):
                    idx = [slice(None)] * 4
                    loc = [None, None, None]
                    tang = [a for a in range(3) if a != d]
                    for a, off in zip(tang, (p, q)):
                        idx[1 + a] = slice(off, off + fshape[a])
                        loc[a] = off
                    loc[d] = t
                    X[(slice(None), *loc)] = x[tuple(idx)]
        v = cell_volumes(*face_vectors(X))
        out.append(v[0, 0, 0])
    return out


class MovingGrid:
    """Node coordinates of a multiblock grid in time and its grid fluxes per step.

    Parameters
    ----------
    grid : cfd.grid.block.MultiBlockGrid
        The grid at rest (t = 0 pose of the motion is applied to it).
    motion : object with ``pose(t)``, optional
        A rigid motion (:data:`cfd.motion.MOTIONS`); None = no rigid motion.
    deformation : callable, optional
        ``deformation(t) -> list of (3, ni, nj, nk)`` node coordinates per block in the body
        frame at rest (before the rigid motion); None = rigid body.
    """

    def __init__(self, grid, motion=None, deformation=None):
        self.x0 = [np.asarray(b.xyz, float) for b in grid.blocks]
        self.motion = motion
        self.deformation = deformation

    def pose(self, t):
        """Rigid-body pose at time ``t`` [L/V_inf], or None for a grid that does not move rigidly."""
        return None if self.motion is None else self.motion.pose(t)

    def nodes(self, t):
        """Node coordinates per block at time t [L]."""
        x = self.x0 if self.deformation is None else [np.asarray(a, float) for a in self.deformation(t)]
        if len(x) != len(self.x0) or any(a.shape != b.shape for a, b in zip(x, self.x0)):
            raise ValueError("deformation(t) must return one node array per block with the grid's shapes")
        p = self.pose(t)
        return x if p is None else [p.apply(a) for a in x]

    def fluxes(self, times, dt, order, ratio=1.0):
        """Nodes at t^{n+1}, grid fluxes ``vg`` and face-centre velocities of one step.

        Parameters
        ----------
        times : tuple of floats
            (t^{n-1}, t^n, t^{n+1}) [L / V_inf] (t^{n-1} unused for ``order`` 1).
        dt : float
            Physical time step ``t^{n+1} - t^n``.
        ratio : float
            ``dt / (t^n - t^{n-1})``: BDF2 after a step of another size (variable-step weights,
            :func:`bdf_weights`); 1 = constant step.
        order : {1, 2}
            BDF order of the step.

        Returns
        -------
        nodes : list of ndarray (3, ni, nj, nk)
        vg : list (per block) of 3 face arrays [L^3 / T]
        uf : list (per block) of 3 arrays (3, faces...) [V_inf]
        """
        a1, a0, am = bdf_weights(order, ratio)
        xm, xn, x1 = (self.nodes(t) for t in times) if order == 2 else (None, *(self.nodes(t) for t in times[1:]))
        vg, uf = [], []
        for b in range(len(self.x0)):
            s1 = swept_volumes(xn[b], x1[b])
            if order == 2:
                s0 = swept_volumes(xm[b], xn[b])
                if (a1, am) == (1.5, 0.5):
                    vg.append([(1.5 * a - 0.5 * c) / dt for a, c in zip(s1, s0)])
                else:
                    vg.append([(a1 * a - am * c) / dt for a, c in zip(s1, s0)])
            else:
                vg.append([a / dt for a in s1])
            fc = [face_vectors(x)[1] for x in ((xm[b],) if order == 2 else ()) + (xn[b], x1[b])]
            if order == 2:
                uf.append([(a1 * c + a0 * n + am * m) / dt for m, n, c in zip(*fc)])
            else:
                uf.append([(c - n) / dt for n, c in zip(*fc)])
        return x1, vg, uf


def volumes(nodes):
    """Cell volumes per block [L^3] of node arrays (3, ni, nj, nk)."""
    return [cell_volumes(*face_vectors(x)) for x in nodes]


def centres(nodes):
    """Cell centres per block of the node arrays ``nodes``, each (3, ni - 1, nj - 1, nk - 1)."""
    return [cell_centres(x) for x in nodes]
