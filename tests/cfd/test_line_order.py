"""The block Thomas line stage of the plane-line preconditioner (cfd.solver.line_order): the lines
walked in order across a block interface, and the same solves as the SuperLU line stage.
"""
from __future__ import annotations

import numpy as np
import pytest

from tests.cfd.test_boundary_features import _bump3d
from tests.cfd.test_planes import _thin_k_system


def _two_blocks():
    """Two blocks of a box joined along i (a conforming interface), laminar flow."""
    from cfd.grid.block import Block, MultiBlockGrid, cartesian_block
    from cfd.physics.gas import PerfectGas, freestream_primitive
    from cfd.solver.system import BoundarySpec, FlowSystem, Numerics
    blocks = [cartesian_block(np.linspace(x0, x0 + 1, 6), np.geomspace(1e-3, 1, 5) - 1e-3,
                              np.linspace(0, 0.6, 4)).xyz for x0 in (0.0, 1.0)]
    bcs = []
    for blk, faces in ((0, ("imin", "jmin", "jmax", "kmin", "kmax")), (1, ("imax", "jmin", "jmax", "kmin", "kmax"))):
        for f in faces:
            bcs.append(BoundarySpec(blk, f, "adiabatic_wall" if f == "jmin" else "farfield"))
    gas = PerfectGas(mach=0.3, reynolds=1e5)
    return FlowSystem(MultiBlockGrid(tuple(Block(x) for x in blocks)), bcs, gas, freestream_primitive(gas, 0.1, 0.0),
                      Numerics(limiter="none", viscous=True))


def _operator(s, axis):
    from cfd.solver.implicit import ImplicitOperator
    return ImplicitOperator(s, "gmres", preconditioner="planes_lines", plane_axis=axis, line_solver="thomas")


def test_lines_are_walked_across_the_interface():
    """Along i the lines run through both blocks: 4 x 3 lines of 5 + 5 cells, each a line of
    :func:`cfd.solver.planes.line_ids`, consecutive cells face neighbours in the implicit matrix.
    """
    from cfd.solver.line_order import ordered_lines
    from cfd.solver.planes import line_ids
    s = _two_blocks()
    op = _operator(s, 0)
    lines = ordered_lines(s, op.gpad, 0)
    assert [x.shape for x in lines] == [(12, 10)]
    cells = lines[0]
    assert np.array_equal(np.sort(cells.ravel()), np.arange(s.ncells))
    ids = line_ids(s, op.gpad, 0)
    assert all(np.unique(ids[row]).size == 1 for row in cells)
    A = op.assemble(_state(s), np.ones(s.ncells)).tocsr()
    assert all(A[5 * a, 5 * b] != 0 for a, b in zip(cells[:, :-1].ravel(), cells[:, 1:].ravel()))
    with pytest.raises(ValueError, match="line axis"):
        ordered_lines(s, op.gpad, 3)


def test_closed_lines_have_no_order():
    from cfd.solver.line_order import walk_lines
    ring = np.array([[1, 2], [0, 2], [0, 1]])                 # three cells in a cycle
    assert walk_lines(ring) is None
    path = np.array([[1, -1], [0, 2], [1, -1], [-1, -1]])     # a line of 3 and a single cell
    assert [x.tolist() for x in walk_lines(path)] == [[[3]], [[0, 1, 2]]]


def _state(s):
    W = s.new_state()
    rng = np.random.default_rng(4)
    for b in range(len(W)):
        inner = s.interior(W, b)
        inner[:5] *= 1.0 + 0.05 * rng.standard_normal(inner[:5].shape)
    s.fill_ghosts(W)
    return W


@pytest.mark.parametrize("case", ["thin_k", "two_blocks"])
def test_thomas_line_stage_solves_as_superlu(case):
    """The plane-line preconditioner with the block Thomas line stage gives the SuperLU one's
    ``M^-1 v`` to 1e-12 relative, for the mean flow (5 unknowns per cell) and the scalar form.
    """
    from cfd.solver.line_order import ThomasLines
    from cfd.solver.planes import PlanePreconditioner
    s, axis = (_thin_k_system(), 2) if case == "thin_k" else (_two_blocks(), 0)
    op = _operator(s, axis)
    assert isinstance(op.planes._lines, ThomasLines)
    W = _state(s)
    lam = s.to_vector([x[None] for x in s.spectral_radius(W)])[:, 0]
    A = op.assemble(W, lam / 10.0)
    ref = PlanePreconditioner(op.plane, 5, op.planes.line_ids)
    rng = np.random.default_rng(1)
    for pre, pre_ref, M in ((op.planes, ref, A), (op.planes.scalar(), ref.scalar(), _scalar_part(A))):
        v = rng.standard_normal(M.shape[0])
        z, z_ref = pre.factorise(M, True).apply(M)(v), pre_ref.factorise(M, True).apply(M)(v)
        np.testing.assert_allclose(z, z_ref, rtol=0, atol=1e-12 * np.abs(z_ref).max())


def _scalar_part(A):
    """The (0, 0) component of every 5x5 block: a scalar matrix with the cell pattern."""
    import scipy.sparse as sp
    return sp.csc_matrix(A.tocsr()[::5, ::5])


def test_thomas_line_stage_converges_to_the_lu_state():
    """The 3D bump with ``line_solver = "thomas"`` converges to the direct LU's state to 1e-7."""
    U_lu, _ = _bump3d()
    U, res = _bump3d(linear_solver="gmres", preconditioner="planes_lines", line_solver="thomas", gmres_tol=1e-10,
                     gmres_iterations=60)
    assert np.abs(U - U_lu).max() < 1e-7 * np.abs(U_lu).max()
    with pytest.raises(ValueError, match="line_solver"):
        _operator_bad()


def _operator_bad():
    from cfd.solver.implicit import ImplicitOperator
    return ImplicitOperator(_thin_k_system(), "gmres", preconditioner="planes_lines", line_solver="banded")
