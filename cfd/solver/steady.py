"""Steady solution: a controller (CFL ramp, convergence, divergence) around an
implicit stepper (:class:`cfd.solver.implicit.ImplicitOperator`).

Each iteration: fill ghosts, residual and wall forces, local time step
``dt = CFL V / lambda``, solve ``(V/dt + J) dU = -R``, limit the update to a
relative change of density and pressure of ``max_update`` per cell, check the
new state (finite, rho > 0, p > 0).  A failed step is retried from the last good
state with the CFL divided by 10 (up to ``max_retries`` times); then
:class:`DivergenceError` is raised, naming the block and cell, and
``solver.W`` still holds the last good state.

Convergence: residual norms per equation ``rms(R_k / V)``; the residual drop is
the largest over equations of ``norm_k / norm_k(first iteration)`` (equations
whose initial norm is below 1e-12 of the largest are ignored, e.g. the spanwise
momentum of a 2D case).  The turbulence equations are measured from the largest
norm they have reached (their initial residual, from a uniform free stream, is
only that of the wall ghosts and is no scale).  Force convergence: the range of CL, CD and Cm over the
last ``force_window`` iterations is below ``force_tolerance``.  ``stop_on``
selects "residual", "forces", or "either".

Dual time stepping (:mod:`cfd.solver.dual_time`) wraps this loop: each physical step
runs it with the physical-time source added to the residual and ``time_diagonal`` to
the implicit diagonal.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from ..forces import Reference, coefficients
from ..settings import SolverSettings
from .implicit import ImplicitOperator
from .threads import blas_threads

log = logging.getLogger(__name__)

FREEZE_WINDOW = 10   # iterations over which the forces must have settled before the limiter is frozen


class DivergenceError(RuntimeError):
    """The solution diverged: ``block``, ``cell`` (i, j, k), ``iteration``, ``reason``."""

    def __init__(self, msg, block=None, cell=None, iteration=None, reason=None):
        super().__init__(msg)
        self.block, self.cell, self.iteration, self.reason = block, cell, iteration, reason


SteadyControl = SolverSettings
"""The controller settings: the ``[solver]`` section of a case (:class:`cfd.settings.SolverSettings`)."""


@dataclass
class History:
    """Convergence history: one entry per iteration."""

    iteration: list = field(default_factory=list)
    residuals: list = field(default_factory=list)   # (nvar,) rms(R/V) per equation
    cfl: list = field(default_factory=list)
    forces: list = field(default_factory=list)      # dicts of coefficients
    wall_time: list = field(default_factory=list)

    def as_arrays(self):
        """The history as numpy arrays (iteration, residuals, cfl, wall_time, one ``force_<name>`` per force)."""
        keys = sorted(self.forces[0]) if self.forces else []
        return {"iteration": np.asarray(self.iteration), "residuals": np.asarray(self.residuals),
                "cfl": np.asarray(self.cfl), "wall_time": np.asarray(self.wall_time),
                **{f"force_{k}": np.asarray([f[k] for f in self.forces]) for k in keys}}


@dataclass
class SteadyResult:
    """Outcome of a steady run: convergence flag and reason, iterations, wall time [s], final forces."""

    converged: bool
    reason: str
    iterations: int
    wall_time: float
    forces: dict
    history: History


def check_state(system, W):
    """None if every interior cell is finite with rho, p > 0, else (block, (i,j,k), reason)."""
    for b in range(len(W)):
        w = system.interior(W, b)
        bad = ~np.isfinite(w).all(axis=0)
        if bad.any():
            return b, tuple(int(i) for i in np.argwhere(bad)[0]), "non-finite value"
        for k, name in ((0, "density"), (4, "pressure")):
            neg = w[k] <= 0
            if neg.any():
                return b, tuple(int(i) for i in np.argwhere(neg)[0]), f"negative {name}"
    return None


class SteadySolver:
    """Implicit local-time-stepping solver for steady flow.

    Parameters
    ----------
    system : FlowSystem
    control : SteadyControl
    reference : Reference
    alpha, beta : float
        Flow angles [rad] (force axes).
    forces_hooks : sequence of callable
        Observers of the force coefficients: ``hook(forces)`` after each evaluation, in
        order; a hook may add or replace entries of the dict (e.g. the full-aircraft
        coefficients of a half-span model), and what it leaves is what the history, the
        stop rule and the result see (:meth:`add_forces_hook`).
    """

    def __init__(self, system, control=SteadyControl(), reference=Reference(), alpha=0.0, beta=0.0,
                 forces_hooks=()):
        if control.stop_on not in ("residual", "forces", "either"):
            raise ValueError(f"stop_on {control.stop_on!r} not in ['either', 'forces', 'residual']")
        self.sys = system
        self.ctl = control
        self.ref = reference
        self.alpha, self.beta = alpha, beta
        self.op = ImplicitOperator(system, control.linear_solver, gmres_tol=control.gmres_tol,
                                   refactor_every=control.refactor_every, preconditioner=control.preconditioner,
                                   gmres_iterations=control.gmres_iterations, lag_matrix=control.lag_jacobian,
                                   renew_above=control.gmres_iterations // 2 if control.refactor_cfl > 0 else None,
                                   stale_iterations=control.stale_gmres_iterations or None,
                                   continue_after_miss=control.continue_after_miss,
                                   line_solver=control.line_solver, plane_precision=control.plane_precision)
        self.top = None
        if system.turb is not None:
            from ..turbulence.implicit import TurbulenceImplicit
            self.top = TurbulenceImplicit(system, self.op.gpad, refactor_every=control.refactor_every)
        self._tplanes = None
        self.W = None
        self.history = History()
        self.cfl = control.cfl_start
        self.norm0 = None
        self._prev = None
        self._retries = 0
        self.volume = system.to_vector([m.volume[None] for m in system.metrics])[:, 0]
        self.cfl_factor = np.ones(system.ncells) if control.local_cfl else None
        self._clipped = None
        self.first_order_cells = np.zeros(system.ncells, bool) if control.local_first_order > 0 else None
        self.forces_hooks = list(forces_hooks)
        self.time_diagonal = None      # (ncells,) physical-time diagonal [L^3/T] of dual time stepping
        self._factor_cfl = None        # CFL number(s) at which the reused factors were computed (refactor_cfl)

    def initialise(self, W=None):
        """Set the state (padded primitives; default the free stream) and fill ghosts."""
        self.W = self.sys.new_state() if W is None else W
        self.sys.fill_ghosts(self.W)
        return self

    def _evaluate(self):
        R, walls = self.sys.residual(self.W, record=True)
        forces = coefficients(self.sys, walls, self.ref, self.alpha, self.beta)
        for bc in self.sys.bcs:
            if bc.name == "farfield" and bc.params.get("vortex"):
                # 2D lift per unit span, normalised by the vortex chord: CL * S_ref / (span * chord)
                span = bc.params.get("span", 1.0)
                bc.set_lift(forces["CL"] * self.ref.area / (span * bc.params["chord"]))
        for hook in self.forces_hooks:
            hook(forces)
        return self.sys.to_vector(R), forces

    def add_forces_hook(self, hook):
        """Call ``hook(forces)`` after each force evaluation (after the earlier hooks)."""
        self.forces_hooks.append(hook)
        return self

    def step(self, Rv):
        """One implicit step from the current state with residual vector Rv (ncells, nvar).

        With a turbulence model the step is loosely coupled: the mean flow with the
        eddy viscosity frozen, then the turbulence equations with the mean flow frozen
        (:mod:`cfd.turbulence.implicit`), from the same residual.  Reused factors: when
        the mean flow's are absent (``op._lu is None``, as at the start, after a restart
        or a dual-time step's reset), the turbulence equations' are renewed too, so a
        step from a given state does not depend on the history before it.
        """
        s = self.sys
        if self.top is not None and self.op._lu is None:   # fresh mean-flow factors: fresh turbulence ones too
            self.top.renew()
        self._renew_on_cfl()
        nfac = self.op.stats["factorisations"]
        lam = s.to_vector([x[None] for x in s.spectral_radius(self.W)])[:, 0]
        U0 = s.conservative(self.W)
        Rm = Rv[:, :5]
        for attempt in range(self.ctl.max_retries + 1):
            cfl = self._cell_cfl()
            diag = lam / cfl
            if self.time_diagonal is not None:        # dual time stepping: + a V^{n+1} / dt (cfd.solver.dual_time)
                diag = diag + self.time_diagonal
            A = self.op.matrix(self.W, diag)
            if self.ctl.matrix_free:
                dU, info = self.op.solve_matrix_free(A, -Rm, self._jacobian_product(U0, Rv, diag),
                                                     self.ctl.krylov_tol, self.ctl.krylov_iterations)
            else:
                dU, info = self.op.solve(A, -Rm)
            dU = self._limit(U0[:, :5], dU)
            if self.top is not None:
                dT = self._turbulence_update(diag, -Rv[:, 5:])
                dU = np.concatenate([dU, self.top.limit(U0[:, 5:], dT)], axis=1)
            Wn = [w.copy() for w in self.W]
            U = U0 + dU
            s.set_conservative(Wn, U)
            bad = check_state(s, Wn)
            if bad is None:
                self.W = Wn
                self._update_local_cfl()
                if self.op.stats["factorisations"] > nfac:
                    self._factor_cfl = cfl
                return info
            self.cfl = max(self.cfl / 10.0, 0.1)
            log.warning("step failed (%s in block %d cell %s); retry with CFL %.3g", bad[2], bad[0], bad[1], self.cfl)
        b, cell, reason = bad
        raise DivergenceError(f"diverged at iteration {len(self.history.iteration)}: {reason} in block {b} "
                              f"cell {cell}; the last good state is kept", b, cell, len(self.history.iteration),
                              reason)

    def _cell_cfl(self):
        """The CFL number of each cell (the global one times the local factor), or the global one."""
        return self.cfl if self.cfl_factor is None else self.cfl * self.cfl_factor

    def _renew_on_cfl(self):
        """``refactor_cfl`` > 1: mark the reused factors (mean flow and turbulence) stale once
        the CFL number of any cell differs from the one they were computed at by more than
        that factor.  While the CFL ramps (x ``cfl_growth`` per iteration) the diagonal
        ``V / dt`` of the matrix changes with it, and where the local CFL reduction halves a
        cell's CFL the diagonal doubles there; factors of a matrix with another diagonal
        precondition the current one poorly (on the SACCON at CFL 500-1000 the solves with
        them missed their tolerance and were repeated).  At a constant CFL the factors are
        kept until a solve with them misses its tolerance or they reach ``refactor_every``
        iterations.
        """
        f, c = self._factor_cfl, self.ctl.refactor_cfl
        if c <= 1.0 or f is None:
            return
        cur = self._cell_cfl()
        if np.max(np.maximum(cur / f, f / cur)) > c:
            self.op.renew()
            if self._tplanes is not None:
                self._tlu_age = self.ctl.refactor_every
            if self.top is not None:
                self.top.renew()

    def _turbulence_update(self, diag, rhs):
        """``d(rho phi)`` (ncells, n) of the turbulence equations: the direct solves of
        :meth:`cfd.turbulence.implicit.TurbulenceImplicit.solve`, or, with the plane
        preconditioner, per variable GMRES preconditioned by the LU of the in-plane
        part of the same matrix (a 3D scalar LU fills in too much); the factors are
        reused like the mean flow's (``refactor_every``), and renewed at once when
        GMRES misses its tolerance with old factors.
        """
        if self.op.planes is None:
            return self.top.solve(self.W, diag, rhs)
        from .implicit import fgmres
        if self._tplanes is None:
            self._tplanes = self.op.planes.scalar()
            self._tlu, self._tlu_age = [None] * rhs.shape[1], self.ctl.refactor_every
        out = np.empty_like(rhs)
        jac = self.top.source_jacobian()
        fresh = self._tlu_age >= self.ctl.refactor_every
        for j in range(rhs.shape[1]):
            A = self.top.assemble(self.W, diag, j, jac).tocsc()
            Ar = A.tocsr()                  # for the products (faster than CSC)
            b = np.ascontiguousarray(rhs[:, j])
            for attempt in range(2):
                if fresh or attempt or self._tlu[j] is None:
                    self._tlu[j] = None         # free the old factors first
                    self._tlu[j] = self._tplanes.factorise(A)
                x, k, ok = fgmres(Ar.__matmul__, b, self._tlu[j].apply(Ar), self.ctl.gmres_tol,
                                  self.ctl.gmres_iterations)
                if ok or fresh or attempt:
                    break
            out[:, j] = x
            self.top.stats["solves"] += 1
        self._tlu_age = 1 if fresh else self._tlu_age + 1
        return out

    def _jacobian_product(self, U0, R0, diag):
        """``v -> diag v + (R(U0 + eps v) - R(U0)) / eps``: the product of the full
        implicit matrix (second-order, limited, viscous residual) with v, by a
        forward difference with ``eps = sqrt(eps_mach) (1 + |U0|) / |v|``
        (Knoll & Keyes, J. Comput. Phys. 193 (2004) 357-397, Eq. 12).
        """
        s = self.sys
        un = float(np.sqrt(np.sum(U0[:, :5] ** 2)))
        Wp = [w.copy() for w in self.W]

        nm = 5

        def product(v):
            vn = float(np.sqrt(np.sum(v * v)))
            if vn == 0.0:
                return np.zeros_like(v)
            eps = 1.49e-8 * (1.0 + un) / vn
            Up = U0.copy()
            Up[:, :nm] += eps * v                   # mean flow only (turbulence frozen: loose coupling)
            s.set_conservative(Wp, Up)
            return diag[:, None] * v + (s.to_vector(s.residual(Wp))[:, :nm] - R0[:, :nm]) / eps
        return product

    def _limit(self, U, dU):
        """Scale each cell's update so that the relative change of density and pressure (and,
        with ``local_cfl``, of the velocity over the speed of sound) is at most ``max_update``.
        """
        g = self.sys.gas.gamma
        rho = U[:, 0]
        p = (g - 1) * (U[:, 4] - 0.5 * np.sum(U[:, 1:4] ** 2, 1) / rho)
        Un = U + dU
        rn = np.where(Un[:, 0] > 0, Un[:, 0], rho)
        pn = (g - 1) * (Un[:, 4] - 0.5 * np.sum(Un[:, 1:4] ** 2, 1) / rn)
        r = np.maximum(np.abs(dU[:, 0]) / rho, np.abs(pn - p) / p)
        if self.cfl_factor is not None:
            c = np.sqrt(g * p / rho)
            dv = np.sqrt(np.sum((Un[:, 1:4] / rn[:, None] - U[:, 1:4] / rho[:, None]) ** 2, 1))
            r = np.maximum(r, dv / c)
        f = np.minimum(1.0, self.ctl.max_update / np.maximum(r, 1e-300))
        self._clipped = f < 1.0
        return dU * f[:, None]

    def _update_local_cfl(self):
        """Per-cell CFL factors (``local_cfl``): halve where the last update was clipped by
        :meth:`_limit`, recover by 1.2 elsewhere, within [``local_cfl_floor``, 1].
        """
        if self.cfl_factor is None or self._clipped is None:
            return
        f = self.cfl_factor
        np.multiply(f, np.where(self._clipped, 0.5, 1.2), out=f)
        np.clip(f, self.ctl.local_cfl_floor, 1.0, out=f)
        if self.first_order_cells is not None:
            hit = f <= self.ctl.local_first_order
            new = hit & ~self.first_order_cells
            if new.any():
                new = self.sys.dilate_cells(new, self.ctl.local_first_order_layers) & ~self.first_order_cells
                self.first_order_cells |= new
                kept = self.sys.first_order_mask        # e.g. a case's own first-order region
                self.sys.set_first_order(self.first_order_cells if kept is None else kept | self.first_order_cells)
                log.info("local first order in %d more cells (%d in all)", int(new.sum()),
                         int(self.first_order_cells.sum()))

    def run(self, callback=None):
        """Iterate to convergence; ``callback(solver)`` after each iteration may return True to stop.

        The BLAS runs on as many threads as the residual (``Numerics.threads``, default 1;
        :func:`cfd.solver.threads.blas_threads`).

        Returns
        -------
        SteadyResult
        """
        with blas_threads(getattr(self.sys, "nthreads", 1)):
            return self._run(callback)

    def _run(self, callback):
        if self.W is None:
            self.initialise()
        c = self.ctl
        t0 = time.perf_counter()
        h = self.history
        reason, converged = "max_iterations", False
        forces = {}
        for it in range(c.max_iterations + 1):
            if c.freeze_limiter_after and it >= c.freeze_limiter_after and self.sys.frozen_limiter is None \
                    and self._forces_settled(c.freeze_limiter_tolerance, FREEZE_WINDOW):
                self.freeze_limiter()
            Rv, forces = self._evaluate()
            norms = np.sqrt(np.mean((Rv / self.volume[:, None]) ** 2, axis=0))
            if not np.all(np.isfinite(norms)):
                loc = self._locate_nonfinite(Rv)
                if self._prev is None or self._retries >= c.max_retries:
                    if self._prev is not None:
                        self.W = self._prev
                    raise DivergenceError(f"non-finite residual at iteration {it} in block {loc[0]} cell {loc[1]}; "
                                          f"the last good state is kept", loc[0], loc[1], it, "non-finite residual")
                self._retries += 1
                self.W = self._prev
                self.cfl = max(self.cfl / 10.0, 0.1)
                log.warning("non-finite residual in block %d cell %s; back one step, CFL %.3g", *loc, self.cfl)
                Rv, forces = self._evaluate()
                norms = np.sqrt(np.mean((Rv / self.volume[:, None]) ** 2, axis=0))
            else:
                self._retries = 0
            if self.norm0 is None:
                self.norm0 = norms.copy()
            else:                   # turbulence equations: from their peak (they start from a uniform field)
                self.norm0[5:] = np.maximum(self.norm0[5:], norms[5:])
            h.iteration.append(it)
            h.residuals.append(norms)
            h.cfl.append(self.cfl)
            h.forces.append(forces)
            h.wall_time.append(time.perf_counter() - t0)
            act = self._active()
            drop = float(np.max(norms[act] / self.norm0[act]))
            res_ok = drop <= c.residual_drop
            frc_ok = c.force_tolerance > 0 and self._forces_settled(c.force_tolerance, c.force_window)
            if (c.stop_on == "residual" and res_ok) or (c.stop_on == "forces" and frc_ok) or \
                    (c.stop_on == "either" and (res_ok or frc_ok)):
                converged, reason = True, "residual drop" if res_ok else "forces converged"
                break
            if callback is not None and callback(self):
                reason = "stopped by callback"
                break
            if it == c.max_iterations:
                break
            log.debug("it %d drop %.3e CFL %.3g CL %.6f CD %.6f", it, drop, self.cfl, forces["CL"], forces["CD"])
            self._prev = self.W
            self.step(Rv)
            self.cfl = min(self.cfl * c.cfl_growth, c.cfl_max)
        wall = time.perf_counter() - t0
        log.info("steady: %s after %d iterations, %.1f s, CL %.6f CD %.6f", reason, h.iteration[-1], wall,
                 forces.get("CL", np.nan), forces.get("CD", np.nan))
        return SteadyResult(converged, reason, h.iteration[-1], wall, forces, h)

    def _forces_settled(self, tolerance, window):
        """True when the ranges of CL, CD and Cm over the last ``window`` iterations of the
        history are all at most ``tolerance`` (tolerance 0: True at once).
        """
        if tolerance <= 0:
            return True
        h = self.history.forces
        if len(h) < window:
            return False
        win = h[-window:]
        return all(max(f[k] for f in win) - min(f[k] for f in win) <= tolerance for k in ("CL", "CD", "Cm"))

    def freeze_limiter(self, on=True):
        """Freeze the limiter at the current state (the next residual records its factors),
        or unfreeze it (``on=False``).  No-op for a linear scheme (first order, unlimited).
        """
        from ..numerics.reconstruction import FrozenLimiter, freezable

        on = on and freezable(self.sys.limiter)
        self.sys.frozen_limiter = FrozenLimiter(self.sys.limiter) if on else None
        if on:
            log.info("limiter frozen at iteration %d", len(self.history.iteration))

    def _locate_nonfinite(self, Rv):
        bad = np.flatnonzero(~np.isfinite(Rv).all(axis=1))
        g = int(bad[0])
        b = int(np.searchsorted(self.sys.offsets, g, side="right") - 1)
        cell = np.unravel_index(g - int(self.sys.offsets[b]), self.sys.cell_shapes[b])
        return b, tuple(int(i) for i in cell)

    @property
    def residual_drop(self):
        """Largest ratio of the current to the initial residual norm over the active equations."""
        n = self.history.residuals[-1]
        act = self._active()
        return float(np.max(n[act] / self.norm0[act]))

    def _active(self):
        """Equations that count in the residual drop: the mean-flow ones whose initial
        norm is above 1e-12 of the largest mean-flow norm, and every turbulence one.
        """
        act = self.norm0 > 1e-12 * self.norm0[:5].max()
        act[5:] = True
        return act
