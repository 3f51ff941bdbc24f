"""Dual time stepping: BDF2 in physical time around the steady implicit iteration.

Each physical step n -> n+1 solves, for U = U^{n+1},

    R*(U) = (a1 V^{n+1} U + a0 V^n U^n + am V^{n-1} U^{n-1}) / dt + R(U) = 0,

with BDF2 weights (a1, a0, am) = (3/2, -2, 1/2); the first step (no U^{n-1}) is BDF1,
(1, -1, 0): a documented, first-order start whose error is one local O(dt^2) step.  A step
after one of another size (a run branched from another's checkpoint with a new time step,
``initialise(..., dt_old=...)``) is a variable-step BDF2 step
(:func:`cfd.motion.grid.bdf_weights`), second order like the others.
R is the full spatial residual on the grid at t^{n+1} (its face grid fluxes from swept
volumes, :mod:`cfd.motion.grid`, so the discrete GCL holds).  The pseudo-time iteration
is the steady solver's (:class:`cfd.solver.steady.SteadySolver`): the same residual,
Jacobian, linear solvers and preconditioners, with ``a1 V^{n+1} / dt`` added to the
implicit diagonal (``SteadySolver.time_diagonal``) for the mean flow and the
turbulence equations alike, and a pseudo CFL ``inner_cfl`` (constant, or a ramp from
``inner_cfl_start`` by ``inner_cfl_growth`` per inner iteration, restarted every step).
The limiter is frozen at each step's first inner iterate (``inner_freeze_limiter``:
:class:`cfd.numerics.reconstruction.FrozenLimiter`), so the step's equations are smooth in the
state and the defect-correction iteration converges instead of locking into the limiter's
limit cycle (on the SACCON grids it did not converge otherwise); a one-step lag of the
limiter values only, nothing on a linear scheme.  With ``inner_local_cfl`` the steady
controller's per-cell CFL reduction is on, its factors carried from step to step (and
checkpointed).

Inner convergence per step: the largest residual drop over the equations below
``inner_residual_drop`` (relative to the first inner iteration of the step), or the
change of CL, CD and Cm between two inner iterations below ``inner_force_tolerance``
once the residual drop is at most ``inner_force_after_drop`` (default 0.5: the force test
alone ends a step where the motion is slow, e.g. at the top of a pitch stroke, after a few
inner iterations that have not reduced the residual at all, because the forces move slowly
with the iterate, not because they have converged), or ``inner_iterations`` (the cap).
Each step records the iterations, the final drop and
force change, whether it converged, its CPU time and the factorisations it made.

Factor reuse.  With ``inner_refactor_every = 0`` the linear-solver factors (mean flow and
turbulence) are renewed at the start of every step, so a step is a deterministic function
of (U^n, U^{n-1}, t^n).  With ``inner_refactor_every = m > 0`` one set of factors serves up
to m inner iterations, across physical steps (for a fixed dt the physical-time diagonal
``a1 V / dt`` only changes with the small motion of a step), and is renewed sooner when
GMRES misses its tolerance with it (the operator's own rule).  The factors are renewed at
the first step after :meth:`DualTimeSolver.initialise` and after every checkpoint step of
:meth:`DualTimeSolver.run` (a multiple of ``checkpoint_every``, or the run's last step,
whether or not a file is written), in an uninterrupted run as in a resumed one, so both see
the same factors at every step and a run resumed from a checkpoint still repeats the
uninterrupted run's force history to round-off.

Divergence (non-finite values, negative density or pressure that the inner iteration's
retries cannot cure, or an inner residual growing by ``divergence_growth``) raises
:class:`UnsteadyDivergenceError` naming the step, block and cell; the solver keeps the
state of the last completed step and the checkpoint on disk is that of a good step.

References
----------
V. Venkatakrishnan, Convergence to steady state solutions of the Euler equations on
unstructured grids with limiters, J. Comput. Phys. 118 (1995) 120-130 (limiter freezing).
A. Jameson, Time dependent calculations using multigrid, with applications to unsteady
flows past airfoils and wings, AIAA Paper 91-1596, 1991 (dual time stepping).
J. Blazek, Computational Fluid Dynamics, 3rd ed., 2015, Sec. 6.3 (dual time stepping,
Eq. 6.79-6.84).
Ghoreyshi, thesis (SACCON dynamic derivatives from RANS), Eq. 3.40-3.42 (BDF2 dual time).
"""
from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass

import numpy as np

