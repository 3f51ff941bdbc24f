"""Galilean invariance: the NACA 0012 (inviscid, M 0.15, 2 deg) computed as a grid translating
through still air gives the steady solver's CL and CD.

Reference: the steady solution on the same grid (body frame).  The translating run starts
from that solution shifted to the still-air frame (u_abs = u_rel - V_inf), so there is no
start-up transient to wait for; tolerance (issue): CL and CD of every step within 1e-4 of
the steady values, 8 BDF2 steps of dt = 0.25 chord / V_inf (two chords of travel).
"""
import numpy as np
import pytest

from cfd.forces import coefficients
from cfd.motion import make_motion
from cfd.motion.grid import MovingGrid
from cfd.physics.gas import PerfectGas
from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
from cfd.solver.steady import SteadyControl

from ._airfoil import REF, airfoil_system, steady_start


@pytest.mark.slow
def test_translating_grid_gives_the_steady_forces():
    mach, alpha_deg = 0.15, 2.0
    g, s, a = airfoil_system(mach, alpha_deg)
    Ws = steady_start(s, a)
    f0 = coefficients(s, s.residual(Ws, record=True)[1], REF, a, 0.0)
    vinf = np.array([np.cos(a), 0.0, np.sin(a)])
    gas = PerfectGas(mach=mach)
    still = np.array([1.0, 0.0, 0.0, 0.0, gas.p_inf])
    g2, s2, _ = airfoil_system(mach, alpha_deg, freestream=still)
    m = make_motion("translation", velocity=tuple(-vinf))
    d = DualTimeSolver(s2, UnsteadyControl(dt=0.25, steps=8, inner_iterations=15, inner_residual_drop=1e-8,
                                           inner_force_tolerance=1e-9, inner_cfl=1e4,
                                           inner_local_cfl=False),
                       REF, a, 0.0, MovingGrid(g2, m), SteadyControl(matrix_free=True, max_update=0.5))
    W = [w.copy() for w in Ws]
    for w in W:
        w[1:4] -= vinf[:, None, None, None]
    d.initialise(W)
    d.run()
    h = d.history_arrays()
    print(f"steady CL {f0['CL']:.6f} CD {f0['CD']:.6f}; translating CL {h['CL']}, CD {h['CD']}")
    assert np.abs(h["CL"] - f0["CL"]).max() < 1e-4
    assert np.abs(h["CD"] - f0["CD"]).max() < 1e-4
