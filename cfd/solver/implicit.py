"""Implicit backward-Euler pseudo-time step with a first-order Roe Jacobian.

Each steady iteration solves

    (diag(V / dt) + dR1/dU) dU = -R(U),

where R is the full (second-order, viscous) residual and dR1/dU the exact
Jacobian of the *first-order* Roe flux with frozen Roe-averaged dissipation
matrix (``dF/dUL = (A(UL) + |A~|) / 2``, ``dF/dUR = (A(UR) - |A~|) / 2``), the same
low-Mach-fixed dissipation as the residual so the implicit operator matches the
explicit one at low Mach, plus a scalar thin-layer approximation of the
viscous Jacobian (``kappa = max(4/3, gamma/Pr) mu / (Re rho) |S|^2 / (d . S)``).
Boundary ghosts enter through ``dU_ghost/dU_interior`` of the condition, block
interfaces (and the C-grid wake cut) as true off-diagonal couplings.

The matrix is assembled in scipy CSC form with a sparsity pattern computed once
(the 5x5 face blocks are summed into place by one sparse product with a fixed
matrix of signs, in block units, then gathered into CSC order) and solved by a
sparse LU factorisation (default, robust and fast for 2D and small 3D grids) or
GMRES preconditioned by an incomplete LU or by the exact LU of the in-plane
couplings (``preconditioner="planes"``, :mod:`cfd.solver.planes`: large 3D
grids; the factors are reused over ``refactor_every`` iterations).  With the
local time step ``dt = CFL V / lambda`` and CFL ramped to 1e3-1e5 this is a
defect-correction Newton method.

Why this choice: on RANS grids with aspect ratios 1e3-1e4 explicit and
point-implicit smoothers stall because the stiff direction is across the
boundary layer; a direct or ILU-Krylov solve of the coupled first-order system
has no such sensitivity, and in numpy the sparse factorisation runs in compiled
code.  Dual time stepping adds ``3 V / (2 dt_phys)`` to the diagonal; turbulence
equations enlarge the blocks from 5x5 to (5+n)x(5+n).

References
----------
P. L. Roe, J. Comput. Phys. 43 (1981) 357-372.
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 6.2 (implicit
schemes, approximate Jacobians) and App. A.9.
Y. Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., SIAM, 2003 (GMRES, ILU).
"""
from __future__ import annotations

import logging

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..numerics.roe import dissipation_matrix, flux_jacobian
from .block_lines import LineSweepPreconditioner
from .faces import slab
from .line_order import ordered_lines
from .planes import PlanePreconditioner, line_ids, plane_ids

log = logging.getLogger(__name__)

NV = 5
PRECONDITIONERS = ("ilu", "planes", "planes_lines", "lines")
LINE_SOLVERS = ("superlu", "thomas")


def fgmres(op, b, prec, tol, maxiter):
    """Right-preconditioned GMRES (Gram-Schmidt twice, Givens rotations, no restart).

    Solves ``op(x) = b`` from x = 0 to a relative residual ``tol`` in at most
    ``maxiter`` iterations; returns (x, iterations, converged).  Written out
    because the Python overhead of :func:`scipy.sparse.linalg.gmres` dominated
    the implicit iteration on small grids.  Saad (2003), Alg. 9.5; L. Giraud,
    J. Langou, M. Rozloznik, Comput. Math. Appl. 50 (2005) 1069-1075 (CGS2).
    """
    bn = np.sqrt(b @ b)
    if bn == 0.0:
        return np.zeros_like(b), 0, True
    V = np.empty((maxiter + 1, b.size))
    Z = np.empty((maxiter, b.size))
    H = np.zeros((maxiter + 1, maxiter))
    cs, sn = np.zeros(maxiter), np.zeros(maxiter)
    g = np.zeros(maxiter + 1)
    V[0] = b / bn
    g[0] = bn
    k = 0
    for k in range(1, maxiter + 1):
        j = k - 1
        Z[j] = prec(V[j])
        w = op(Z[j])
        # classical Gram-Schmidt applied twice (CGS2, Giraud et al. 2005): as accurate as
        # modified Gram-Schmidt, in four matrix-vector products instead of 2k vector operations
        Vk = V[:k]
        h = Vk @ w
        w -= h @ Vk
        h2 = Vk @ w
        w -= h2 @ Vk
        H[:k, j] = h + h2
        hk = np.sqrt(w @ w)
        H[k, j] = hk
        if hk > 0:
            V[k] = w / hk
        for i in range(j):
            t = cs[i] * H[i, j] + sn[i] * H[i + 1, j]
            H[i + 1, j] = -sn[i] * H[i, j] + cs[i] * H[i + 1, j]
            H[i, j] = t
        r = np.hypot(H[j, j], H[k, j])
        cs[j], sn[j] = H[j, j] / r, H[k, j] / r
        H[j, j] = r
        H[k, j] = 0.0
        g[k] = -sn[j] * g[j]
        g[j] = cs[j] * g[j]
        if abs(g[k]) <= tol * bn or hk == 0:
            break
    y = np.linalg.solve(np.triu(H[:k, :k]), g[:k]) if k else np.zeros(0)
    x = y @ Z[:k]
    return x, k, bool(abs(g[k]) <= tol * bn)