from ..fields import check_fields
from ..fields import setting as _f
from ..forces import Reference
from ..motion.grid import bdf_weights, volumes
from ..motion.loads import moving_coefficients
from ..motion.settings import InnerIterationSettings, inner_settings
from .steady import DivergenceError, History, SteadyControl, SteadySolver

log = logging.getLogger(__name__)

STEP_KEYS = ("step", "time", "inner_iterations", "inner_drop", "force_change", "inner_converged", "wall_time")
"""The first keys of every step record (then the coefficients and, on a moving grid, the pose)."""


class UnsteadyDivergenceError(DivergenceError):
    """The time-accurate run diverged at physical step ``step`` (plus the fields of
    :class:`cfd.solver.steady.DivergenceError`).
    """

    def __init__(self, msg, step, block=None, cell=None, reason=None):
        super().__init__(msg, block, cell, None, reason)
        self.step = step


@dataclass(frozen=True)
class UnsteadyControl(InnerIterationSettings):
    """Dual-time settings (non-dimensional time: L / V_inf): the physical time step and the
    number of steps, with the inner-iteration fields of
    :class:`cfd.motion.settings.InnerIterationSettings` (declared there once, defaults and
    ranges included), validated on construction.

    Parameters
    ----------
    dt : float
        Physical time step (> 0).
    steps : int
        Physical steps of a run (>= 1).
    """

    dt: float = _f(0.05, lo=0.0, lo_open=True, doc="physical time step [L/V_inf]")
    steps: int = _f(100, lo=1, integer=True, doc="physical steps of a run")

    def __post_init__(self):
        check_fields(self, "unsteady")

    @classmethod
    def from_settings(cls, settings, dt, steps):
        """The control of a settings object with the inner-iteration fields (``[unsteady]``, an
        oscillation) for the physical step ``dt`` and ``steps`` steps.
        """
        return cls(dt=dt, steps=steps, **inner_settings(settings))


class _InnerSolver(SteadySolver):
    """The steady iteration of one physical step: the residual with the physical-time
    source, and the forces of the moving body (:func:`cfd.motion.loads.moving_coefficients`)
    passed through the solver's ``forces_hooks`` like the steady solver's.
    """

    src = None          # (ncells, nvar): (a0 V^n U^n + am V^{n-1} U^{n-1}) / dt
    pose = None
    force_after_drop = np.inf   # the force-change test counts only at a residual drop at most this

    def _forces_settled(self, tolerance, window):
        # the steady controller's force test, counted only once the step's residual has dropped enough
        if self.history.residuals and self.residual_drop > self.force_after_drop:
            return False
        return super()._forces_settled(tolerance, window)

    def _evaluate(self):
        s = self.sys
        R, walls = s.residual(self.W, record=True)
        forces = moving_coefficients(s, walls, self.ref, self.alpha, self.beta, self.pose)
        for hook in self.forces_hooks:
            hook(forces)
        Rv = s.to_vector(R)
        self._spatial = Rv.copy()
        if self.src is not None:
            Rv += self.time_diagonal[:, None] * s.conservative(self.W) + self.src
        return Rv, forces

    def _jacobian_product(self, U0, R0, diag):
        # the finite difference of the spatial residual only: the source's derivative,
        # a1 V / dt, is in diag already
        return super()._jacobian_product(U0, self._spatial, diag)


