"""Line-implicit preconditioner: block-tridiagonal solves along the grid lines of each block.

The cells of one block along one of its axes form lines; the couplings of the implicit
matrix along a line are block tridiagonal (one ``nb x nb`` block per cell and neighbour),
and dropping every other coupling leaves independent block-tridiagonal systems, solved
exactly by the block Thomas algorithm.  All lines of equal length are solved together:
the algorithm loops over the position along the line and works, vectorised, on every
line at once (batched ``nb x nb`` inverses and products), so there is no loop over cells.
Lines end at block boundaries (block Jacobi across interfaces).

One axis alone is the line Jacobi method.  Sweeps along several axes are combined
multiplicatively, each on the residual the previous ones leave,

    z = L_1^-1 v,   z <- z + L_a^-1 (v - A z)   (a = 2, 3, ...),

a fixed linear operator (the factors do not change during a solve) and so a valid right
preconditioner of GMRES (:func:`cfd.solver.implicit.fgmres`).  Its factors hold three
``nb x nb`` blocks per cell and axis (no fill), against the 2D fill of the plane LU
(:mod:`cfd.solver.planes`).

Factorisation along a line of blocks ``L_m, D_m, U_m`` (m = 0 .. n-1):

    D'_0 = D_0,   E_m = D'_m^-1 U_m,   D'_m = D_m - L_m E_(m-1);

solve: ``y_m = D'_m^-1 (b_m - L_m y_(m-1))``, then ``x_m = y_m - E_m x_(m+1)``.

References
----------
Y. Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, 2003, Sec. 10.2
(block Jacobi and line relaxation), Sec. 12.3 (multiplicative combinations).
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 9.2 (line-implicit
methods, block-tridiagonal systems).
D. J. Mavriplis, J. Comput. Phys. 145 (1998) 141-165 (implicit lines on stretched grids).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["block_lines", "LinePositions", "LineFactors", "LineSweeps", "LineSweepPreconditioner"]


def block_lines(system, gpad, axis):
    """Global cell numbers of the grid lines along ``axis`` of every block, grouped by length.

    Parameters
    ----------
    system : FlowSystem
    gpad : list of ndarray
        Padded global cell numbers per block (:class:`cfd.solver.implicit.ImplicitOperator`).
    axis : int
        Block axis of the lines (0 i, 1 j, 2 k).

    Returns
    -------
    list of ndarray
        One (nlines, n) int array per line length n, cells in line order.
    """
    if axis not in (0, 1, 2):
        raise ValueError(f"line axis = {axis!r}: must be 0 (i), 1 (j) or 2 (k)")
    groups = {}
    for b, shp in enumerate(system.cell_shapes):
        G = np.moveaxis(gpad[b][2:-2, 2:-2, 2:-2], axis, -1).reshape(-1, shp[axis])
        groups.setdefault(shp[axis], []).append(G)
    return [np.concatenate(v) for _, v in sorted(groups.items())]


class LinePositions:
    """Positions in the data array of a CSC matrix of fixed pattern of the ``nb x nb`` blocks
    that couple each line cell with itself and with its line neighbours.
    """

    def __init__(self, A, lines, nb):
        A = sp.csc_matrix(A)
        A.sort_indices()
        N = A.shape[0]
        key = np.repeat(np.arange(N, dtype=np.int64), np.diff(A.indptr)) * N + A.indices
        a = np.arange(nb)
        self.groups = []
        for cells in lines:
            prev = np.concatenate([cells[:, :1], cells[:, :-1]], axis=1)     # row m, column m-1
            nxt = np.concatenate([cells[:, 1:], cells[:, -1:]], axis=1)      # row m, column m+1
            out = []
            for col in (cells, prev, nxt):
                r = nb * cells[..., None, None] + a[:, None]
                c = nb * col[..., None, None] + a[None, :]
                k = c * N + r
                pos = np.searchsorted(key, k)
                found = key[np.minimum(pos, key.size - 1)] == k
                out.append((np.where(found, pos, 0), found))
            # the first cell has no lower neighbour, the last no upper one
            out[1][1][:, 0] = False
            out[2][1][:, -1] = False
            self.groups.append(out)
        self.nnz = A.nnz

    def blocks(self, A):
        """(D, L, U) per line group, each of shape (nlines, n, nb, nb)."""
        if A.nnz != self.nnz:
            raise ValueError(f"matrix with {A.nnz} non-zeros: the line positions were found for {self.nnz}")
        d = A.data
        return [tuple(np.where(f, d[p], 0.0) for p, f in grp) for grp in self.groups]


class LineFactors:
    """Block Thomas factors of the lines of one axis; ``solve(v)`` with v of shape (N,).

    Stored per line group: ``D'_m^-1``, ``G_m = D'_m^-1 L_m`` and ``E_m``, so that the forward
    sweep is ``y_m = D'_m^-1 b_m - G_m y_(m-1)``, its first term one batched product over all
    positions of the line.
    """

    def __init__(self, lines, blocks, nb, ncells):
        self.lines, self.nb, self.ncells = lines, nb, ncells
        self.factors = []
        for D, L, U in blocks:
            n = D.shape[1]
            Dinv = np.empty_like(D)
            E = np.empty_like(U)
            for m in range(n):
                Dm = D[:, m] if m == 0 else D[:, m] - L[:, m] @ E[:, m - 1]   # D'_m = D_m - L_m E_(m-1)
                Dinv[:, m] = np.linalg.inv(Dm)
                E[:, m] = Dinv[:, m] @ U[:, m]                                # E_m = D'_m^-1 U_m
            self.factors.append((Dinv, Dinv @ L, E))

    def solve(self, v):
        """Solve every line's block-tridiagonal system for the right-hand side v, shape (N,)."""
        nb = self.nb
        V = v.reshape(self.ncells, nb)
        out = np.empty_like(V)
        for cells, (Dinv, G, E) in zip(self.lines, self.factors):
            n = cells.shape[1]
            Y = (Dinv @ V[cells][..., None])[..., 0]                          # D'_m^-1 b_m, (nlines, n, nb)
            for m in range(1, n):                 # y_m = D'_m^-1 b_m - G_m y_(m-1)
                Y[:, m] -= (G[:, m] @ Y[:, m - 1, :, None])[..., 0]
            for m in range(n - 2, -1, -1):        # x_m = y_m - E_m x_(m+1)
                Y[:, m] -= (E[:, m] @ Y[:, m + 1, :, None])[..., 0]
            out[cells] = Y
        return out.reshape(-1)


