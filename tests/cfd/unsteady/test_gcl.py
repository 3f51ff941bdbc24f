"""Discrete geometric conservation law (GCL) of the moving grid with BDF2 dual time stepping.

Reference: Thomas & Lombard, AIAA J. 17 (1979) 1030-1037; a uniform flow must stay an exact
solution of the discrete unsteady equations on a moving or deforming grid when the face grid
fluxes come from the swept volumes (cfd.motion.grid).  Tolerance: max over cells of the
unsteady residual |R*| below 1e-11 of the free-stream flux scale ``A_max (p_inf + rho V^2)``
after each of 20 BDF2 steps (first step BDF1), and the state uniform to 1e-11.  The grid fluxes
``u_f . S`` of the face-centre velocities (no swept volumes) are shown to violate it, so the
test can fail.
"""
import numpy as np
import pytest

from cfd.forces import Reference
from cfd.grid.block import Block, MultiBlockGrid, cartesian_block
from cfd.motion import make_motion
from cfd.motion.grid import MovingGrid, swept_volumes, volumes
from cfd.motion.rigid import Pose
from cfd.physics.gas import PerfectGas, freestream_primitive
from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
from cfd.solver.system import BoundarySpec, FlowSystem, Numerics

TOL = 1e-11


def two_block_grid(seed=0):
    rng = np.random.default_rng(seed)
    full = cartesian_block(np.linspace(0, 2, 11), np.linspace(0, 1, 7), np.linspace(0, 1, 6)).xyz
    full = full + 0.02 * rng.standard_normal(full.shape)
    return MultiBlockGrid((Block(full[:, :6].copy()), Block(full[:, 5:].copy())))


class RotationAndTranslation:
    """Pitch, roll and plunge together (a general rigid motion)."""

    def __init__(self):
        self.p = make_motion("pitch", amplitude_deg=5.0, k=0.5, pivot=(1.0, 0.5, 0.5))
        self.r = make_motion("roll", amplitude_deg=3.0, omega=0.7, pivot=(1.0, 0.5, 0.5))
        self.h = make_motion("plunge", amplitude=0.1, omega=1.3)

    def pose(self, t):
        a, b, c = self.p.pose(t), self.r.pose(t), self.h.pose(t)
        return Pose(a.R @ b.R, c.d, a.pivot, a.omega, c.d_dot, a.euler + b.euler)


def flap(grid):
    """A deformation: nodes with x > 1.2 rotate about the hinge line x = 1.2 by a smoothly
    blended angle 8 sin(0.9 t) deg (zero at the outer j and k faces: only the interior
    deforms, as the TFI control-surface deflection).
    """
    x0 = [np.asarray(b.xyz, float) for b in grid.blocks]

    def nodes(t):
        out = []
        for x in x0:
            a = np.radians(8.0) * np.sin(0.9 * t)
            s = np.sin(np.pi * x[1]) * np.sin(np.pi * x[2])          # blend: 0 on y, z = 0, 1
            th = a * s * np.clip((x[0] - 1.2) / 0.8, 0.0, 1.0)
            dx, dz = x[0] - 1.2, x[2] - 0.5
            y = x.copy()
            y[0] = 1.2 + dx * np.cos(th) - dz * np.sin(th) * 0.2
            y[2] = 0.5 + dz + dx * np.sin(th) * 0.2
            out.append(y)
        return out
    return nodes


def _setup(moving_kind):
    g = two_block_grid()
    gas = PerfectGas(mach=0.3)
    w = freestream_primitive(gas, 0.3, 0.1)
    bcs = [BoundarySpec(b, f, "farfield") for b in (0, 1) for f in ("imin", "imax", "jmin", "jmax", "kmin", "kmax")]
    s = FlowSystem(g, bcs, gas, w, Numerics())
    if moving_kind == "rigid":
        mg = MovingGrid(g, RotationAndTranslation())
    else:
        mg = MovingGrid(g, RotationAndTranslation(), deformation=flap(g))
    d = DualTimeSolver(s, UnsteadyControl(dt=0.1, steps=20, inner_iterations=2), Reference(), 0.3, 0.1, mg)
    d.place_grid(0.0)
    W = s.new_state()
    s.fill_ghosts(W)
    d.initialise(W)
    scale = max(float(m.area[k].max()) for m in s.metrics for k in range(3)) * (gas.p_inf + 1.0)
    return s, d, w, scale