class DualTimeSolver:
    """Time-accurate solver: physical steps of the steady pseudo-time iteration.

    Parameters
    ----------
    system : FlowSystem
    control : UnsteadyControl
    reference : Reference
        Moment point given in the body at rest (it moves with the body).
    alpha, beta : float
        Free-stream angles [rad] (wind axes of CL, CD, CY).
    moving : cfd.motion.grid.MovingGrid, optional
        The grid motion; None = fixed grid.
    inner : SteadyControl, optional
        Linear-solver settings of the inner iteration (its CFL and stopping fields are
        replaced by those of ``control``).
    forces_hooks : sequence of callable, optional
        Observers of the force coefficients of every inner iteration, as
        :class:`cfd.solver.steady.SteadySolver`'s (e.g. the steady solver's own hooks).
    """

    def __init__(self, system, control=UnsteadyControl(), reference=Reference(), alpha=0.0, beta=0.0, moving=None,
                 inner=SteadyControl(), forces_hooks=()):
        self.sys = system
        self.ctl = control
        self.ref = reference
        self.alpha, self.beta = alpha, beta
        self.moving = moving
        walls = any(bc.is_wall for bc in system.bcs)       # no walls: no forces to converge on
        ic = dataclasses.replace(inner, cfl_start=control.inner_cfl_start or control.inner_cfl,
                                 cfl_max=control.inner_cfl, cfl_growth=control.inner_cfl_growth,
                                 max_iterations=control.inner_iterations, residual_drop=control.inner_residual_drop,
                                 force_tolerance=control.inner_force_tolerance if walls else 0.0, force_window=2,
                                 stop_on="either",
                                 freeze_limiter_after=0, local_cfl=control.inner_local_cfl, local_first_order=0.0)
        if control.inner_refactor_every > 0:
            ic = dataclasses.replace(ic, refactor_every=control.inner_refactor_every)
        self.inner = _InnerSolver(system, ic, reference, alpha, beta, forces_hooks)
        self.inner.force_after_drop = control.inner_force_after_drop
        self.W = None            # W^n (padded primitives)
        self.W_old = None        # W^{n-1} (None before the first step)
        self.time = 0.0
        self.step = 0
        self.dt_old = None       # t^n - t^{n-1} (None: control.dt)
        self.records = []        # dict per completed step
        self.last_inner = None   # History of the last step's inner iterations
        self._renew = True       # fresh linear-solver factors at the next step (start, resume, checkpoint)

    # ------------------------------------------------------------------ start
    def place_grid(self, t):
        """Put the grid at its pose of time t with zero grid fluxes (a steady start)."""
        if self.moving is None:
            return
        nodes = self.moving.nodes(t)
        zero = [[np.zeros(m.S[d].shape[1:]) for d in range(3)] for m in self.sys.metrics]
        self.sys.move(nodes, zero)

    def initialise(self, W, time=0.0, step=0, W_old=None, dt_old=None):
        """Start from padded primitive states W (e.g. a converged steady solution on the
        grid at its pose of ``time``); ``W_old`` the state of the previous step (resume) and
        ``dt_old`` that step's size (None: ``control.dt``; another value, e.g. a run branched
        with a new time step, makes the next step a variable-step BDF2 step,
        :func:`cfd.motion.grid.bdf_weights`).
        """
        self.W = [w.copy() for w in W]
        self.W_old = None if W_old is None else [w.copy() for w in W_old]
        self.time, self.step = float(time), int(step)
        self.dt_old = None if dt_old is None or dt_old == self.ctl.dt else float(dt_old)
        self.sys.fill_ghosts(self.W)
        self._renew = True
        return self

    def _volumes(self, t):
        nodes = self.moving.nodes(t) if self.moving is not None else [np.asarray(b.xyz) for b in self.sys.grid.blocks]
        return self.sys.to_vector([v[None] for v in volumes(nodes)])[:, 0]

    # ------------------------------------------------------------------ steps
    def advance(self):
        """One physical step; returns its record (dict)."""
        s, c = self.sys, self.ctl
        order = 1 if self.W_old is None else c.order
        dt = c.dt
        dt_old = dt if self.dt_old is None else self.dt_old
        a1, a0, am = bdf_weights(order, dt / dt_old)
        t1 = self.time + dt
        times = (self.time - dt_old, self.time, t1)
        pose = None
        if self.moving is not None:
            nodes, vg, uf = self.moving.fluxes(times, dt, order, dt / dt_old)
            s.move(nodes, vg, uf)
            pose = self.moving.pose(t1)
        V1, Vn = self._volumes(t1), self._volumes(self.time)
        src = a0 / dt * Vn[:, None] * s.conservative(self.W)
        if order == 2:
            src += am / dt * self._volumes(times[0])[:, None] * s.conservative(self.W_old)
        inn = self.inner
        inn.src, inn.pose = src, pose
        inn.time_diagonal = a1 / dt * V1
        inn.volume = V1
        inn.history, inn.norm0, inn._prev, inn._retries = History(), None, None, 0
        inn.cfl = c.inner_cfl_start or c.inner_cfl
        if c.inner_freeze_limiter >= 0:
            s.frozen_limiter = None
        if self._renew or c.inner_refactor_every == 0:
            # fresh factors: every step, or at the start and after each checkpoint (deterministic restarts)
            inn.op._lu_age = inn.op.refactor_every
            inn.op._lu = None
            if inn._tplanes is not None:
                inn._tlu_age = inn.ctl.refactor_every
            self._renew = False
        nfac = inn.op.stats["factorisations"]
        inn.initialise([w.copy() for w in self.W])
        if c.inner_freeze_limiter == 0:
            inn.freeze_limiter()
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            res = inn.run(callback=self._watch)
        except DivergenceError as e:
            raise UnsteadyDivergenceError(f"diverged in physical step {self.step + 1} (t = {t1:.6g}): {e}",
                                          self.step + 1, e.block, e.cell, e.reason) from e
        h = inn.history
        drops = [float(np.max(n[inn._active()] / inn.norm0[inn._active()])) for n in h.residuals]
        if not drops[-1] <= c.divergence_growth:            # also when the step stopped on the forces
            try:
                self._watch(inn)
            except DivergenceError as e:
                raise UnsteadyDivergenceError(f"diverged in physical step {self.step + 1} (t = {t1:.6g}): {e}",
                                              self.step + 1, e.block, e.cell, e.reason) from e
        fc = 0.0
        if len(h.forces) > 1:
            fc = max(abs(h.forces[-1][k] - h.forces[-2][k]) for k in ("CL", "CD", "Cm"))
        self.W_old, self.W = self.W, inn.W
        self.time, self.step, self.dt_old = t1, self.step + 1, None
        rec = {"step": self.step, "time": t1, "inner_iterations": res.iterations, "inner_drop": drops[-1],
               "force_change": fc, "inner_converged": bool(res.converged), "wall_time": time.perf_counter() - t0,
               "cpu_time": time.process_time() - c0, "factorisations": inn.op.stats["factorisations"] - nfac,
               **res.forces}
        if pose is not None:
            rec.update(psi_deg=float(np.degrees(pose.euler[0])), theta_deg=float(np.degrees(pose.euler[1])),
                       phi_deg=float(np.degrees(pose.euler[2])), x=float(pose.d[0]), y=float(pose.d[1]),
                       z=float(pose.d[2]))
        self.records.append(rec)
        self.last_inner = h
        log.info("step %d t %.5g: %d inner iterations, drop %.2e, dCF %.1e, CL %.6f Cm %.6f", self.step, t1,
                 res.iterations, drops[-1], fc, res.forces["CL"], res.forces["Cm"])
        return rec

    def _watch(self, inner):
        """Inner-iteration callback: a residual growing by ``divergence_growth`` is divergence."""
        d = inner.residual_drop
        if self.ctl.inner_freeze_limiter > 0 and len(inner.history.iteration) == self.ctl.inner_freeze_limiter:
            inner.freeze_limiter()
        if not d <= self.ctl.divergence_growth:
            from .steady import check_state
            Rv, _ = inner._evaluate()
            g = int(np.argmax(np.abs(Rv / inner.volume[:, None]).max(axis=1)))
            b = int(np.searchsorted(self.sys.offsets, g, side="right") - 1)
            cell = tuple(int(i) for i in np.unravel_index(g - int(self.sys.offsets[b]), self.sys.cell_shapes[b]))
            bad = check_state(self.sys, inner.W)
            raise DivergenceError(f"inner residual grew by {d:.3g} (> {self.ctl.divergence_growth:g}); largest "
                                  f"residual in block {b} cell {cell}" + (f"; {bad[2]}" if bad else ""), b, cell,
                                  None, "residual growth")
        return False

    def run(self, steps=None, callback=None, checkpoint=None, checkpoint_every=1, provenance=""):
        """Advance to step ``control.steps`` (counted from 0, so a resumed run does the
        remaining ones), or ``steps`` more steps.

        Parameters
        ----------
        callback : callable, optional
            ``callback(solver, record)`` after each step; True stops the run.
        checkpoint : path, optional
            Checkpoint file (:mod:`cfd.io.checkpoint`) written every
            ``checkpoint_every`` steps and after the last one; on divergence the file
            keeps the last good checkpoint.
        checkpoint_every : int
            Steps between checkpoints; with ``inner_refactor_every > 0`` the linear-solver
            factors are renewed after each checkpoint step (see the module notes), so an
            uninterrupted run and a resumed one must use the same value.
        """
        from ..io.checkpoint import write_checkpoint
        n = (self.ctl.steps - self.step) if steps is None else int(steps)
        for k in range(max(0, n)):
            rec = self.advance()
            stop = callback is not None and callback(self, rec)
            if self.step % checkpoint_every == 0 or stop or k == n - 1:
                if checkpoint is not None:
                    write_checkpoint(checkpoint, self, provenance)
                self._renew = True          # with or without a file: as a run resumed from here will
            if stop:
                break
        return self.records

    def history_arrays(self):
        """Records as arrays: {key: (nsteps,)} (keys of the first record)."""
        if not self.records:
            return {}
        return {k: np.asarray([r[k] for r in self.records]) for k in self.records[0]}