class LineSweeps:
    """Factors of one matrix for :class:`LineSweepPreconditioner`: ``apply(A)`` gives the
    preconditioner ``v -> M^-1 v`` of the multiplicative sweeps (module docstring) for the
    current matrix A (the factors may be of an earlier matrix).
    """

    def __init__(self, factors):
        self.factors = factors

    def apply(self, A):
        """The preconditioner ``v -> M^-1 v``: the first axis' line solve, then each further
        axis' on the residual left by the earlier ones.
        """
        first, rest = self.factors[0], self.factors[1:]

        def sweeps(v):
            z = first.solve(v)
            for f in rest:
                z += f.solve(v - A @ z)
            return z
        return sweeps


class LineSweepPreconditioner:
    """Block-tridiagonal line solves along the given block axes, combined multiplicatively.

    Parameters
    ----------
    system : FlowSystem
    gpad : list of ndarray
        Padded global cell numbers per block.
    block : int
        Unknowns per cell (``nb``).
    axes : sequence of int
        Block axes of the sweeps, in order (axes with one cell in every block are skipped).
    """

    def __init__(self, system, gpad, block, axes=(1, 0, 2)):
        self.sys, self.gpad, self.block = system, gpad, block
        self.axes = tuple(a for a in axes if any(s[a] > 1 for s in system.cell_shapes))
        if not self.axes:
            raise ValueError(f"line axes {tuple(axes)!r}: no block has more than one cell along them")
        self.lines = [block_lines(system, gpad, a) for a in self.axes]
        self._pos = None

    def scalar(self):
        """The same preconditioner for one unknown per cell (the turbulence equations)."""
        return LineSweepPreconditioner(self.sys, self.gpad, 1, self.axes)

    def factorise(self, A, same_pattern=False):
        """:class:`LineSweeps` of the CSC matrix A (``same_pattern``: the pattern of the previous call)."""
        if not (same_pattern and self._pos is not None and self._pos[0].nnz == A.nnz):
            self._pos = [LinePositions(A, lines, self.block) for lines in self.lines]
        return LineSweeps([LineFactors(lines, pos.blocks(A), self.block, self.sys.ncells)
                           for lines, pos in zip(self.lines, self._pos)])
