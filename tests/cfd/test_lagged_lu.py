"""Unit tests of the lagged sparse LU (:mod:`cfd.numerics.lagged`) and the benchmark summary line."""
import json

import numpy as np
import scipy.sparse as sp

from cfd.bench.summary import summary, summary_line
from cfd.numerics.lagged import LaggedLU


def _matrix(n, shift, seed=0):
    """A diagonally dominant 1D upwind-diffusion matrix plus ``shift`` on the diagonal."""
    rng = np.random.default_rng(seed)
    off = -rng.uniform(0.5, 1.0, n - 1)
    d = 2.5 + shift + rng.uniform(0.0, 0.1, n)
    return sp.diags([off, d, 0.5 * off], [-1, 0, 1], format="csc")


def test_reused_factors_solve_a_nearby_matrix_to_the_tolerance():
    """Factors of A0 solve A1 = A0 + 1e-3 I by refinement to reuse_tol (no new factorisation);
    a matrix far from A0 is factorised afresh and solved to round-off.
    """
    n = 200
    b = np.random.default_rng(1).standard_normal(n)
    lu = LaggedLU(refactor_every=5, reuse_tol=1e-6, max_refine=3)
    x0 = lu.solve(_matrix(n, 0.0), b)
    assert lu.stats["factorisations"] == 1
    assert np.linalg.norm(_matrix(n, 0.0) @ x0 - b) <= 1e-12 * np.linalg.norm(b)
    A1 = _matrix(n, 1e-3)
    x1 = lu.solve(A1, b)
    assert lu.stats["factorisations"] == 1 and lu.stats["refinements"] >= 1
    assert np.linalg.norm(A1 @ x1 - b) <= 1e-6 * np.linalg.norm(b)
    A2 = _matrix(n, 50.0)                  # refinement cannot reach 1e-6 in 3 steps: fresh factors
    x2 = lu.solve(A2, b)
    assert lu.stats["factorisations"] == 2
    assert np.linalg.norm(A2 @ x2 - b) <= 1e-12 * np.linalg.norm(b)


def test_factors_are_renewed_at_their_age_limit_and_on_request():
    """``refactor_every`` solves per factorisation at most; ``renew`` forces a new one."""
    n = 50
    A, b = _matrix(n, 0.0), np.ones(n)
    lu = LaggedLU(refactor_every=2, reuse_tol=0.05)
    for _ in range(4):
        lu.solve(A, b)
    assert lu.stats["factorisations"] == 2
    lu.renew()
    lu.solve(A, b)
    assert lu.stats["factorisations"] == 3


def test_summary_line_has_the_benchmark_keys():
    """The JSON line every convergence benchmark prints last carries the agreed keys."""
    s = summary("case", 10, 4, 2.0, 1.5, {"CL": 0.1, "CD": 0.01, "Cm": -0.02}, True, 1e-5)
    d = json.loads(summary_line(s))
    for k in ("case", "cells", "iterations", "wall_time_s", "CL", "CD", "Cm", "peak_memory_mb", "converged"):
        assert k in d
    assert d["cpu_s_per_iteration"] == 1.5 / 4 and d["peak_memory_mb"] > 0
