"""Coupling of a RANS turbulence model (:mod:`cfd.turbulence`) to the flow residual.

:class:`TurbulenceCoupling` holds the per-block fields the model exchanges with
:class:`cfd.solver.system.FlowSystem`: the wall distance, the padded eddy viscosity
``mu_t`` (it enters the mean-flow viscous flux), the diffusivities and Green-Gauss gradients
of the turbulence variables, the model's sources and their Jacobians, and the face mass
fluxes (the implicit turbulence operator, :mod:`cfd.turbulence.implicit`, upwinds on them).

Per residual evaluation: :meth:`TurbulenceCoupling.update` evaluates the model on every
block and fills the ghost values; the residual then adds per face chunk the diffusive flux
:meth:`TurbulenceCoupling.diffusion_flux` and per block the sources.

References
----------
H. Jasak, Error analysis and estimation for the finite volume method with applications to
fluid flows, PhD thesis, Imperial College London, 1996, Sec. 3.3.1.3 (non-orthogonal
correction of the face gradient and its limiter).
"""
from __future__ import annotations

from ..numerics.workspace import einsum_into
from ..turbulence.base import BlockFields
from ..turbulence.wall_distance import wall_distance
from .faces import slab

SLAB_CELLS = 16384  # cells per call of the model's evaluate (8k-34k measured alike, one 101k call 1.5x slower)


