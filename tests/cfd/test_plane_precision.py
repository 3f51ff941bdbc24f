"""Single-precision plane factors (cfd.solver.planes.SingleLU, ``plane_precision = "single"``):
the preconditioner is perturbed by the float32 rounding only, GMRES in double precision reaches
the same solutions.
"""
from __future__ import annotations

import numpy as np
import pytest

from tests.cfd.test_boundary_features import _bump3d
from tests.cfd.test_planes import _thin_k_system


def _matrix(precision="double"):
    from cfd.solver.implicit import ImplicitOperator
    s = _thin_k_system()
    W = s.new_state()
    s.fill_ghosts(W)
    lam = s.to_vector([x[None] for x in s.spectral_radius(W)])[:, 0]
    op = ImplicitOperator(s, "gmres", preconditioner="planes_lines", plane_precision=precision)
    return op, op.assemble(W, lam / 10.0)


def test_single_lu_solves_in_float32_to_its_rounding():
    """``SingleLU.solve`` returns float64 within 1e-4 (relative, max norm) of the double LU's
    solve of the same plane matrix (float32 has 6e-8 relative precision; the factorisation
    amplifies it by the condition number of the planes).
    """
    from cfd.numerics.lagged import factorise_symmetric
    from cfd.solver.planes import PlaneRestriction, SingleLU
    op, A = _matrix()
    B = PlaneRestriction(op.plane, 5).restrict(A)
    v = np.random.default_rng(0).standard_normal(B.shape[0])
    x1 = SingleLU(B).solve(v)
    x2 = factorise_symmetric(B).solve(v)
    assert x1.dtype == np.float64
    err = np.abs(x1 - x2).max() / np.abs(x2).max()
    assert 0 < err < 1e-4, err


def test_gmres_with_single_plane_factors_reaches_the_double_solution():
    """GMRES to 1e-8 with single-precision plane factors: converged, at most 2 iterations more
    than with double-precision ones, the same solution to 1e-6 relative.
    """
    from cfd.solver.implicit import fgmres
    b = np.random.default_rng(5).standard_normal(_matrix()[1].shape[0])
    out = {}
    for precision in ("double", "single"):
        op, A = _matrix(precision)
        x, k, ok = fgmres(lambda v: A @ v, b, op.planes.factorise(A).apply(A), 1e-8, 100)
        assert ok and np.linalg.norm(A @ x - b) <= 1.01e-8 * np.linalg.norm(b)
        out[precision] = (x, k)
    (x2, k2), (x1, k1) = out["double"], out["single"]
    assert k1 <= k2 + 2, (k1, k2)
    assert np.abs(x1 - x2).max() < 1e-6 * np.abs(x2).max()


def test_grouped_single_factors_and_the_scalar_form():
    """Thread groups factorise in single precision too, and the turbulence (scalar) form keeps it."""
    from cfd.solver.planes import GroupedLU, PlanePreconditioner, SingleLU
    op, A = _matrix("single")
    assert op.planes.scalar().precision == "single"
    pre = PlanePreconditioner(op.plane, 5, op.planes.line_ids, 2, precision="single")
    f = pre.factorise(A)
    assert isinstance(f.plane_lu, GroupedLU) and all(isinstance(lu, SingleLU) for lu in f.plane_lu.lus)
    v = np.random.default_rng(3).standard_normal(A.shape[0])
    one = op.planes.factorise(A).apply(A)(v)
    np.testing.assert_allclose(f.apply(A)(v), one, rtol=0, atol=1e-4 * np.abs(one).max())
    with pytest.raises(ValueError, match="plane precision 'half'"):
        PlanePreconditioner(op.plane, 5, precision="half")


def test_single_plane_factors_converge_to_the_lu_state():
    """The 3D bump with ``plane_precision = "single"`` converges to the direct LU's state to 1e-7
    (the fixed point is the residual's; only the preconditioner is rounded).
    """
    U_lu, _ = _bump3d()
    U, res = _bump3d(linear_solver="gmres", preconditioner="planes_lines", plane_precision="single",
                     gmres_tol=1e-10, gmres_iterations=60)
    assert np.abs(U - U_lu).max() < 1e-7 * np.abs(U_lu).max()
