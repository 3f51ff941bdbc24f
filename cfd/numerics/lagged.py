"""A sparse LU factorisation reused over pseudo-time iterations (lagged factors).

The implicit matrix of a steady iteration changes little from one iteration to the next
once the CFL number has grown, so the factors of an earlier matrix precondition the
current one well.  :class:`LaggedLU` keeps the factors and solves the current system by
iterative refinement (preconditioned Richardson) with them,

    x_0 = M^-1 b,   x_(k+1) = x_k + M^-1 (b - A x_k),

until the relative linear residual is below ``reuse_tol``; when it is not reached in
``max_refine`` steps, or the factors are ``refactor_every`` iterations old, the current
matrix is factorised afresh (one direct solve).  An inexact solve to a few per cent is
what defect correction needs: its rate is set by the mismatch of the first-order matrix
and the second-order residual.

Used by the scalar turbulence systems (:class:`cfd.turbulence.implicit.TurbulenceImplicit`);
the mean flow's ``linear_solver = "lu"`` (:class:`cfd.solver.implicit.ImplicitOperator`)
follows the same rule.  Measured on the NACA 0012 225x65, BSL, alpha 10 deg (other jobs
running): 107 iterations and 57.2 s of CPU time with lagged turbulence factors (and one BLAS
thread), against 106 iterations and 70.7 s with a fresh LU per iteration; CL, CD and Cm
differ by 1.8e-7, 1.9e-8 and 2.4e-8.

References
----------
Y. Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, 2003, Sec. 4.1
(preconditioned Richardson iteration) and Sec. 10.1.
P. Wesseling, Principles of Computational Fluid Dynamics, Springer, 2001, Sec. 10.3
(defect correction).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla


def factorise_symmetric(A):
    """Sparse LU of a structurally symmetric CSC matrix: minimum degree on A^T + A with
    diagonal pivoting (fill about 6x nnz(A) in 2D); partial pivoting (COLAMD) when a
    diagonal pivot is zero.
    """
    try:
        return spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    except RuntimeError:
        return spla.splu(A, permc_spec="COLAMD")


class LaggedLU:
    """Factors of an earlier matrix reused for the current one.

    Parameters
    ----------
    refactor_every : int
        Largest number of solves one factorisation serves.
    reuse_tol : float
        Relative linear residual below which a solve with reused factors is accepted.
    max_refine : int
        Refinement steps with reused factors before the matrix is factorised afresh.
    factorise : callable
        ``factorise(A)`` returns an object with ``solve(b)`` (default :func:`factorise_symmetric`).
    """

    def __init__(self, refactor_every=10, reuse_tol=0.05, max_refine=3, factorise=factorise_symmetric):
        self.refactor_every = refactor_every
        self.reuse_tol = reuse_tol
        self.max_refine = max_refine
        self.factorise = factorise
        self.lu = None
        self.age = 0
        self.stats = {"factorisations": 0, "refinements": 0}

    def renew(self):
        """Forget the factors: the next solve factorises."""
        self.lu, self.age = None, 0

    def solve(self, A, b):
        """Solve ``A x = b`` (b of shape (n,)) with the stored factors or fresh ones; returns x."""
        if self.lu is not None and self.age < self.refactor_every:
            bn = np.linalg.norm(b)
            if bn == 0.0:
                return np.zeros_like(b)
            x = self.lu.solve(b)
            for k in range(self.max_refine + 1):
                r = b - A @ x
                if np.linalg.norm(r) <= self.reuse_tol * bn:
                    self.age += 1
                    return x
                if k < self.max_refine:
                    x += self.lu.solve(r)
                    self.stats["refinements"] += 1
        self.lu = None                          # free the old factors first: one set in memory at a time
        self.lu = self.factorise(A)
        self.stats["factorisations"] += 1
        self.age = 1
        return self.lu.solve(b)