class ImplicitOperator:
    """Assembles and solves the implicit system of a :class:`~cfd.solver.system.FlowSystem`.

    Parameters
    ----------
    system : FlowSystem
    linear_solver : {"lu", "gmres"}
    gmres_tol : float
        Relative tolerance of GMRES (``"gmres"``).
    refactor_every : int
        Largest number of iterations one LU factorisation is reused (``"lu"``, and the
        plane factors of ``"gmres"`` with ``preconditioner="planes"``).
    reuse_tol : float
        Relative linear residual below which a reused factorisation is accepted.
    max_refine : int
        Refinement steps with a reused factorisation before refactorising.
    preconditioner : {"ilu", "planes", "planes_lines"}
        Of GMRES (``"gmres"``) and of the Newton-Krylov solve: ``"ilu"`` an incomplete LU
        of the current matrix (``"gmres"``; the Newton-Krylov solve then uses the full
        LU), ``"planes"`` the LU of the couplings inside the grid planes normal to
        ``plane_axis`` (:mod:`cfd.solver.planes`), ``"planes_lines"`` that followed by
        the LU of the lines along ``plane_axis`` (thin cells along that axis), ``"lines"``
        block-tridiagonal solves along the j, i and k lines of every block, combined
        multiplicatively (:mod:`cfd.solver.block_lines`).
    gmres_iterations : int
        Largest number of GMRES iterations of one solve with ``"planes"`` (the step
        takes the best iterate; an inexact solve is what defect correction needs).
    plane_axis : int
        Block axis whose couplings the plane preconditioner drops (2 = k).
    lag_matrix : bool
        :meth:`matrix` reuses the matrix its reused factors were computed from, with its
        diagonal replaced by the current one, instead of assembling it afresh (the
        Jacobian lags by at most ``refactor_every`` iterations; the residual, hence the
        converged state, does not).
    renew_above : int, optional
        With a plane or line preconditioner: reused factors with which GMRES needed more
        than this many iterations are renewed for the next solve (the solve itself is
        kept); None: renewed only when GMRES misses its tolerance with them.
    stale_iterations : int, optional
        With a plane or line preconditioner: the GMRES budget of a solve with reused
        factors (at most ``gmres_iterations``); None: ``gmres_iterations``.  A solve that
        misses its tolerance with reused factors renews them and is solved again.
    continue_after_miss : bool
        That second solve continues from the iterate of the missed one (GMRES with the fresh
        factors on its residual, to the same tolerance relative to the right-hand side),
        instead of starting again from zero.
    line_solver : {"superlu", "thomas"}
        Factorisation of the line stage of ``"planes_lines"``: SuperLU of all lines, or the
        block Thomas algorithm along the ordered lines (:mod:`cfd.solver.line_order`; SuperLU
        where a line is closed or branches).
    plane_precision : {"double", "single"}
        Of the plane factors of ``"planes"`` and ``"planes_lines"``: "single" factorises the
        in-plane matrix rounded to float32 (:class:`cfd.solver.planes.SingleLU`); GMRES and
        its products stay in double precision.
    """

    def __init__(self, system, linear_solver="lu", gmres_tol=1e-3, refactor_every=10, reuse_tol=0.05,
                 max_refine=3, preconditioner="ilu", gmres_iterations=20, plane_axis=2, lag_matrix=False,
                 renew_above=None, stale_iterations=None, continue_after_miss=False, line_solver="superlu",
                 plane_precision="double"):
        if linear_solver not in ("lu", "gmres"):
            raise ValueError(f"linear_solver {linear_solver!r} not in ['gmres', 'lu']")
        if preconditioner not in PRECONDITIONERS:
            raise ValueError(f"preconditioner {preconditioner!r} not in {sorted(PRECONDITIONERS)}")
        if not (isinstance(gmres_iterations, int) and gmres_iterations >= 1):
            raise ValueError(f"gmres_iterations = {gmres_iterations!r}: must be an integer >= 1")
        if line_solver not in LINE_SOLVERS:
            raise ValueError(f"line_solver {line_solver!r} not in {sorted(LINE_SOLVERS)}")
        if stale_iterations is not None and not (isinstance(stale_iterations, int) and stale_iterations >= 1):
            raise ValueError(f"stale_iterations = {stale_iterations!r}: must be None or an integer >= 1")
        self.sys = system
        self.stale_iterations = stale_iterations
        self.continue_after_miss = bool(continue_after_miss)
        self.linear_solver = linear_solver
        self.preconditioner = preconditioner
        self.gmres_iterations = gmres_iterations
        self.gmres_tol = gmres_tol
        self.refactor_every = refactor_every
        self.reuse_tol = reuse_tol
        self.max_refine = max_refine
        # 2D: the spanwise (y) momentum decouples (v = 0); it is left out of the matrix
        self.comp = [0, 1, 3, 4] if all(system.two_d) else [0, 1, 2, 3, 4]
        self._lu = None
        self._lu_age = 0
        self.lag_matrix = bool(lag_matrix)
        self.renew_above = renew_above
        self._A = None                       # the lagged matrix (lag_matrix), its diagonal and age
        self._A_diag = None
        self._A_age = 0
        self.stats = {"factorisations": 0, "krylov_iterations": 0, "solves": 0, "assemblies": 0}
        self._build_pattern()
        self.planes = None
        if preconditioner == "lines":
            self.planes = LineSweepPreconditioner(system, self.gpad, len(self.comp))
            log.info("line preconditioner: block-tridiagonal sweeps along block axes %s", self.planes.axes)
        elif preconditioner in ("planes", "planes_lines"):
            self.plane = plane_ids(system, self.gpad, plane_axis)
            line = line_ids(system, self.gpad, plane_axis) if preconditioner == "planes_lines" else None
            order = None
            if line is not None and line_solver == "thomas":
                order = ordered_lines(system, self.gpad, plane_axis)
                if order is None:
                    log.warning("line_solver 'thomas': a line along axis %d is closed or branches; SuperLU "
                                "factorises the lines", plane_axis)
            self.planes = PlanePreconditioner(self.plane, len(self.comp), line, getattr(system, "nthreads", 1),
                                              order, plane_precision)
            log.info("plane preconditioner: %d planes normal to axis %d%s", int(self.plane.max()) + 1, plane_axis,
                     "" if line is None else f", {int(line.max()) + 1} lines along it")

    def _build_pattern(self):
        s = self.sys
        gpad = []
        for b, shp in enumerate(s.pad_shapes):
            g = np.full(shp, -1, dtype=np.int64)
            g[2:-2, 2:-2, 2:-2] = s.offsets[b] + np.arange(s.cell_shapes[b][0] * s.cell_shapes[b][1]
                                                             * s.cell_shapes[b][2]).reshape(s.cell_shapes[b])
            gpad.append(g[None])
        s.exchange(gpad)
        self.gpad = [g[0] for g in gpad]
        # the matrix is summed from contribution blocks (nc x nc): the flux Jacobians JL, JR
        # of every face, the ghost chain-rule products J2L, J2R, and the diagonal.  Each
        # contribution enters one or two matrix blocks with sign +-1: S (unique blocks x
        # contributions) holds those signs, so the blocks are S @ V for the stacked
        # contributions V, one sparse product.
        rows, cols, sign, vcol = [], [], [], []
        off = 0

        def add(r, c, m, sg, col):
            """Contributions of the V rows ``col`` (one per True of m) to the blocks (r, c)[m]."""
            rows.append(r[m])
            cols.append(c[m])
            sign.append(np.full(col.size, sg))
            vcol.append(col)
        self.groups = []  # per (b, d): masks and B matrices
        for b in range(len(s.cell_shapes)):
            for d in range(2 if s.two_d[b] else 3):
                n = s.cell_shapes[b][d]
                other = [slice(2, -2)] * 3
                other[d] = slice(None)
                G = self.gpad[b][tuple(other)]
                iL = G[slab(3, d, 1, n + 2)]
                iR = G[slab(3, d, 2, n + 3)]
                f = np.arange(n + 1).reshape([-1 if a == d else 1 for a in range(3)])
                ownL = np.broadcast_to(f >= 1, iL.shape)
                ownR = np.broadcast_to(f <= n - 1, iL.shape)
                physL = iL < 0
                physR = iR < 0
                cL = np.where(physL, iR, iL)
                cR = np.where(physR, iL, iR)
                # second interior cell behind a physical face (ghosts that extrapolate)
                i2R = G[slab(3, d, 3, n + 4)]
                i2L = G[slab(3, d, 0, n + 1)]
                m2L = physL & ownR & (i2R >= 0) if n >= 2 else np.zeros_like(physL)
                m2R = physR & ownL & (i2L >= 0) if n >= 2 else np.zeros_like(physR)
                nf = iL.size
                faceL, faceR = off + np.arange(nf), off + nf + np.arange(nf)      # columns of JL, JR in V
                off += 2 * nf
                # dF/dUL enters row iL with +, row iR with -; dF/dUR likewise
                add(iL, cL, ownL, 1.0, faceL[ownL.ravel()])
                add(iR, cL, ownR, -1.0, faceL[ownR.ravel()])
                add(iL, cR, ownL, 1.0, faceR[ownL.ravel()])
                add(iR, cR, ownR, -1.0, faceR[ownR.ravel()])
                k2L, k2R = int(m2L.sum()), int(m2R.sum())
                add(iR, i2R, m2L, -1.0, off + np.arange(k2L))
                add(iL, i2L, m2R, 1.0, off + k2L + np.arange(k2R))
                off += k2L + k2R
                # ghost Jacobians dU_g/dU_1, dU_g/dU_2, stored for the physical faces only
                mapL = np.full(iL.shape, -1, dtype=np.int64)
                mapR = np.full(iL.shape, -1, dtype=np.int64)
                nL, nR = int(physL.sum()), int(physR.sum())
                mapL[physL] = np.arange(nL)
                mapR[physR] = np.arange(nR)
                BL, B2L = np.zeros((nL, NV, NV)), np.zeros((nL, NV, NV))
                BR, B2R = np.zeros((nR, NV, NV)), np.zeros((nR, NV, NV))
                self.groups.append((b, d, n, ownL, ownR, physL, physR, BL, BR, m2L, m2R, B2L, B2R, mapL, mapR))
        ncell = s.ncells
        rows.append(np.arange(ncell))
        cols.append(np.arange(ncell))
        sign.append(np.ones(ncell))
        vcol.append(off + np.arange(ncell))
        nV = off + ncell
        rows = np.concatenate(rows).astype(np.int64)
        cols = np.concatenate(cols).astype(np.int64)
        bkey = cols * ncell + rows                  # block column-major: the CSC order of the blocks
        ub, binv = np.unique(bkey, return_inverse=True)
        nub = ub.size
        self._S = sp.csr_matrix((np.concatenate(sign), (binv.ravel(), np.concatenate(vcol))), shape=(nub, nV))
        del bkey, binv
        nc = len(self.comp)
        bc_, br_ = ub // ncell, ub % ncell
        # CSC layout: block column c holds m_c blocks from unique index s_c on; element (u, a, b)
        # (row nc r_u + a, column nc c_u + b) lies at nc^2 s_c + b nc m_c + (u - s_c) nc + a
        start = np.searchsorted(bc_, np.arange(ncell + 1))
        m = np.diff(start)
        u = np.arange(nub)
        a = np.arange(nc)
        pos = (nc * nc * start[bc_][:, None, None] + a[None, None, :] * nc * m[bc_][:, None, None]
               + (u - start[bc_])[:, None, None] * nc + a[None, :, None])      # (u, row a, column b)
        self._gather = np.empty(nub * nc * nc, dtype=np.int64)
        self._gather[pos.ravel()] = np.arange(nub * nc * nc)
        N = nc * ncell
        self.indices = np.empty(nub * nc * nc, dtype=np.int32)
        self.indices[pos.ravel()] = (nc * br_[:, None, None] + a[None, :, None] + 0 * a[None, None, :]).ravel()
        colstart = nc * nc * start[:-1][:, None] + a[None, :] * nc * m[:, None]          # (block column, b)
        self.indptr = np.concatenate([colstart.ravel(), [nub * nc * nc]]).astype(np.int32)
        self.N = N
        self.nnz = nub * nc * nc
        diag_u = np.searchsorted(ub, np.arange(ncell, dtype=np.int64) * (ncell + 1))
        self._diag_pos = pos[diag_u][:, a, a].ravel()             # CSC position of (nc i + a, nc i + a)
        log.info("implicit operator: %d unknowns, %d non-zeros", N, self.nnz)

    def _boundary_jacobians(self, W):
        s = self.sys
        for grp in self.groups:
            for B in (grp[7], grp[8], grp[11], grp[12]):
                B[...] = 0.0
        lookup = {(g[0], g[1]): g for g in self.groups}
        for bc in s.bcs:
            p = bc.patch
            key = (p.block, p.axis)
            if key not in lookup:
                continue
            J = bc.ghost_jacobian(W[p.block])
            if J is None:
                continue
            b, d, n, ownL, ownR, physL, physR, BL, BR, m2L, m2R, B2L, B2R, mapL, mapR = lookup[key]
            fi = (mapR if p.side else mapL)[p.face_index(n)[1:]]
            if fi.size and fi.min() < 0:
                raise RuntimeError(f"boundary {bc.name!r} of block {p.block} lies on faces that are not physical")
            (BR if p.side else BL)[fi] = J
            J2 = bc.ghost_jacobian_layer2(W[p.block])
            if J2 is not None:
                (B2R if p.side else B2L)[fi] = J2

    def matrix(self, W, diag):
        """The implicit matrix of this iteration: :meth:`assemble`, or with ``lag_matrix``
        the matrix of the stored factors with its diagonal ``diag`` (ncells,) [L^3/T] put in
        place, while the factors are reused and the matrix is younger than ``refactor_every``
        iterations.  A freshly assembled matrix renews the factors (they belong together).
        """
        if not self.lag_matrix:
            return self.assemble(W, diag)
        if self._A is not None and self._lu is not None and self._lu_age < self.refactor_every \
                and self._A_age < self.refactor_every:
            # A = diag(V/dt) (x) I + J: only the first term changes
            self._A.data[self._diag_pos] += np.repeat(diag - self._A_diag, len(self.comp))
            self._A_diag = np.array(diag, dtype=float)
            self._diag = diag
            self._A_age += 1
            return self._A
        self._A = None                          # one matrix in memory at a time
        self._A = self.assemble(W, diag)
        self._A_diag = np.array(diag, dtype=float)
        self._A_age = 1
        self.renew()
        return self._A

    def assemble(self, W, diag):
        """CSC matrix diag(diag) (x) I5 + dR1/dU; ``diag`` is (ncells,) [L^3/T]."""
        self.stats["assemblies"] += 1
        s = self.sys
        g = s.gas.gamma
        self._boundary_jacobians(W)
        data = []
        for (b, d, n, ownL, ownR, physL, physR, BL, BR, m2L, m2R, B2L, B2R, mapL, mapR) in self.groups:
            m = s.metrics[b]
            other = [slice(2, -2)] * 3
            other[d] = slice(None)
            Wd = W[b][(slice(None), *other)][:NV]
            L1 = Wd[slab(4, 1 + d, 1, n + 2)]
            R1 = Wd[slab(4, 1 + d, 2, n + 3)]
            S = m.S[d]
            A = m.area[d]
            Ap = np.where(A > 0, A, 1.0)                # collapsed faces (zero area) carry no flux
            nx, ny, nz = S[0] / Ap, S[1] / Ap, S[2] / Ap
            vg = 0.0 if m.vg is None else m.vg[d]
            vgn = vg / Ap
            JL = flux_jacobian(L1, S[0], S[1], S[2], g)
            JR = flux_jacobian(R1, S[0], S[1], S[2], g)
            D = dissipation_matrix(L1, R1, nx, ny, nz, vgn, g, s.numerics.entropy_fix,
                                   s.numerics.low_mach_fix, np, s.mach_cut, s.linear_fix,
                                   None if m.ug is None else m.ug[d]) * A[..., None, None]
            eye = np.eye(NV)
            # dF/dUL = (A(UL) + |A~|) / 2, dF/dUR = (A(UR) - |A~|) / 2, in place
            JL += D
            JL *= 0.5
            JR -= D
            JR *= 0.5
            del D
            if m.vg is not None:
                JL -= 0.5 * np.asarray(vg)[..., None, None] * eye
                JR -= 0.5 * np.asarray(vg)[..., None, None] * eye
            if s.numerics.viscous:
                rf = 0.5 * (L1[0] + R1[0])
                Tf = s.gas.temperature(rf, 0.5 * (L1[4] + R1[4]))
                mu = s.gas.viscosity(Tf)
                if s.mu_t is not None:                  # eddy viscosity (turbulence models)
                    mt = s.mu_t[b][tuple(other)]
                    mu = mu + 0.5 * (mt[slab(3, d, 1, n + 2)] + mt[slab(3, d, 2, n + 3)])
                dS = np.abs(np.sum(s.dvec[b][d] * S, axis=0))
                # collapsed faces (A = 0, hence d . S = 0) carry no viscous flux: kappa = 0, not 0/0
                # (a NaN here made the ILU of the SACCON tip-cap grid fail with "matrix is singular")
                kap = max(4.0 / 3.0, g / s.gas.prandtl) * mu / (s.gas.reynolds * rf) * \
                    np.where(dS > 0, A * A / np.where(dS > 0, dS, 1.0), 0.0)
                JL += kap[..., None, None] * eye
                JR -= kap[..., None, None] * eye
            # ghost states: chain rule through dU_g/dU_1 (and dU_g/dU_2 where the ghost extrapolates)
            J2L = JL[m2L] @ B2L[mapL[m2L]]
            J2R = JR[m2R] @ B2R[mapR[m2R]]
            if physL.any():                             # the products only at the physical faces
                JL[physL] = JL[physL] @ BL
            if physR.any():
                JR[physR] = JR[physR] @ BR
            c = self.comp
            if len(c) < NV:
                JL = JL[..., c, :][..., :, c]
                JR = JR[..., c, :][..., :, c]
                J2L = J2L[..., c, :][..., :, c]
                J2R = J2R[..., c, :][..., :, c]
            data += [JL, JR, J2L, J2R]
        nc = len(self.comp)
        data.append(diag[:, None, None] * np.eye(nc))
        self._diag = diag
        V = np.concatenate([x.reshape(-1, nc * nc) for x in data])
        blocks = self._S @ V                           # (unique blocks, nc^2): the signed sums
        return sp.csc_matrix((blocks.reshape(-1)[self._gather], self.indices, self.indptr), shape=(self.N, self.N))

    def _factorise(self, A):
        """Sparse LU of A: minimum degree on A^T + A (the pattern is structurally
        symmetric) with diagonal pivoting, which keeps the fill ~6x nnz(A); the
        general partial-pivoting path (MMD on A^T A) is the fallback.  With the
        plane preconditioner: the LU of A's in-plane part.
        """
        self.stats["factorisations"] += 1
        if self.planes is not None:
            return self.planes.factorise(A, same_pattern=True)
        try:
            return spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                             options={"SymmetricMode": True})
        except RuntimeError:
            return spla.splu(A, permc_spec="MMD_ATA")

    def renew(self):
        """Mark the stored factors stale: the next solve factorises its matrix afresh."""
        self._lu_age = self.refactor_every

    def _preconditioner(self, A):
        """The stored LU of an earlier first-order matrix while it is younger than
        ``refactor_every`` iterations, else a fresh factorisation of A.
        """
        if self._lu is None or self._lu_age >= self.refactor_every:
            self._lu = None                     # free the old factors first: one set in memory at a time
            self._lu = self._factorise(A)
            self._lu_age = 0
        self._lu_age += 1
        return self._lu

    def solve_matrix_free(self, A, rhs, matvec, tol=0.05, maxiter=30):
        """Newton-Krylov step: right-preconditioned GMRES on ``matvec`` (the product
        of the full Jacobian ``diag(V/dt) + dR/dU``, by finite differences of the
        residual), preconditioned by the LU of the first-order matrix A.

        Parameters
        ----------
        A : scipy.sparse matrix
            First-order implicit matrix (the preconditioner), reduced components.
        rhs : ndarray, shape (ncells, 5)
        matvec : callable
            ``matvec(v)`` for v of shape (ncells, 5) returns the product, same shape.
        tol : float
            Relative residual of the linear solve.

        Returns
        -------
        x : ndarray, shape (ncells, 5)
        info : str
            ``"nk(k)"`` with k GMRES iterations, ``"nk(k, refactor)"`` when the
            stored factors were renewed after a failed solve.
        """
        c = self.comp
        nc = len(c)
        red = nc < NV
        self.stats["solves"] += 1

        def op(v):
            full = np.zeros((self.sys.ncells, NV))
            full[:, c] = v.reshape(-1, nc)
            return matvec(full)[:, c].reshape(-1)
        b = np.ascontiguousarray(rhs[:, c]).reshape(-1)
        info = ""
        for attempt in range(2):
            M = self._preconditioner(A)
            x, k, ok = fgmres(op, b, M.apply(A) if self.planes is not None else M.solve, tol, maxiter)
            self.stats["krylov_iterations"] += k
            if ok:
                break
            self._lu_age = self.refactor_every      # stale factors: renew and retry once
            info = ", refactor"
        out = np.empty_like(rhs)
        out[:, c] = x.reshape(-1, nc)
        if red:
            out[:, 2] = rhs[:, 2] / self._diag
        return out, f"nk({k}{info})"

    def _solve_preconditioned(self, A, b):
        """GMRES with the plane or line preconditioner: (x, iterations, converged, info).

        Reused factors get ``stale_iterations`` GMRES iterations; when they miss the
        tolerance they are renewed at once and the system is solved again (from the missed
        iterate with ``continue_after_miss``: GMRES on its residual ``b - A x`` to the
        tolerance ``gmres_tol |b| / |b - A x|``, so the sum meets ``gmres_tol``).
        """
        info = ""
        Ar = A.tocsr()                  # for the products: CSR is 1.3-1.5x faster than CSC
        fresh = self._lu is None or self._lu_age >= self.refactor_every
        budget = self.gmres_iterations
        if not fresh and self.stale_iterations is not None:
            budget = min(self.stale_iterations, budget)
        M = self._preconditioner(A)
        x, k, ok = fgmres(Ar.__matmul__, b, M.apply(Ar), self.gmres_tol, budget)
        self.stats["krylov_iterations"] += k
        if not (ok or fresh):
            # factors of an earlier matrix that no longer precondition this one: renew them
            # and solve again (on the SACCON tip at CFL 100 the inexact solves of stale
            # factors fed a growing oscillation)
            self._lu_age = self.refactor_every
            info = ", refactor"
            M = self._preconditioner(A)
            r = b - Ar @ x if self.continue_after_miss else b
            rn, bn = np.sqrt(r @ r), np.sqrt(b @ b)
            if rn <= self.gmres_tol * bn:
                ok = True
            else:
                d, k2, ok = fgmres(Ar.__matmul__, r, M.apply(Ar), self.gmres_tol * bn / rn, self.gmres_iterations)
                self.stats["krylov_iterations"] += k2
                x, k = (x + d, k + k2) if self.continue_after_miss else (d, k2)
                info += ", continued" if self.continue_after_miss else ""
        elif ok and not fresh and self.renew_above is not None and k > self.renew_above:
            self.renew()                # the reused factors have degraded: fresh ones next time
            info += ", renew"
        return x, k, ok, info

    def solve(self, A, rhs):
        """Solve A x = rhs, rhs shape (ncells, 5); returns (x, info string).

        ``lu``: a sparse LU factorisation of an earlier matrix is reused as the
        preconditioner of up to ``max_refine`` preconditioned Richardson
        (iterative refinement) steps on the current matrix; when the relative
        linear residual is then still above ``reuse_tol``, or the factors are
        ``refactor_every`` iterations old, A is factorised afresh (one direct
        solve).  Once the CFL number has reached its maximum the matrix changes
        slowly and one factorisation serves many iterations.  An inexact linear
        solve to ``reuse_tol`` does not slow the defect-correction iteration,
        whose rate is set by the first- vs second-order mismatch.
        ``gmres``: ILU-preconditioned restarted GMRES to ``gmres_tol`` (3D grids
        too large for LU).
        """
        c = self.comp
        out = np.empty_like(rhs)
        if len(c) < NV:
            out[:, 2] = rhs[:, 2] / self._diag
        b = np.ascontiguousarray(rhs[:, c]).reshape(-1)
        self.stats["solves"] += 1
        if self.linear_solver == "lu":
            x = None
            bn = np.linalg.norm(b)
            if self._lu is not None and self._lu_age < self.refactor_every and bn > 0:
                x = self._lu.solve(b)
                for _ in range(self.max_refine):
                    r = b - A @ x
                    rel = np.linalg.norm(r) / bn
                    if rel <= self.reuse_tol:
                        break
                    x = x + self._lu.solve(r)
                    self.stats["krylov_iterations"] += 1
                else:
                    rel = np.linalg.norm(b - A @ x) / bn
                self._lu_age += 1
                if not (rel <= self.reuse_tol):
                    x = None
            if x is None:
                self._lu = None                 # free the old factors first: one set in memory at a time
                self._lu = self._factorise(A)
                self._lu_age = 1
                x = self._lu.solve(b)
            out[:, c] = x.reshape(-1, len(c))
            return out, "lu"
        if self.planes is not None:
            x, k, ok, info = self._solve_preconditioned(A, b)
            out[:, c] = x.reshape(-1, len(c))
            return out, f"gmres-planes({k}{info}{'' if ok else ', inexact'})"
        ilu = spla.spilu(A, drop_tol=1e-5, fill_factor=4, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                         options={"SymmetricMode": True})
        M = spla.LinearOperator(A.shape, ilu.solve)
        it = [0]

        def count(_):
            it[0] += 1
        x, info = spla.gmres(A, b, M=M, rtol=self.gmres_tol, restart=30, maxiter=3, callback=count,
                             callback_type="pr_norm")
        self.stats["krylov_iterations"] += it[0]
        self.stats["factorisations"] += 1
        out[:, c] = x.reshape(-1, len(c))
        return out, f"gmres({info})"
