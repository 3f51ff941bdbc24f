"""The inner stop rule: the force-change test counts only after a residual drop.

Reference: the same physical step converged to a residual drop of 1e-6 (no force test).
Case: the inviscid NACA 0012 (57x17) pitching 1 deg about c/4 at k 0.1, started at the top of
the stroke (phase 90 deg, pitch rate 0), where the forces change slowly during the inner
iteration; with a force tolerance of 1e-2 the force test alone ends the first step after one
inner iteration at a residual drop of 0.67 (measured), the stop that ended the SACCON steps
at the tops of the stroke with no residual reduction.  With ``inner_force_after_drop = 0.5``
(the default) the step continues until its drop is at most 0.5 and then stops on the forces.
"""
from __future__ import annotations

from ._airfoil import pitching

CASE = dict(inner_iterations=12, inner_residual_drop=1e-6, matrix_free=False, phase_deg=90.0)


def _first_step(**kw):
    d, _ = pitching(**CASE, **kw)
    return d.advance()


def test_force_test_counts_only_after_the_residual_drop():
    ref = _first_step(inner_force_tolerance=0.0)                       # the converged step
    old = _first_step(inner_force_tolerance=1e-2, inner_force_after_drop=1e4)   # the force test alone
    new = _first_step(inner_force_tolerance=1e-2)                     # default: after a drop of 0.5
    assert ref["inner_drop"] <= 1e-6 or ref["inner_iterations"] == 12
    assert old["inner_iterations"] == 1 and old["inner_drop"] > 0.5, old          # the early stop
    assert old["inner_converged"]
    assert 1 < new["inner_iterations"] < 12 and new["inner_drop"] <= 0.5, new      # not early, not the cap
    assert new["inner_converged"] and new["force_change"] <= 1e-2
    assert abs(new["CL"] - ref["CL"]) < 0.5 * abs(old["CL"] - ref["CL"])