def test_swept_volumes_close_the_cell_volume_change():
    """V(b) - V(a) equals the net outward swept volume of every cell to round-off (1e-15 of
    the volumes): the identity the GCL rests on.
    """
    rng = np.random.default_rng(1)
    x = cartesian_block(np.linspace(0, 2, 6), np.linspace(0, 1, 5), np.linspace(0, 1, 4)).xyz
    xa = x + 0.03 * rng.standard_normal(x.shape)
    xb = xa + 0.05 * rng.standard_normal(x.shape)
    s = swept_volumes(xa, xb)
    va, vb = volumes([xa, xb])
    net = s[0][1:] - s[0][:-1] + s[1][:, 1:] - s[1][:, :-1] + s[2][:, :, 1:] - s[2][:, :, :-1]
    assert np.abs(vb - va - net).max() < 1e-15 * np.abs(va).max() * 100


@pytest.mark.parametrize("kind", ["rigid", "deforming"])
def test_uniform_flow_stays_uniform_bdf2(kind):
    s, d, w, scale = _setup(kind)
    for n in range(20):
        d.advance()
        Rv, _ = d.inner._evaluate()
        err = np.abs(Rv).max() / scale
        dev = max(np.abs(np.asarray(s.interior(d.W, b)) - w[:, None, None, None]).max() for b in range(2))
        assert err < TOL, (n, err)
        assert dev < TOL, (n, dev)
    assert d.step == 20


def test_face_velocity_fluxes_violate_the_gcl():
    """Control: grid fluxes u_f . S from the face-centre velocities instead of swept volumes
    leave a residual far above the tolerance on the deforming grid (the test above can fail).
    """
    s, d, w, scale = _setup("deforming")
    d.advance()
    mg = d.moving
    nodes, vg, uf = mg.fluxes((0.0, 0.1, 0.2), 0.1, 2)
    bad = [[np.sum(u * m.S[k], axis=0) for k, u in enumerate(ub)] for ub, m in
           zip(uf, [type(s.metrics[0]).from_nodes(x) for x in nodes])]
    d.moving = None                     # keep the grid where this test puts it
    s.move(nodes, bad, uf)
    from cfd.motion.grid import BDF
    a1, a0, am = BDF[2]
    V = [s.to_vector([v[None] for v in volumes(mg.nodes(t))])[:, 0] for t in (0.0, 0.1, 0.2)]
    U = s.conservative(d.W)
    R = s.to_vector(s.residual(d.W)) + (a1 * V[2] + a0 * V[1] + am * V[0])[:, None] * U / 0.1
    assert np.abs(R).max() / scale > 1e3 * TOL


def test_uniform_flow_stays_uniform_across_a_change_of_time_step():
    """GCL with the variable-step BDF2 weights (a run branched with a new time step,
    :func:`cfd.motion.grid.bdf_weights`): 5 steps of 0.1, then 5 of 0.05 (the first of them a
    variable-step BDF2 step over the last step of 0.1), deforming grid; same tolerance.
    """
    import dataclasses
    s, d, w, scale = _setup("deforming")
    for n in range(10):
        if n == 5:
            d.ctl = dataclasses.replace(d.ctl, dt=0.05)
            d.dt_old = 0.1
        d.advance()
        Rv, _ = d.inner._evaluate()
        err = np.abs(Rv).max() / scale
        dev = max(np.abs(np.asarray(s.interior(d.W, b)) - w[:, None, None, None]).max() for b in range(2))
        assert err < TOL and dev < TOL, (n, err, dev)
    assert d.time == pytest.approx(0.75, abs=1e-12)


def test_variable_step_bdf2_is_exact_for_quadratics():
    """Hairer, Norsett & Wanner (1993) Sec. III.5: the weights differentiate the interpolating
    quadratic, so u = 1 + 2 t + 3 t^2 gives u'(t^{n+1}) to round-off for any step ratio; the
    constant-step weights applied after a change of step do not (the control).
    """
    from cfd.motion.grid import BDF, bdf_weights

    def u(t):
        return 1 + 2 * t + 3 * t ** 2
    for w in (0.5, 1.0, 2.0, 0.37):
        dt_old, dt = 0.1, 0.1 * w
        tm, tn = 1.0, 1.0 + dt_old
        t1 = tn + dt
        a1, a0, am = bdf_weights(2, w)
        assert (a1 * u(t1) + a0 * u(tn) + am * u(tm)) / dt == pytest.approx(2 + 6 * t1, abs=1e-12)
        if w != 1.0:
            b1, b0, bm = BDF[2]
            assert abs((b1 * u(t1) + b0 * u(tn) + bm * u(tm)) / dt - (2 + 6 * t1)) > 1e-3
    assert bdf_weights(2, 1.0) == BDF[2] and bdf_weights(1, 3.0) == BDF[1]
