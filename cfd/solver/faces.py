"""Face geometry of a multiblock grid: ghost cell centres, centre-to-centre vectors and the
per-chunk face metrics the residual kernels read.

Index conventions: a block's padded cell arrays have two ghost layers per side, shape
(c, nI+4, nJ+4, nK+4); its face arrays of direction d have one more entry than cells along
d, shape (c, faces...).  :func:`cfd.grid.block.slab` builds the index tuples that pick the left
and right cells of the faces of one direction out of a padded array.

Ghost centres: physical boundaries reflect the interior centres through the face centre
(``x_g = 2 x_f - x_i``); block interfaces take the donor's centres (plus the periodic
shift).  The centre-to-centre vectors ``d`` of the faces enter the viscous and turbulence
diffusion fluxes (the corrected face gradient of :mod:`cfd.numerics.viscous`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bcs import Patch
from ..grid.block import FACES, face_axis, slab
from ..grid.connectivity import face_slice
from ..numerics.workspace import CHUNK_FACES

__all__ = ["FaceChunk", "centre_vectors", "face_chunks", "face_pairs", "ghost_centres", "mean_face_vectors", "slab"]


@dataclass
class FaceChunk:
    """The faces of one direction of a block over a range of its chunk axis.

    Index tuples: ``w`` the cell slab in a padded (nvar, ...) array (all ghost
    layers along the direction, interior across), ``f`` the faces in a face
    array (c, faces...), ``r`` the cells in a residual array (c, cells...).
    Metrics are contiguous copies: area vectors ``S`` [L^2], unit normals ``n``, half
    areas ``ha`` [L^2]; for viscous flow the centre-to-centre vectors ``d`` [L],
    ``d_s = d.S / |d|^2`` [L] and ``d_inv = d / |d|^2`` [1/L].
    """

    w: tuple
    f: tuple
    r: tuple
    S: object
    n: object
    ha: object
    d: object = None
    d_s: object = None
    d_inv: object = None


def ghost_centres(metrics, cell_shapes, connections, exchange, xp=np):
    """Cell centres with two ghost layers per block, each (3, nI+4, nJ+4, nK+4) [L].

    Physical ghosts are the interior centres reflected through the face centre; interface
    ghosts are the donor's centres, shifted by the periodic translation where there is one.

    Parameters
    ----------
    metrics : list of cfd.grid.metrics.BlockMetrics
    cell_shapes : list of tuple
        (nI, nJ, nK) per block.
    connections : dict
        ``(block, face) -> Connection`` (:func:`cfd.grid.connectivity.find_connections`).
    exchange : cfd.solver.exchange.Exchange
        Block-interface ghost exchange.
    """
    centres = []
    for b, m in enumerate(metrics):
        C = xp.zeros((3,) + tuple(n + 4 for n in cell_shapes[b]))
        C[:, 2:-2, 2:-2, 2:-2] = m.centre
        for face in FACES:
            ax, side = face_axis(face)
            S_out, xf = face_slice(m, face)
            p = Patch(b, face, 0, xf.shape[1], 0, xf.shape[2])
            for layer in (1, 2):
                C[p.ghost_index(layer, cell_shapes[b][ax])] = 2 * xf - C[p.interior_index(layer,
                                                                                          cell_shapes[b][ax])]
        centres.append(C)
    exchange(centres)
    for (b, face), con in connections.items():      # periodic interfaces: donor centre + shift
        if not con.mask.any() or not np.any(con.shift):
            continue
        ax, side = face_axis(face)
        t1, t2 = np.nonzero(con.mask)
        for layer in (1, 2):
            a = 2 - layer if side == 0 else cell_shapes[b][ax] + 1 + layer
            idx = [t1 + 2, t2 + 2]
            idx.insert(ax, np.full_like(t1, a))
            centres[b][(slice(None), *idx)] += con.shift[:, t1, t2]
    return centres


def centre_vectors(centres, cell_shapes):
    """Per block, per direction d: ``centre_R - centre_L`` on the faces, (3, faces...) [L]."""
    out = []
    for b, C in enumerate(centres):
        dv = []
        for d in range(3):
            other = [slice(2, -2)] * 3
            n = cell_shapes[b][d]
            other[d] = slice(2, n + 3)
            R = C[(slice(None), *other)]
            other[d] = slice(1, n + 2)
            L = C[(slice(None), *other)]
            dv.append(R - L)
        out.append(dv)
    return out


def mean_face_vectors(metrics):
    """Per block, per direction: the mean of a cell's two face vectors, (3, nI, nJ, nK) [L^2]
    (the spectral radius of :meth:`cfd.solver.system.FlowSystem.spectral_radius`).
    """
    return [[0.5 * (s[slab(4, 1 + d, 1, None)] + s[slab(4, 1 + d, 0, -1)]) for d, s in enumerate(m.S)]
            for m in metrics]


def face_chunks(metrics, cell_shapes, dvec=None, xp=np):
    """Split the faces of every block and direction into :class:`FaceChunk` s of about
    ``CHUNK_FACES`` faces (so the kernels' work buffers stay in cache) with their metrics.

    Parameters
    ----------
    metrics : list of cfd.grid.metrics.BlockMetrics
    cell_shapes : list of tuple
    dvec : list, optional
        :func:`centre_vectors`; given for viscous flow (the chunks then carry ``d``,
        ``d_s``, ``d_inv``).

    Returns
    -------
    list (per block) of list (per direction) of FaceChunk
    """
    out = []
    for b, m in enumerate(metrics):
        nc = cell_shapes[b]
        per_dir = []
        for d in range(3):
            t = 1 if d == 0 else 0                   # chunk axis
            fshape = list(nc)
            fshape[d] += 1
            width = max(1, CHUNK_FACES * fshape[t] // int(np.prod(fshape)))
            chunks = []
            for t0 in range(0, nc[t], width):
                t1 = min(t0 + width, nc[t])
                w = [slice(2, -2)] * 3
                w[d] = slice(None)
                w[t] = slice(2 + t0, 2 + t1)
                f = [slice(None)] * 3
                f[t] = slice(t0, t1)
                fi = (slice(None), *f)
                S = xp.ascontiguousarray(m.S[d][fi])
                A = m.area[d][tuple(f)]
                # collapsed faces (zero area, e.g. a wing-tip block's edges) carry no flux
                ch = FaceChunk((slice(None), *w), fi, fi, S, S / xp.where(A > 0, A, 1.0), 0.5 * A)
                if dvec is not None:
                    dv = xp.ascontiguousarray(dvec[b][d][fi])
                    idd = 1.0 / xp.sum(dv * dv, axis=0)
                    ch.d, ch.d_s, ch.d_inv = dv, xp.sum(dv * S, axis=0) * idd, dv * idd
                chunks.append(ch)
            per_dir.append(chunks)
        out.append(per_dir)
    return out


def face_pairs(system, gpad, axes):
    """Global cell indices either side of every interior face along ``axes``.

    Parameters
    ----------
    system : FlowSystem
        Its ``cell_shapes`` give the block sizes.
    gpad : list of ndarray
        Per block, the padded global cell index (nI+4, nJ+4, nK+4) int, -1 where no cell.
    axes : iterable of int
        Face directions (0 i, 1 j, 2 k).

    Returns
    -------
    left, right : ndarray (nfaces,) int
        The two cells of each face whose both sides are cells (ghost layers included, so
        block interfaces appear once from each side).
    """
    rows, cols = [], []
    for b, shp in enumerate(system.cell_shapes):
        for d in axes:
            n = shp[d]
            other = [slice(2, -2)] * 3
            other[d] = slice(None)
            G = gpad[b][tuple(other)]
            iL, iR = G[slab(3, d, 1, n + 2)], G[slab(3, d, 2, n + 3)]
            m = (iL >= 0) & (iR >= 0)
            rows.append(iL[m])
            cols.append(iR[m])
    if not rows:
        return np.zeros(0, int), np.zeros(0, int)
    return np.concatenate(rows), np.concatenate(cols)
