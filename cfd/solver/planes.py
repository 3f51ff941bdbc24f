"""Plane-implicit preconditioner: exact sparse LU of the couplings inside grid planes.

On a 3D RANS grid the implicit matrix ``diag(V / dt) + dR1/dU`` is too large for a
sparse LU (3D fill), and an incomplete LU of it (SuperLU's ILUTP) is both slow to
build and weak once the CFL number is large.  The stiff couplings of a
wall-resolved grid lie across the boundary layer (wall-normal) and along the
chord; the spanwise ones are weak by comparison.  This module drops the
couplings along one grid axis (``axis``, the spanwise k of the SACCON blocks)
and factorises what is left exactly: the matrix falls apart into independent 2D
plane problems (each a C-grid station plane with its wake and tip blocks, the
2D fill of a sparse LU), so one SuperLU factorisation of the reduced matrix is
cheap, and it preconditions restarted-free GMRES (:func:`cfd.solver.implicit.fgmres`)
on the full matrix.  This is the block (plane) Jacobi method in the dropped
direction, with the diagonal blocks solved exactly; the diagonal itself keeps
the contributions of the dropped faces (the cell's own flux derivatives), so the
splitting stays diagonally dominant where the full matrix is.

Planes are found from the connectivity, not from block names: two cells belong
to the same plane when they share a face whose direction is not ``axis`` (inside a
block or across a block interface); the planes are the connected components of
that graph.  A 2D grid (one cell along ``axis``) is a single plane: the
preconditioner is then the exact LU.

Planes and lines (:class:`PlanePreconditioner` with ``lines=True``, the
``"planes_lines"`` preconditioner): where the grid is thin along ``axis`` the
dropped couplings are the strong ones, and the plane Jacobi method alone is weak.
On the SACCON that is the tip: the cells next to the tip cap are 60-100 um across
in the spanwise direction and millimetres tall, and on the coarse half span at
alpha 10 deg (CFL 100) GMRES(20) with the planes alone reached a
relative linear residual of only 1.3e-2, its worst cells in the tip vortex.  A
second, multiplicative stage solves the lines along ``axis`` exactly (the
connected components of the ``axis`` faces: block-tridiagonal systems, whose LU
has no fill) on the residual the plane solve leaves:

    z = P^-1 v,   z <- z + L^-1 (v - A z),

which is one alternating-direction sweep of block (plane, then line) Gauss-Seidel
on the two splittings, a fixed linear operator and so a valid right
preconditioner of GMRES.  On the same state it reached 8.4e-4 in 6 iterations
(0.8 s against 2.6 s).

Single-precision plane factors (``precision="single"``): the in-plane matrix is rounded to
float32 and factorised by SuperLU's single-precision routines; GMRES and the products with
the matrix stay in double precision, so only the preconditioner is perturbed (by the
rounding, relative 6e-8 per entry).  On the coarse SACCON half span (276 480 unknowns in
the planes, fill 36.5e6) the factorisation took 2.5-2.9 s of CPU against 3.4-3.7 s in double
precision, and GMRES needed the same iterations to 0.05 and to 1e-3 on the 10 deg state
(steady CFL 1000, and with the dual-time diagonal), with the same true residuals (measured
with other jobs running).  Mixed-precision preconditioning: Arioli & Duff 2009; Higham &
Mary 2022.

References
----------
M. Arioli, I. S. Duff, "Using FGMRES to obtain backward stability in mixed precision",
Electron. Trans. Numer. Anal. 33 (2009) 31-44.
N. J. Higham, T. Mary, "Mixed precision algorithms in numerical linear algebra", Acta
Numer. 31 (2022) 347-414.
Y. Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, 2003,
Sec. 10.2 (block Jacobi preconditioners), Sec. 12.3 (multiplicative combinations
of preconditioners) and Alg. 9.5 (right-preconditioned GMRES).
D. J. Mavriplis, "Multigrid strategies for viscous flow solvers on anisotropic
unstructured meshes", J. Comput. Phys. 145 (1998) 141-165 (implicit solution
along the strongly coupled directions of stretched grids).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph

from ..numerics.lagged import factorise_symmetric
from .faces import face_pairs
from .line_order import ThomasLines
from .threads import thread_pool


def _components(system, gpad, axes):
    """Connected components of the graph of the cell faces along ``axes`` (ncells,) int."""
    N = system.ncells
    r, c = face_pairs(system, gpad, axes)
    g = sp.coo_matrix((np.ones(r.size), (r, c)), shape=(N, N))
    return csgraph.connected_components(g, directed=False)[1]


def _check_axis(axis):
    if axis not in (0, 1, 2):
        raise ValueError(f"plane axis = {axis!r}: must be 0 (i), 1 (j) or 2 (k)")


def plane_ids(system, gpad, axis=2):
    """Plane number of every cell, (ncells,) int.

    Parameters
    ----------
    system : FlowSystem
    gpad : list of ndarray
        Padded global cell numbers per block, interface ghosts holding the donor
        cell numbers and physical ghosts -1 (:class:`cfd.solver.implicit.ImplicitOperator`).
    axis : int
        Block axis whose couplings are dropped (0 i, 1 j, 2 k).

    Returns
    -------
    ndarray, shape (ncells,)
        Connected components of the face graph without the ``axis`` faces.
    """
    _check_axis(axis)
    return _components(system, gpad, [d for d in range(3) if d != axis])


def line_ids(system, gpad, axis=2):
    """Line number of every cell, (ncells,) int: the connected components of the faces
    along ``axis`` only (grid lines in that direction, continued across block interfaces).
    """
    _check_axis(axis)
    return _components(system, gpad, [axis])


class PlaneRestriction:
    """The in-plane part of CSC matrices of one fixed sparsity pattern.

    Parameters
    ----------
    plane : ndarray, shape (ncells,)
        Plane number per cell (:func:`plane_ids`).
    block : int
        Unknowns per cell (rows ``block * cell + component``).
    """

    def __init__(self, plane, block):
        self.plane = np.repeat(np.asarray(plane), block)
        self._pattern = None

    def restrict(self, A, same_pattern=False):
        """CSC matrix of the entries of A (any sparse format) whose row and column lie in
        one plane.  ``same_pattern``: A is CSC with the pattern of the previous call
        (the implicit operator's fixed pattern), so the selection is reused.
        """
        A = A.tocsc()
        if not (same_pattern and self._pattern is not None):
            col = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
            keep = self.plane[A.indices] == self.plane[col]
            indptr = np.concatenate([[0], np.cumsum(np.bincount(col[keep], minlength=A.shape[1]))])
            self._pattern = (keep, A.indices[keep].astype(np.int32), indptr.astype(np.int32))
        keep, indices, indptr = self._pattern
        return sp.csc_matrix((A.data[keep], indices, indptr), shape=A.shape)

    def factorise(self, A, same_pattern=False, threads=1, precision="double"):
        """LU of the in-plane part of A (see :meth:`restrict`); with ``threads`` > 1 the
        planes are split into that many groups factorised side by side (:class:`GroupedLU`);
        ``precision`` "single": factors in float32 (:class:`SingleLU`).
        """
        B = self.restrict(A, same_pattern)
        fac = FACTORISATIONS[precision]
        if threads > 1 and int(self.plane.max(initial=0)) >= 1:
            return GroupedLU(B, self.plane, threads, fac)
        return fac(B)


class SingleLU:
    """Sparse LU of a double-precision matrix rounded to float32; ``solve`` takes and returns
    float64 vectors (the solve itself in single precision).
    """

    def __init__(self, A):
        self.lu = factorise_symmetric(sp.csc_matrix(A, dtype=np.float32))
        self.shape = A.shape

    def solve(self, v):
        """``A^-1 v`` in single precision, v of shape (n,); returns float64."""
        return self.lu.solve(np.asarray(v, dtype=np.float32)).astype(np.float64)


FACTORISATIONS = {"double": factorise_symmetric, "single": SingleLU}
"""Plane factorisations by precision name."""


class GroupedLU:
    """Sparse LU of a block-diagonal matrix (independent planes or lines), the blocks split
    into ``threads`` groups of about equal size that are factorised and solved in a thread
    pool.  SuperLU releases the GIL in its factorisation and solves (measured: the main
    thread kept running through a factorisation), so the groups run in parallel on a machine
    with free cores.  ``solve`` gives the same result as the LU of the whole matrix, to
    round-off (the fill orderings of the groups differ).

    Parameters
    ----------
    B : scipy.sparse matrix, shape (N, N)
        Block diagonal by ``block_of`` (no entry couples two blocks).
    block_of : ndarray, shape (N,)
        Block (plane or line) number of every unknown.
    threads : int
    factorise : callable
        ``factorise(B_group)`` returns an object with ``solve`` (default double-precision SuperLU).
    """

    def __init__(self, B, block_of, threads, factorise=factorise_symmetric):
        nb = int(block_of.max()) + 1
        size = np.bincount(block_of, minlength=nb)
        group = np.zeros(nb, dtype=np.int64)
        load = np.zeros(threads)
        for b in np.argsort(size)[::-1]:                       # largest first, to the lightest group
            g = int(np.argmin(load))
            group[b] = g
            load[g] += size[b]
        g_of = group[block_of]
        B = B.tocsr()
        self.index = [np.flatnonzero(g_of == g) for g in range(threads) if np.any(g_of == g)]
        subs = [B[ix][:, ix].tocsc() for ix in self.index]
        self._pool = thread_pool(len(self.index))
        self.lus = list(self._pool.map(factorise, subs))
        self.shape = B.shape

    def solve(self, v):
        """Solve with every block's LU factors, the blocks in parallel; ``v`` and the result have shape (n,)."""
        out = np.empty(self.shape[0])

        def one(k):
            out[self.index[k]] = self.lus[k].solve(np.ascontiguousarray(v[self.index[k]]))
        list(self._pool.map(one, range(len(self.index))))
        return out


class PlaneFactors:
    """Factors of one matrix for :class:`PlanePreconditioner`: ``apply(A)`` gives the
    preconditioner ``v -> M^-1 v`` to use with the current matrix A (which the
    multiplicative line stage needs; the factors may be of an earlier matrix).
    """

    def __init__(self, plane_lu, line_lu=None):
        self.plane_lu, self.line_lu = plane_lu, line_lu

    def apply(self, A):
        """The preconditioner ``v -> M^-1 v`` for the matrix ``A``: plane solve, then line solve where present."""
        P = self.plane_lu.solve
        if self.line_lu is None:
            return P
        L = self.line_lu.solve

        def two_stage(v):
            z = P(v)
            z += L(v - A @ z)
            return z
        return two_stage


class PlanePreconditioner:
    """The plane (and optionally line) preconditioner of matrices of one sparsity pattern.

    Parameters
    ----------
    plane : ndarray, shape (ncells,)
        Plane number per cell (:func:`plane_ids`).
    block : int
        Unknowns per cell.
    line : ndarray, shape (ncells,), optional
        Line number per cell (:func:`line_ids`): adds the multiplicative line stage
        (see the module docstring).
    threads : int
        Worker threads of the factorisations and solves (:class:`GroupedLU`); 1: one LU
        of all planes.
    precision : {"double", "single"}
        Of the plane factors (module docstring); the line stage stays in double precision.
    line_order : list of ndarray, optional
        The lines' cells in line order (:func:`cfd.solver.line_order.ordered_lines`): the
        line stage is then factorised by the block Thomas algorithm
        (:class:`cfd.solver.line_order.ThomasLines`) instead of SuperLU; same solves to
        round-off.
    """

    def __init__(self, plane, block, line=None, threads=1, line_order=None, precision="double"):
        if not (isinstance(threads, int) and threads >= 1):
            raise ValueError(f"threads = {threads!r}: must be an integer >= 1")
        if precision not in FACTORISATIONS:
            raise ValueError(f"plane precision {precision!r} not in {sorted(FACTORISATIONS)}")
        self.precision = precision
        self.plane_ids = np.asarray(plane)
        self.line_ids = None if line is None else np.asarray(line)
        self.threads = threads
        self.line_order = line_order
        self._planes = PlaneRestriction(plane, block)
        self._lines = None
        if line is not None:
            self._lines = PlaneRestriction(line, block) if line_order is None else \
                ThomasLines(line_order, block, self.plane_ids.size)

    def scalar(self):
        """The same preconditioner for one unknown per cell (the turbulence equations)."""
        return PlanePreconditioner(self.plane_ids, 1, self.line_ids, self.threads, self.line_order, self.precision)

    def factorise(self, A, same_pattern=False):
        """:class:`PlaneFactors` of A (see :meth:`PlaneRestriction.restrict`)."""
        return PlaneFactors(self._planes.factorise(A, same_pattern, self.threads, self.precision),
                            None if self._lines is None else self._lines.factorise(A, same_pattern, self.threads))
