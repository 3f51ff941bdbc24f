"""The dual-time inner iteration on the SACCON grids converges (tiny level by default, coarse slow).

Reference: the inner iteration's own residual, ``max_k rms(R*_k / V)`` over the equations
relative to its first inner iteration (:mod:`cfd.solver.dual_time`).  Case: SLE, BSL,
M 0.1743, pitch 5 deg about the MRP, k 0.044, 64 steps per period, the inner settings of
:class:`saccon_fdm.oscillation.run.OscillationSettings` (limiter frozen per step at its first
inner iterate, per-cell CFL reduction, pseudo CFL 1000).

Tiny level (1.7k cells), from the steady start in ``tests/data/unsteady`` (alpha 0, 200
steady iterations: the steady iteration itself stalls there at a drop of 1e-2 in a limit cycle
of the limiter and the turbulence equations): with the limiter frozen per step each of two
steps ends 20 inner iterations below 0.1 of its start and never rises above 1.5 times it
(measured 0.068 and 0.013); the control with the limiter following the iterate stays at 0.97
(tolerance: above 0.5): the stall of the limiter-following iteration, which on the coarse grid
(from a 30-iteration steady start) grew 9.9-fold.
"""
from pathlib import Path

import numpy as np
import pytest

from cfd.io import restart as rst
from cfd.motion.grid import MovingGrid
from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
from saccon_fdm.oscillation.run import OscillationSettings, build, inner_control

START = Path(__file__).resolve().parents[1] / "data" / "unsteady" / "saccon_tiny_sle_a0_steady.npz"


def _steps(level, alpha, steps, start=None, case=None, **inner):
    case = case or {"k": 0.044, "mach": 0.1743}
    s = OscillationSettings(mode="pitch", alpha0_deg=alpha, amplitude_deg=5.0, level=level, inner_iterations=20,
                            inner_force_tolerance=0.0, **case, **inner)
    steady, motion = build(s)
    if start is not None:
        W = steady.sys.new_state()
        rst.load_into(steady.sys, W, rst.read_restart(start))
    else:
        steady.run()
        W = steady.W
    ref = steady.ref.__class__(steady.ref.area, steady.ref.length, steady.ref.span, tuple(motion.pivot))
    d = DualTimeSolver(steady.sys, UnsteadyControl.from_settings(s, motion.period / 64, steps), ref, steady.alpha,
                       steady.beta, MovingGrid(steady.grid.grid, motion), inner_control(),
                       forces_hooks=steady.forces_hooks)
    steady.sys.frozen_limiter = None
    d.initialise(W)
    out = []
    for _ in range(steps):
        d.advance()
        act = d.inner._active()
        out.append([float(np.max(n[act] / d.inner.norm0[act])) for n in d.last_inner.residuals])
    return out, d


def test_tiny_inner_iteration_converges_with_the_limiter_frozen_per_step():
    drops, d = _steps("tiny", 0.0, 2, START)
    for dr in drops:
        assert dr[-1] < 0.1 and max(dr) <= 1.5, dr
    rec = d.records[-1]                      # the half-span forces hook of the steady solver ran
    assert rec["CY"] == 0.0 and rec["Cl"] == 0.0 and rec["Cl_half"] != 0.0
    control, _ = _steps("tiny", 0.0, 1, START, inner_freeze_limiter=-1)
    assert control[0][-1] > 0.5, control


@pytest.mark.slow
def test_coarse_inner_iteration_does_not_grow():
    """Coarse level (55k cells), the Table 5.4 point of ``saccon-fdm bench unsteady`` (alpha0 10 deg,
    1 Hz at M 0.3, Re 1.93e6, 64 steps per period) from the converged steady start: in each of
    two steps the inner residual never rises above 1.5 times its start and ends below 0.3 of it
    after 20 inner iterations (the bench measured 0.149 and 0.210, with other jobs running).
    """
    drops, _ = _steps("coarse", 10.0, 2, case={"frequency_hz": 1.0, "mach": 0.3, "reynolds": 1.93e6})
    for dr in drops:
        assert dr[-1] < 0.3 and max(dr) <= 1.5, dr