class TurbulenceCoupling:
    """Turbulence fields and terms of one :class:`cfd.solver.system.FlowSystem`.

    Attributes (lists with one entry per block)
    ----------
    wall_d : ndarray (nI, nJ, nK)
        Distance to the nearest no-slip wall [L] (1e10 without walls).
    wall_first_distance : dict
        ``id(bc) -> (t1, t2)`` wall distances of the first cells of each wall patch [L].
    mu_t : ndarray (nI+4, nJ+4, nK+4)
        Padded eddy viscosity (non-dimensional, as ``mu``).
    diffusivity, gradients : ndarray (n, ...), (n, 3, ...)
        Padded diffusivities and Green-Gauss gradients of the n turbulence variables (the
        gradients: views into the system's, set by :meth:`update`).
    source, jacobian, cell_diffusivity, fields : per block, from the last :meth:`update`
        The model's :class:`cfd.turbulence.base.TurbulenceTerms` and the
        :class:`cfd.turbulence.base.BlockFields` it was evaluated on.
    laplacian : ndarray (n, nI, nJ, nK) or None
        ``sum_f (grad phi)_f . S / Re`` per cell where the model has a cell diffusivity.
    mass_flux : list (per direction) of ndarray (faces...)
        Face mass fluxes of the last residual [rho V L^2].
    """

    def __init__(self, system):
        xp = system.xp
        self.system = system
        self.model = system.turb
        walls = [(s.block, s.face, s.range1, s.range2) for s in system.boundary_specs if s.type == "adiabatic_wall"]
        if walls:
            self.wall_d = [xp.asarray(d) for d in wall_distance(system.grid, walls)]
        else:
            self.wall_d = [xp.full(c, 1e10) for c in system.cell_shapes]
        self.wall_first_distance = {}
        for bc in system.bcs:
            if bc.name == "adiabatic_wall":
                dp = xp.zeros(system.pad_shapes[bc.patch.block])
                dp[2:-2, 2:-2, 2:-2] = self.wall_d[bc.patch.block]
                self.wall_first_distance[id(bc)] = dp[bc.ii[0][1:]]
        n = self.model.n
        nb = len(system.pad_shapes)
        self.mu_t = [xp.zeros(s) for s in system.pad_shapes]
        self.diffusivity = [xp.zeros((n,) + s) for s in system.pad_shapes]
        self.gradients = [None] * nb       # views into the system's shared Green-Gauss gradients
        self.source = [None] * nb
        self.jacobian = [None] * nb
        self.cell_diffusivity = [None] * nb
        self.fields = [None] * nb
        self.laplacian = [None] * nb
        self.mass_flux = [[xp.zeros(m.S[d].shape[1:]) for d in range(3)] for m in system.metrics]

    def update(self, W, grads):
        """Per block: the model's eddy viscosity, diffusivities and sources from the shared
        Green-Gauss gradients; then the ghost values of mu_t (antisymmetric at no-slip walls:
        zero on the wall face) and of the diffusivities (copied), and the block-interface
        exchange.

        Parameters
        ----------
        W : list of ndarray
            Padded primitive states (nvar, nI+4, nJ+4, nK+4).
        grads : list of ndarray
            Padded Green-Gauss gradients (4 + n + 1, 3, ...) of (u, v, w, T), the turbulence
            variables and the density (:meth:`cfd.solver.system.FlowSystem._gradients`, one
            pass for the viscous flux and the model; their ghost layer 1 is filled there).
        """
        s = self.system
        xp = s.xp
        gas = s.gas
        n = self.model.n
        inner = (slice(2, -2),) * 3
        for b, Wb in enumerate(W):
            G = grads[b][(slice(4, 5 + n), slice(None), *inner)]      # (phi_turb, rho) gradients
            w = Wb[(slice(None), *inner)]
            mu = gas.viscosity(gas.temperature(w[0], w[4]), xp)
            f = BlockFields(w[0], mu, w[5:], grads[b][0:3, :, 2:-2, 2:-2, 2:-2], G[:n], G[n], self.wall_d[b],
                            gas.reynolds)
            self.fields[b] = f
            self.gradients[b] = grads[b][4:4 + n]
            self._evaluate_slabs(b, f)
            if self.cell_diffusivity[b] is not None and self.laplacian[b] is None:
                self.laplacian[b] = xp.zeros((n,) + tuple(s.cell_shapes[b]))
        for bc in s.bcs:
            b = bc.patch.block
            sgn = -1.0 if bc.name == "adiabatic_wall" else 1.0
            for layer in (0, 1):
                self.mu_t[b][bc.gi[layer][1:]] = sgn * self.mu_t[b][bc.ii[layer][1:]]
                self.diffusivity[b][bc.gi[layer]] = self.diffusivity[b][bc.ii[layer]]
        s.exchange([x[None] for x in self.mu_t])
        s.exchange(self.diffusivity)

    def _evaluate_slabs(self, b, f):
        """The model's terms on block ``b`` (fields ``f``), evaluated on slabs of whole
        i-planes of about :data:`SLAB_CELLS` cells: the model's pointwise temporaries then
        stay in the CPU cache (1.5x faster than one call on a 101 376-cell block, the same
        numbers bit for bit: every term is a pointwise function of the cell's fields).
        ``mu_t`` and the diffusivities go straight into the padded arrays; the sources,
        their Jacobians and the cell diffusivities into new (n, nI, nJ, nK) arrays.
        """
        xp = self.system.xp
        nI, nJ, nK = f.rho.shape
        step = max(1, SLAB_CELLS // (nJ * nK))
        mu_t = self.mu_t[b][2:-2, 2:-2, 2:-2]
        D = self.diffusivity[b][:, 2:-2, 2:-2, 2:-2]
        src = jac = E = None
        for i0 in range(0, nI, step):
            i = slice(i0, min(nI, i0 + step))
            t = self.model.evaluate(BlockFields(f.rho[i], f.mu[i], f.phi[:, i], f.grad_u[:, :, i], f.grad_phi[:, :, i],
                                                f.grad_rho[:, i], f.d[i], f.reynolds))
            if src is None:
                src, jac = xp.empty((t.source.shape[0],) + f.rho.shape), xp.empty((t.jacobian.shape[0],) + f.rho.shape)
                if t.cell_diffusivity is not None:
                    E = xp.empty((t.cell_diffusivity.shape[0],) + f.rho.shape)
            mu_t[i] = t.mu_t
            D[:, i] = t.diffusivity
            src[:, i] = t.source
            jac[:, i] = t.jacobian
            if E is not None:
                E[:, i] = t.cell_diffusivity
        self.source[b], self.jacobian[b], self.cell_diffusivity[b] = src, jac, E

    def diffusion_flux(self, b, d, ch, Wd, lo, hi, ws):
        """Diffusive flux ``D_f / Re (grad phi)_f . S`` of the turbulence variables on a
        face chunk, (n, faces...), with the corrected face gradient of
        :mod:`cfd.numerics.viscous` (``D_f`` the average of the two cells); where the
        model has a cell diffusivity, the outward sums ``sum_f (grad phi)_f . S / Re``
        of the chunk's cells are accumulated into :attr:`laplacian` too.

        Parameters
        ----------
        b, d : int
            Block and direction.
        ch : cfd.solver.faces.FaceChunk
        Wd : ndarray
            The chunk's padded state slab; ``lo``, ``hi`` index its left and right cells.
        ws : cfd.numerics.workspace.Workspace
        """
        s = self.system
        xp = s.xp
        re = s.gas.reynolds
        n = self.model.n
        fs = ch.ha.shape
        Gt = self.gradients[b][(slice(None), slice(None), *ch.w[1:])]
        Dt = self.diffusivity[b][ch.w]
        B = ws.buffers("turb_", fs)
        gs = B("gs", n, 3)
        xp.add(Gt[(slice(None), *lo)], Gt[(slice(None), *hi)], out=gs)           # 2 avg
        # (grad phi)_f . S = (phi_R - phi_L) d.S/|d|^2 + avg . (S - d d.S/|d|^2): two-point part
        # plus the non-orthogonal correction, limited to a fraction of the first (Jasak 1996,
        # Sec. 3.3.1.3, OpenFOAM's "limited" Laplacian): across a skewed face next to a wall the
        # averaged cell gradients of omega (~1e12) would otherwise swamp the two-point flux
        gS = B("gS", n)
        einsum_into(xp, "vj...,j...->v...", gs, ch.S, gS)                        # 2 avg . S
        gd = B("corr", n)
        einsum_into(xp, "vj...,j...->v...", gs, ch.d, gd)                        # 2 avg . d
        gd *= ch.d_s
        gS -= gd                                                                 # 2 non-orthogonal part
        t = B("t", n)
        xp.subtract(Wd[hi][5:], Wd[lo][5:], out=t)
        t *= 2.0
        t *= ch.d_s                                                              # 2 two-point part
        lim = s.numerics.nonorthogonal_limit
        if lim is not None:
            bound = B("lim", n)
            xp.abs(t, out=bound)
            bound *= lim
            xp.minimum(gS, bound, out=gS)                # clip(gS, -bound, bound): np.clip is 4x slower
            xp.negative(bound, out=bound)
            xp.maximum(gS, bound, out=gS)
        gS += t
        lap = self.laplacian[b]
        if lap is not None:
            g = B("g", n)
            xp.multiply(gS, 0.5 / re, out=g)
            Lc = lap[ch.r]
            if d == 0:
                xp.subtract(g[slab(4, 1, 1, None)], g[slab(4, 1, 0, -1)], out=Lc)
            else:
                Lc += g[slab(4, 1 + d, 1, None)]
                Lc -= g[slab(4, 1 + d, 0, -1)]
        Df = B("Df", n)
        xp.add(Dt[lo], Dt[hi], out=Df)
        Df *= 0.25 / re
        gS *= Df
        return gS

    def add_sources(self, b, R):
        """``R -= V s`` (the model's sources per unit volume) and, with a cell diffusivity,
        ``R -= E sum_f (grad phi)_f . S / Re`` on the turbulence rows of block ``b``'s
        residual (nvar, nI, nJ, nK).
        """
        m = self.system.metrics[b]
        R[5:] -= self.source[b] * m.volume
        if self.cell_diffusivity[b] is not None:
            R[5:] -= self.cell_diffusivity[b] * self.laplacian[b]
