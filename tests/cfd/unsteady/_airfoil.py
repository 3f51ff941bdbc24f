"""Inviscid NACA 0012 cases for the time-accurate tests (the TMR 113x33 C-grid, coarsened)."""
from __future__ import annotations

import numpy as np
import pytest

from cfd.forces import Reference
from cfd.grid.plot3d import read_plot3d
from cfd.io.checkpoint import resume
from cfd.motion import make_motion
from cfd.motion.grid import MovingGrid
from cfd.physics.gas import PerfectGas, freestream_primitive
from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
from cfd.solver.steady import SteadyControl, SteadySolver
from cfd.solver.system import FlowSystem, Numerics

from .._cases import AIRFOIL_BCS, GRIDS, coarsen

REF = Reference(area=1.0, length=1.0, point=(0.25, 0.0, 0.0))


def airfoil_system(mach=0.15, alpha_deg=0.0, coarsen_by=2, freestream=None):
    g = read_plot3d(GRIDS / "n0012_113-33.p2dfmt")
    if coarsen_by > 1:
        g = coarsen(g, coarsen_by)
    gas = PerfectGas(mach=mach)
    a = np.radians(alpha_deg)
    w = freestream_primitive(gas, a, 0.0) if freestream is None else freestream
    return g, FlowSystem(g, AIRFOIL_BCS, gas, w, Numerics(limiter="none")), a


def steady_state(system, alpha, iterations=60):
    """Converged steady state (padded primitives) on the system's current grid."""
    ctl = SteadyControl(max_iterations=iterations, residual_drop=1e-10, cfl_max=1e5, matrix_free=True,
                        force_tolerance=1e-7, force_window=5, stop_on="either")
    s = SteadySolver(system, ctl, REF, alpha, 0.0)
    res = s.run()
    return s.W, res


def pitching(mach=0.15, k=0.1, amplitude_deg=1.0, steps_per_period=32, inner_iterations=12,
             inner_residual_drop=1e-6, inner_force_tolerance=1e-7, coarsen_by=2, matrix_free=True, phase_deg=0.0,
             **inner):
    """A dual-time solver of the airfoil pitching about the quarter chord, started from the
    steady solution at alpha 0, and the motion (constant pseudo CFL 1e4, no per-cell CFL
    reduction: the settings of the verification figures; ``inner`` overrides inner fields).
    """
    g, s, a = airfoil_system(mach, 0.0, coarsen_by)
    m = make_motion("pitch", amplitude_deg=amplitude_deg, k=k, c_ref=1.0, pivot=(0.25, 0.0, 0.0), phase_deg=phase_deg)
    dt = m.period / steps_per_period
    ctl = UnsteadyControl(dt=dt, steps=10 * steps_per_period, inner_iterations=inner_iterations,
                          inner_residual_drop=inner_residual_drop, inner_force_tolerance=inner_force_tolerance,
                          **{"inner_cfl": 1e4, "inner_local_cfl": False, **inner})
    d = DualTimeSolver(s, ctl, REF, a, 0.0, MovingGrid(g, m), SteadyControl(max_update=0.5, matrix_free=matrix_free))
    d.place_grid(0.0)                      # the pose of t = 0 (rotated by the phase)
    d.initialise(steady_start(s, a, phase_deg))
    return d, m


_STEADY = {}


def steady_start(system, alpha, tag=0.0):
    """The steady state of the airfoil at alpha on the system's current grid (computed once per
    process, grid, Mach number and ``tag``: the pose of the grid).
    """
    key = (system.ncells, float(alpha), float(system.gas.mach), float(tag))
    if key not in _STEADY:
        _STEADY[key] = [w.copy() for w in steady_state(system, alpha)[0]]
    W = system.new_state()
    for w, v in zip(W, _STEADY[key]):
        w[...] = v
    system.fill_ghosts(W)
    return W


def resumed_after_ctrl_c(kw, checkpoint, steps, checkpoint_every, at_step=3):
    """Run ``pitching(**kw)`` for ``steps`` steps, interrupted by Ctrl-C (KeyboardInterrupt)
    after step ``at_step``, and return a fresh solver resumed from its ``checkpoint``.
    """
    d, _ = pitching(**kw)

    def ctrl_c(solver, rec):
        if solver.step == at_step:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        d.run(steps=steps, callback=ctrl_c, checkpoint=checkpoint, checkpoint_every=checkpoint_every)
    resumed, _ = pitching(**kw)
    resume(resumed, checkpoint)
    return resumed
