"""Exact distance from cell centres to the wall surface of a multiblock grid.

The wall surface is the union of the wall faces' quadrilaterals, each split into
two triangles along its ``(0,0)-(1,1)`` diagonal; the distance of a cell centre
is the distance to the nearest point of that triangulated surface (not to the
nearest wall face centre or wall node).  For a planar wall face the triangles
are the face exactly; for a warped face the split surface deviates from the
bilinear face by at most a quarter of the face's warp (the distance between
its two diagonals), which is second order in the face size.

Algorithm
---------
1. Gather the wall triangles of all blocks (:func:`wall_triangles`): every face
   cell of a boundary spec whose type is a wall (``adiabatic_wall``,
   ``slip_wall``: the :data:`cfd.bcs.BCS` classes with ``is_wall``), within the
   spec's ``range1``/``range2``, less the cells found connected to another face
   (C-grid wake cuts, block interfaces), exactly as the flow solver does.
2. Group the triangles by size (radius ``r`` = largest centroid-vertex
   distance, classes of a factor 2) and build one ``scipy.spatial.cKDTree`` on
   the centroids of each class.
3. For every cell centre ``p`` take the ``k`` nearest centroids of each class
   as candidates and compute the exact point-triangle distances over the
   (cells x candidates) array, vectorised (Ericson 2005, Sec. 5.1.5, closest
   point on a triangle by Voronoi regions; degenerate triangles, e.g. at a
   pole, are the union of their edges and use point-segment distances).
4. Exact refinement (not heuristic): a triangle ``T`` of class ``c`` that is
   not a candidate has ``|p - c_T| >= d_k`` (the k-th candidate centroid
   distance of that class), so ``dist(p, T) >= d_k - R_c`` with ``R_c`` the
   largest radius in the class.  Where the best candidate distance ``d*``
   exceeds ``d_k - R_c``, every triangle of the class that could be nearer has
   its centroid within ``d* + R_c`` of p: a k-d tree ball query of that radius
   lists them all, and their exact distances update ``d*``.  The result is the
   exact minimum over all wall triangles (to round-off).

No Python loop runs over cells: the loops are over size classes and memory
chunks of cells (the ball query's per-cell lists are flattened by one
concatenation per chunk).

How the turbulence models use it
--------------------------------
Menter's BSL/SST blending functions F1, F2 (arguments ``sqrt(k)/(beta* omega
d)``, ``500 nu/(d^2 omega)``, ``4 rho sigma_w2 k/(CD_kw d^2)``), the SST
eddy-viscosity limiter (F2) and the Spalart-Allmaras destruction term
``c_w1 f_w (nu~/d)^2`` and ``S~ = Omega + nu~ f_v2/(kappa d)^2`` all take
``d`` as computed here, once per grid (again per step on a moving grid, in the
body frame it is unchanged for a rigid motion).  The wall omega of Menter
(``omega_w = 60 nu/(beta_1 d_1^2)``, ``d_1`` the first-cell distance) uses the
distance of the first cell centre, which on a wall-resolved grid is about half
the first cell height.

References
----------
C. Ericson, Real-Time Collision Detection, Morgan Kaufmann, 2005, Sec. 5.1.5
"Closest point on triangle to point" (and Sec. 5.1.2 for segments).
F. R. Menter, "Two-equation eddy-viscosity turbulence models for engineering
applications", AIAA J. 32(8), 1994 (wall distance in F1, F2).
P. R. Spalart and S. R. Allmaras, "A one-equation turbulence model for
aerodynamic flows", AIAA Paper 92-0439, 1992 (``d`` in the destruction term).
NASA Turbulence Modeling Resource, https://turbmodels.larc.nasa.gov (the
models' definitions use the distance to the nearest wall).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..bcs import BCS
from ..grid.block import face_axis
from ..grid.connectivity import find_connections
from ..grid.metrics import BlockMetrics, cell_centres

#: Boundary types treated as walls (the registry's classes with ``is_wall``).
WALL_TYPES = frozenset(name for name, cls in BCS.items() if getattr(cls, "is_wall", False))

# Chunk sizes bound the memory, not the result (every cell's distance is computed alike in any
# chunk).  NACA 0012 225x65 (14 336 cells), traced peak and CPU time of the wall distance:
# 400 000 / 20 000: 224 MiB, 2.0 s; 50 000 / 2 000: 36 MiB, 1.6 s (the ball query's per-cell
# Python lists of 20 000 cells alone held about 70 MiB).
_CHUNK_PAIRS = 50_000   # (cells x candidates) evaluated at once (about 20 arrays of 3 x 8 bytes each)
_CHUNK_BALL = 2_000     # cells per ball query in the exact refinement


def _parse(spec):
    """(block, face, range1, range2) of a wall spec, or None if it is not a wall."""
    if hasattr(spec, "face"):
        typ = getattr(spec, "type", None)
        if typ is not None and typ not in WALL_TYPES:
            return None
        return int(spec.block), spec.face, getattr(spec, "range1", None), getattr(spec, "range2", None)
    spec = tuple(spec)
    if len(spec) not in (2, 4):
        raise ValueError(f"wall face {spec!r}: give (block, face) or (block, face, range1, range2)")
    return (int(spec[0]), spec[1]) + ((spec[2], spec[3]) if len(spec) == 4 else (None, None))


def wall_triangles(grid, wall_faces, exclude_connected=True):
    """Wall triangles of a grid, shape (ntri, 3 vertices, 3 coordinates) [L].

    Parameters
    ----------
    grid : MultiBlockGrid
    wall_faces : iterable
        :class:`cfd.solver.system.BoundarySpec` objects (those whose type is not
        in :data:`WALL_TYPES` are ignored, so the whole boundary list of a case
        can be passed), or tuples ``(block, face)`` / ``(block, face, range1,
        range2)`` (always walls; ranges are half-open cell ranges along the
        face's two tangential axes in i, j, k order, None = all).
    exclude_connected : bool
        Leave out face cells connected to another face (wake cuts, interfaces,
        periodic faces), as the flow solver does.
    """
    conn = None
    tris = []
    for spec in wall_faces:
        p = _parse(spec)
        if p is None:
            continue
        b, face, r1, r2 = p
        if not 0 <= b < len(grid.blocks):
            raise ValueError(f"wall face block {b} out of range 0..{len(grid.blocks) - 1}")
        ax, side = face_axis(face)
        x = grid.blocks[b].xyz
        nodes = np.take(x, x.shape[1 + ax] - 1 if side else 0, axis=1 + ax)  # (3, n1, n2)
        t1, t2 = nodes.shape[1] - 1, nodes.shape[2] - 1
        sel = np.zeros((t1, t2), bool)
        a1 = r1 or (0, t1)
        a2 = r2 or (0, t2)
        sel[a1[0]:a1[1], a2[0]:a2[1]] = True
        if exclude_connected:
            if conn is None:
                conn = find_connections([BlockMetrics.from_nodes(bl.xyz) for bl in grid.blocks], grid.periodic)
            sel &= ~conn[(b, face)].mask
        n00 = nodes[:, :-1, :-1][:, sel].T
        n10 = nodes[:, 1:, :-1][:, sel].T
        n11 = nodes[:, 1:, 1:][:, sel].T
        n01 = nodes[:, :-1, 1:][:, sel].T
        tris.append(np.stack([n00, n10, n11], 1))
        tris.append(np.stack([n00, n11, n01], 1))
    if not tris:
        return np.empty((0, 3, 3))
    return np.concatenate(tris)


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _sdiv(n, d):
    ok = d != 0
    return np.where(ok, n / np.where(ok, d, 1.0), 0.0)


def _seg_dist2(p, a, b):
    """Squared distance of points p to segments ab (Ericson Sec. 5.1.2), arrays (3, ...)."""
    ab = b - a
    t = np.clip(_sdiv(_dot(p - a, ab), _dot(ab, ab)), 0.0, 1.0)
    q = a + t * ab - p
    return _dot(q, q)


def point_triangle_distance(p, a, b, c, degenerate=None):
    """Exact distance of points p to triangles abc, all arrays (3, ...) broadcastable.

    Ericson (2005), Sec. 5.1.5: the closest point is found from the Voronoi
    region of p (three vertices, three edges, interior), tested in that order.
    Where ``degenerate`` (zero-area triangle) the distance is the minimum over
    the three edges.
    """
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = _dot(ab, ap), _dot(ac, ap)
    bp = p - b
    d3, d4 = _dot(ab, bp), _dot(ac, bp)
    cp = p - c
    d5, d6 = _dot(ab, cp), _dot(ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    # barycentric (v, w) of the closest point q = a + v ab + w ac, region by region
    s = va + vb + vc
    v_face, w_face = _sdiv(vb, s), _sdiv(vc, s)
    v_ab = _sdiv(d1, d1 - d3)
    w_ac = _sdiv(d2, d2 - d6)
    w_bc = _sdiv(d4 - d3, (d4 - d3) + (d5 - d6))
    conds = [(d1 <= 0) & (d2 <= 0),                                  # vertex a
             (d3 >= 0) & (d4 <= d3),                                  # vertex b
             (vc <= 0) & (d1 >= 0) & (d3 <= 0),                       # edge ab
             (d6 >= 0) & (d5 <= d6),                                  # vertex c
             (vb <= 0) & (d2 >= 0) & (d6 <= 0),                       # edge ac
             (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)]         # edge bc
    v = np.select(conds, [0.0, 1.0, v_ab, 0.0, 0.0, 1.0 - w_bc], v_face)
    w = np.select(conds, [0.0, 0.0, 0.0, 1.0, w_ac, w_bc], w_face)
    q = ab * v + ac * w - ap  # q - p
    d2_ = _dot(q, q)
    if degenerate is not None and np.any(degenerate):
        m = np.broadcast_to(degenerate, d2_.shape)
        e = np.minimum(np.minimum(_seg_dist2(p, a, b), _seg_dist2(p, b, c)), _seg_dist2(p, c, a))
        d2_ = np.where(m, e, d2_)
    return np.sqrt(d2_)


def _eval(pts, tri, degen, cand):
    """Minimum exact distance of pts (n, 3) over candidate triangles cand (n, m), chunked."""
    n, m = cand.shape
    out = np.empty(n)
    step = max(1, _CHUNK_PAIRS // max(m, 1))
    for s in range(0, n, step):
        c = cand[s:s + step]
        p = pts[s:s + step].T[:, :, None]
        t = tri[c]  # (nc, m, 3 vertices, 3)
        a, b, cc = (np.moveaxis(t[:, :, v, :], -1, 0) for v in range(3))
        out[s:s + step] = point_triangle_distance(p, a, b, cc, degen[c]).min(axis=1)
    return out


def distance_to_triangles(points, tri, k=12):
    """Exact distance [L] of points (n, 3) to the union of triangles tri (ntri, 3, 3).

    Candidates from k-d trees on the triangle centroids per size class, with
    the exact safety check of the module docstring (k doubled where needed).
    """
    points = np.asarray(points, float).reshape(-1, 3)
    n = len(points)
    if len(tri) == 0:
        return np.full(n, np.inf)
    cen = tri.mean(axis=1)
    rad = np.sqrt(((tri - cen[:, None, :]) ** 2).sum(-1)).max(1)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area2 = (np.cross(e1, e2) ** 2).sum(-1)
    scale2 = np.maximum((e1 ** 2).sum(-1), (e2 ** 2).sum(-1))
    degen = area2 <= (1e-12 * scale2) ** 2
    rpos = rad[rad > 0]
    rmin = rpos.min() if rpos.size else 1.0
    cls = np.floor(np.log2(np.maximum(rad, rmin) / rmin)).astype(int)
    classes = []
    for c in np.unique(cls):
        ids = np.nonzero(cls == c)[0]
        classes.append((ids, cKDTree(cen[ids]), rad[ids].max()))
    # first pass: the k nearest centroids of every class give an upper bound on the distance
    cands, bounds = [], []
    for ids, tree, R in classes:
        kc = min(k, len(ids))
        d, j = tree.query(points, k=kc)
        d, j = d.reshape(n, kc), j.reshape(n, kc)
        cands.append(ids[j])
        bounds.append(d[:, -1] - R if kc < len(ids) else np.full(n, np.inf))
    best = _eval(points, tri, degen, np.concatenate(cands, axis=1))
    # exact refinement: a triangle of class c closer than ``best`` has its centroid within
    # best + R_c of p, so a ball query of that radius finds every triangle that can still win
    for (ids, tree, R), bound in zip(classes, bounds):
        todo = np.nonzero(best > bound)[0]
        for s in range(0, todo.size, _CHUNK_BALL):
            t = todo[s:s + _CHUNK_BALL]
            lists = tree.query_ball_point(points[t], best[t] + R, return_sorted=False)
            lens = np.fromiter((len(x) for x in lists), int, len(lists))
            if not lens.sum():
                continue
            cell = np.repeat(t, lens)
            tid = ids[np.concatenate([np.asarray(x, dtype=np.intp) for x in lists if len(x)])]
            for q in range(0, cell.size, _CHUNK_PAIRS):
                c, i = cell[q:q + _CHUNK_PAIRS], tid[q:q + _CHUNK_PAIRS]
                tr = tri[i]
                a, b, cc = (tr[:, v, :].T for v in range(3))
                dist = point_triangle_distance(points[c].T, a, b, cc, degen[i])
                np.minimum.at(best, c, dist)
    return best


def wall_distance(grid, wall_faces, xp=np, k=12, exclude_connected=True):
    """Exact distance [L] from every cell centre to the wall surface.

    Parameters
    ----------
    grid : MultiBlockGrid
    wall_faces : iterable
        Boundary specs or ``(block, face[, range1, range2])`` tuples (see
        :func:`wall_triangles`); non-wall specs are skipped.
    xp : module
        Array module of the returned arrays (numpy or cupy); the search itself
        runs on the CPU (scipy k-d trees).
    k : int
        Initial number of candidate triangles per size class; only speed
        depends on it (the safety check makes the result exact for any k).
    exclude_connected : bool
        Leave connected face cells (wake cuts, interfaces) out of the wall.

    Returns
    -------
    list of arrays
        One per block, of the block's cell shape (nI, nJ, nK); ``inf`` where
        the grid has no wall.  Cell centres are the node averages
        (:func:`cfd.grid.metrics.cell_centres`).  Accuracy: the exact
        distance to the triangulated wall to round-off (about 1e-16 times the
        coordinate magnitude).
    """
    tri = wall_triangles(grid, wall_faces, exclude_connected)
    cents = [cell_centres(b.xyz) for b in grid.blocks]
    pts = np.concatenate([c.reshape(3, -1).T for c in cents])
    d = distance_to_triangles(pts, tri, k)
    out, pos = [], 0
    for b, c in zip(grid.blocks, cents):
        nc = b.ncells
        out.append(xp.asarray(d[pos:pos + nc].reshape(b.cell_shape)))
        pos += nc
    return out
