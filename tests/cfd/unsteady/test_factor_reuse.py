"""Linear-solver factors reused across inner iterations and physical steps
(``inner_refactor_every > 0``, :mod:`cfd.solver.dual_time`).

Reference: the same run with fresh factors at every step (``inner_refactor_every = 0``).
Tolerances: (a) steps converged by Newton-Krylov to an inner residual drop of 1e-8 give
the same force history as fresh factors within 1e-8 in CL, CD and Cm (the inner
tolerance's effect on the forces; measured 4e-10), with fewer factorisations; (b) a run
interrupted by Ctrl-C and resumed from its checkpoint repeats the uninterrupted run to
round-off, 1e-13 absolute, because both renew the factors after each checkpoint step.
Inviscid NACA 0012, 57x17, pitching 1 deg at k 0.5, 24 steps per period.
"""
import numpy as np

from ._airfoil import pitching, resumed_after_ctrl_c

KW = dict(k=0.5, steps_per_period=24, inner_iterations=40, inner_residual_drop=1e-8, inner_force_tolerance=0.0,
          matrix_free=True)
STEPS = 6


def _forces(records):
    return np.array([[r["CL"], r["CD"], r["Cm"]] for r in records])


def test_reused_factors_give_the_converged_step_answer():
    fresh, _ = pitching(**KW)
    a = fresh.run(steps=STEPS)
    reuse, _ = pitching(**KW, inner_refactor_every=40)
    b = reuse.run(steps=STEPS, checkpoint_every=STEPS)
    assert all(r["inner_converged"] for r in a + b)
    assert np.abs(_forces(a) - _forces(b)).max() <= 1e-8
    fa, fb = sum(r["factorisations"] for r in a), sum(r["factorisations"] for r in b)
    assert fa >= STEPS and fb < fa


def test_resume_with_reused_factors_is_exact(tmp_path):
    kw = {**KW, "inner_iterations": 4, "inner_refactor_every": 40}
    d, _ = pitching(**kw)
    full = _forces(d.run(steps=STEPS, checkpoint_every=2))
    d3 = resumed_after_ctrl_c(kw, tmp_path / "run.npz", STEPS, checkpoint_every=2)
    assert d3.step == 2
    d3.run(steps=STEPS - d3.step, checkpoint_every=2)
    assert np.abs(_forces(d3.records) - full).max() <= 1e-13
    # the factors were reused across steps: fewer factorisations than steps after the first
    assert sum(r["factorisations"] for r in d3.records[2:]) < STEPS - 2
