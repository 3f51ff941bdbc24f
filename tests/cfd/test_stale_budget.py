"""Solves with reused plane factors (cfd.solver.implicit.ImplicitOperator): the GMRES budget of
stale factors (``stale_iterations``, ``SolverSettings.stale_gmres_iterations``) and the solve
with renewed factors continued from the missed iterate (``continue_after_miss``).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tests.cfd.test_planes import _thin_k_system

TOL = 1e-6


def _ops_and_matrices(**kw):
    from cfd.solver.implicit import ImplicitOperator
    s = _thin_k_system()
    W = s.new_state()
    s.fill_ghosts(W)
    lam = s.to_vector([x[None] for x in s.spectral_radius(W)])[:, 0]
    op = ImplicitOperator(s, "gmres", preconditioner="planes_lines", gmres_tol=TOL, gmres_iterations=80,
                          refactor_every=10, **kw)
    rhs = np.random.default_rng(2).standard_normal((s.ncells, 5))
    return op, op.assemble(W, lam / 10.0), op.assemble(W, lam / 1e5), rhs


def _relative_residual(op, A, x, rhs):
    b = rhs[:, op.comp].reshape(-1)
    return np.linalg.norm(A @ x[:, op.comp].reshape(-1) - b) / np.linalg.norm(b)


@pytest.mark.parametrize("cont", [False, True])
def test_stale_budget_renews_factors_and_meets_the_tolerance(cont):
    """Factors of the CFL-10 matrix for the CFL-1e5 matrix (diagonal changed by 1e4): with a
    budget of 2 iterations for stale factors the solve misses, the factors are renewed at once
    (2 factorisations) and the solve with them reaches the tolerance 1e-6, relative to the
    right-hand side, whether it starts from zero or continues from the missed iterate; the
    Krylov count is the stale budget plus the second solve's.
    """
    op, A1, A3, rhs = _ops_and_matrices(stale_iterations=2, continue_after_miss=cont)
    op.solve(A1, rhs)
    k1 = op.stats["krylov_iterations"]
    x, info = op.solve(A3, rhs)
    assert op.stats["factorisations"] == 2 and "refactor" in info and "inexact" not in info
    assert ("continued" in info) == cont
    assert _relative_residual(op, A3, x, rhs) <= 1.01 * TOL
    k2 = int(info.split("(")[1].split(",")[0])
    assert op.stats["krylov_iterations"] - k1 == (k2 if cont else 2 + k2)
    assert (k2 > 2) if cont else (k2 >= 1)


def test_continued_solve_starts_from_the_missed_iterate():
    """The continued solve needs no more iterations with the fresh factors than a solve from
    zero with them (it starts from a partly converged iterate), and gives the same solution to
    the tolerance.
    """
    out = {}
    for cont in (False, True):
        op, A1, A3, rhs = _ops_and_matrices(stale_iterations=3, continue_after_miss=cont)
        op.solve(A1, rhs)
        before = op.stats["krylov_iterations"]
        x, info = op.solve(A3, rhs)
        out[cont] = (x, op.stats["krylov_iterations"] - before - 3)
    (x0, fresh0), (x1, fresh1) = out[False], out[True]
    assert fresh1 <= fresh0, (fresh0, fresh1)
    assert np.abs(x1 - x0).max() <= 1e-4 * np.abs(x0).max()


def test_default_budget_is_the_whole_gmres_budget():
    """Without ``stale_iterations`` stale factors get ``gmres_iterations`` (reused factors kept
    for the nearly unchanged matrix).
    """
    op, A1, A3, rhs = _ops_and_matrices()
    assert op.stale_iterations is None and not op.continue_after_miss
    op.solve(A1, rhs)
    x, info = op.solve(A1 * 1.0, rhs)
    assert op.stats["factorisations"] == 1 and "refactor" not in info


def test_settings_validate_and_reach_the_operator():
    import cfd.settings as st
    from cfd.solver.implicit import ImplicitOperator
    from cfd.solver.steady import SteadyControl, SteadySolver
    with pytest.raises(st.SettingsError, match="stale_gmres_iterations"):
        st.SolverSettings(stale_gmres_iterations=-1)
    with pytest.raises(ValueError, match="stale_iterations = 0"):
        ImplicitOperator(_thin_k_system(), "gmres", preconditioner="planes", stale_iterations=0)
    c = dataclasses.replace(SteadyControl(), linear_solver="gmres", preconditioner="planes_lines",
                            stale_gmres_iterations=6, continue_after_miss=True)
    sol = SteadySolver(_thin_k_system(), c)
    assert sol.op.stale_iterations == 6 and sol.op.continue_after_miss
    assert SteadySolver(_thin_k_system(), dataclasses.replace(c, stale_gmres_iterations=0)).op.stale_iterations is None
