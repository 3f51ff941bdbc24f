"""The line stage of the plane-line preconditioner by the block Thomas algorithm.

The second stage of :class:`cfd.solver.planes.PlanePreconditioner` (``"planes_lines"``)
solves the grid lines along the dropped axis exactly: the connected components of the
faces along that axis, continued across block interfaces (:func:`cfd.solver.planes.line_ids`).
Each is a block-tridiagonal system.  A general sparse LU (SuperLU) of all of them costs a
fill-reducing ordering, its symbolic analysis and a supernodal factorisation per renewal
(0.66 s CPU for the 55 296 cells of the coarse SACCON half span, against 3.1-3.6 s for the
planes); the block Thomas algorithm of :mod:`cfd.solver.block_lines`, vectorised over all
lines of one length, needs the cells of every line in line order only, found once here.

:func:`ordered_lines` walks the lines: every cell has at most two line neighbours, a line
starts at one of its two end cells (the one of smaller number) and the walk advances all
lines together, one cell per pass (the loop runs along the line, not over cells).  A closed
line (a cycle, e.g. an O-grid periodic in that direction) or a junction of more than two
faces has no such order; then :func:`ordered_lines` returns None and the SuperLU stage is
kept.  Both stages solve the same systems without pivoting (SuperLU is called with diagonal
pivoting there), so they agree to round-off.

References
----------
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 9.2 (block-tridiagonal line
solves).  Y. Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, 2003, Sec. 10.2.
"""
from __future__ import annotations

import numpy as np

from .block_lines import LineFactors, LinePositions
from .faces import face_pairs

__all__ = ["ordered_lines", "walk_lines", "ThomasLines"]


def _axis_neighbours(system, gpad, axis):
    """(N, 2) line neighbours of every cell along ``axis`` (-1: none), or None where a cell has more than two."""
    N = system.ncells
    r, c = face_pairs(system, gpad, (axis,))
    pairs = np.unique(np.sort(np.stack([r, c], axis=1), axis=1), axis=0)      # each face once
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    ends = np.concatenate([pairs[:, 0], pairs[:, 1]])
    other_end = np.concatenate([pairs[:, 1], pairs[:, 0]])
    deg = np.bincount(ends, minlength=N)
    if deg.max(initial=0) > 2:
        return None
    nb = np.full((N, 2), -1, dtype=np.int64)
    order = np.argsort(ends, kind="stable")
    e, o = ends[order], other_end[order]
    first = np.ones(e.size, bool)
    first[1:] = e[1:] != e[:-1]
    nb[e[first], 0] = o[first]
    nb[e[~first], 1] = o[~first]
    return nb


def ordered_lines(system, gpad, axis=2):
    """Cells of the grid lines along ``axis`` in line order, grouped by length.

    Parameters
    ----------
    system : FlowSystem
    gpad : list of ndarray
        Padded global cell numbers per block, interface ghosts holding the donor cells
        (:class:`cfd.solver.implicit.ImplicitOperator`).
    axis : int
        Block axis of the lines (0 i, 1 j, 2 k).

    Returns
    -------
    list of ndarray or None
        One (nlines, n) int array per line length n (the lines of
        :func:`cfd.solver.planes.line_ids`), or None where a line is closed or branches.
    """
    if axis not in (0, 1, 2):
        raise ValueError(f"line axis = {axis!r}: must be 0 (i), 1 (j) or 2 (k)")
    nb = _axis_neighbours(system, gpad, axis)
    return None if nb is None else walk_lines(nb)


def walk_lines(nb):
    """Lines in line order from the line neighbours ``nb`` (N, 2) of every cell (-1: none).

    Returns
    -------
    list of ndarray or None
        One (nlines, n) int array per line length n, each line starting at its end cell of
        smaller number; None where some cells lie on closed lines.
    """
    N = nb.shape[0]
    deg = (nb >= 0).sum(axis=1)
    ends = np.flatnonzero(deg <= 1)
    # the far end of each line: walk from every end cell at once
    prev = np.full(ends.size, -1, dtype=np.int64)
    cur = ends.copy()
    length = np.ones(ends.size, dtype=np.int64)
    paths = [cur]
    active = nb[cur, 0] >= 0
    while active.any():
        nxt = np.where(nb[cur, 0] != prev, nb[cur, 0], nb[cur, 1])
        prev, cur = np.where(active, cur, prev), np.where(active, nxt, cur)
        length += active
        paths.append(np.where(active, cur, -1))
        active = active & (np.where(nb[cur, 0] != prev, nb[cur, 0], nb[cur, 1]) >= 0)
    path = np.stack(paths, axis=1)                    # (ends, longest): each line twice, once from each end
    far = path[np.arange(ends.size), length - 1]
    keep = ends <= far                                # start at the end cell of smaller number
    path, length = path[keep], length[keep]
    if int(length.sum()) != N:                        # cells on closed lines
        return None
    return [path[length == n, :n] for n in np.unique(length)]


class ThomasLines:
    """Factorisations of the line systems of CSC matrices of one sparsity pattern by the block
    Thomas algorithm (:class:`cfd.solver.block_lines.LineFactors`).

    Parameters
    ----------
    lines : list of ndarray
        :func:`ordered_lines` (cell numbers).
    block : int
        Unknowns per cell.
    ncells : int
    """

    def __init__(self, lines, block, ncells):
        self.lines, self.block, self.ncells = lines, block, ncells
        self._pos = None

    def factorise(self, A, same_pattern=False, threads=1):
        """:class:`LineFactors` of the line blocks of A (``solve(v)``, v of shape (N,));
        ``threads`` is accepted for the interface of :class:`cfd.solver.planes.PlaneRestriction`.
        """
        if not (same_pattern and self._pos is not None and self._pos.nnz == A.nnz):
            self._pos = LinePositions(A, self.lines, self.block)
        return LineFactors(self.lines, self._pos.blocks(A), self.block, self.ncells)
