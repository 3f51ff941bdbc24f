"""Work buffers and the slab-wise turbulence model evaluation of the residual.

- :meth:`cfd.numerics.workspace.Workspace.buffers` returns the same storage as
  :meth:`~cfd.numerics.workspace.Workspace.get` and follows a buffer that grew.
- :class:`cfd.solver.turbulence_coupling.TurbulenceCoupling` evaluates the model on slabs of
  i-planes (``SLAB_CELLS``); every model term is a pointwise function of its cell's fields,
  so the result must equal one call of ``evaluate`` on the whole block exactly (tolerance 0),
  for SST, BSL and SA on a distorted block with a wall, with slabs that do not divide the block.
"""
import numpy as np
import pytest

from cfd.grid.block import Block, MultiBlockGrid, cartesian_block
from cfd.numerics.workspace import Workspace
from cfd.physics.gas import PerfectGas
from cfd.solver import turbulence_coupling
from cfd.solver.system import BoundarySpec, FlowSystem, Numerics
from cfd.turbulence import make_model


def test_buffers_share_the_workspace_storage_and_follow_growth():
    ws = Workspace()
    B = ws.buffers("k_", (4, 5))
    a = B("x", 2)
    assert a.shape == (2, 4, 5) and B("x", 2) is a
    assert np.shares_memory(a, ws.get("k_x", (2, 4, 5)))
    big = ws.buffers("k_", (40, 5))("x", 2)                 # the pool of "k_x" grows
    B2 = ws.buffers("k_", (4, 5))
    assert B2 is not B and np.shares_memory(B2("x", 2), big)
    assert not np.shares_memory(B2("y"), B2("x", 2))        # two names never alias


def _system(model):
    rng = np.random.default_rng(7)
    b = cartesian_block(np.linspace(0, 1, 8), np.geomspace(1e-3, 1, 6) - 1e-3, np.linspace(0, 0.5, 4))
    x = b.xyz + 0.02 * rng.standard_normal(b.xyz.shape)
    x[1, :, 0, :] = 0.0
    gas = PerfectGas(mach=0.3, reynolds=1e5)
    bcs = [BoundarySpec(0, f, "adiabatic_wall" if f == "jmin" else "farfield")
           for f in ("imin", "imax", "jmin", "jmax", "kmin", "kmax")]
    s = FlowSystem(MultiBlockGrid((Block(x),)), bcs, gas, np.array([1.0, 0.9, 0.2, 0.05, gas.p_inf]),
                   Numerics(viscous=True), turbulence=make_model(model))
    W = s.new_state()
    inner = s.interior(W, 0)
    inner[:5] *= 1.0 + 0.05 * rng.standard_normal(inner[:5].shape)
    inner[5:] *= np.exp(0.5 * rng.standard_normal(inner[5:].shape))
    s.fill_ghosts(W)
    return s, W


@pytest.mark.parametrize("model", ["sst", "bsl", "sa"])
def test_slab_evaluation_equals_one_call_on_the_block(model, monkeypatch):
    s, W = _system(model)
    monkeypatch.setattr(turbulence_coupling, "SLAB_CELLS", 2 * 5 * 3)    # 2 of 7 i-planes per slab
    s.residual(W)
    tc = s.turbulence_coupling
    whole = s.turb.evaluate(tc.fields[0])
    inner = (slice(2, -2),) * 3
    assert np.array_equal(tc.mu_t[0][inner], whole.mu_t)
    assert np.array_equal(tc.diffusivity[0][(slice(None), *inner)], whole.diffusivity)
    assert np.array_equal(tc.source[0], whole.source)
    assert np.array_equal(tc.jacobian[0], whole.jacobian)
    if whole.cell_diffusivity is None:
        assert tc.cell_diffusivity[0] is None
    else:
        assert np.array_equal(tc.cell_diffusivity[0], whole.cell_diffusivity)
