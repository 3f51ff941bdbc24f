"""One steady RANS sample of the SACCON, checkpointed: the unit of work of the RANS source.

:func:`run_sample` builds the case with :func:`saccon_fdm.rans.case.saccon_solver`, runs it and
returns a :class:`RansOutcome`: the six full-aircraft coefficients, the pressure/friction split
of lift and drag, the convergence measures and the wall time.  It never raises for a flow that
does not converge: a sample that stops at its iteration limit keeps the forces it reached
(``converged = False``, ``reason = "max_iterations"``); a diverged one
(:class:`cfd.solver.steady.DivergenceError`) has NaN coefficients and ``reason = "diverged:
..."``.

Span
----
:func:`span_for` picks the half-span grid (symmetry plane) when the flow is symmetric, i.e.
beta = 0 and delta_ail = 0, and the full-span grid otherwise; the aileron deflection is put in
the full-span grid by the TFI deformation of :mod:`saccon_fdm.grids.deform`.

Checkpoints
-----------
With ``checkpoint`` (a path) the running sample writes its state there every
``checkpoint_every`` iterations (a :mod:`cfd.io.restart` file with the CFL number and the
iteration reached).  If the file exists when the sample starts, the sample continues from it:
the state and CFL are restored and the iteration limit is reduced by the iterations already
done, so a killed and resumed sample makes as many iterations as one that ran through.  The
residual drop is then measured from the resumed state's first residual (a stricter criterion).
The checkpoint is removed when the sample finishes.  A checkpoint whose settings differ from
the sample's is ignored (logged).
"""
from __future__ import annotations

import dataclasses
import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["RansOutcome", "SPLIT_KEYS", "span_for", "run_sample", "checkpoint_name"]

log = logging.getLogger(__name__)

SPLIT_KEYS = ("CL_p", "CL_v", "CD_p", "CD_v")
"""Pressure (``_p``) and friction (``_v``) parts of lift and drag reported by the solver."""


@dataclass
class RansOutcome:
    """What one RANS sample produced.

    Attributes
    ----------
    coefficients : dict
        CL, CD, CY (wind axes), Cl, Cm, Cn (body axes, MRP) [-]; NaN after a divergence.
    split : dict
        :data:`SPLIT_KEYS` [-] (NaN after a divergence).
    converged : bool
    reason : str
        The solver's stop reason (``"forces converged"``, ``"residual drop"``,
        ``"max_iterations"``) or ``"diverged: ..."``.
    iterations : int
        Iterations made, those before a resumed checkpoint included.
    residual_drop : float
        Largest over the equations of the final over the initial residual norm [-].
    wall_time_s : float
        Wall time of this call [s] (the build of the case included).
    span : str
        ``"half"`` or ``"full"``.
    resumed_from : int or None
        Iteration of the checkpoint this run continued from.
    """

    coefficients: dict
    split: dict
    converged: bool
    reason: str
    iterations: int
    residual_drop: float
    wall_time_s: float
    span: str
    resumed_from: int | None = None
    extra: dict = field(default_factory=dict)

    def convergence(self) -> dict:
        """The convergence record of the sample store (JSON-serialisable)."""
        return {"converged": bool(self.converged), "reason": self.reason, "iterations": int(self.iterations),
                "residual_drop": None if not math.isfinite(self.residual_drop) else float(self.residual_drop),
                "span": self.span, "resumed_from": self.resumed_from,
                **{k: (None if not math.isfinite(v) else float(v)) for k, v in self.split.items()}}


def span_for(beta_deg: float, delta_ail_deg: float) -> str:
    """``"half"`` for a symmetric flow (beta = delta_ail = 0), else ``"full"``."""
    return "half" if beta_deg == 0.0 and delta_ail_deg == 0.0 else "full"


def checkpoint_name(config: str, level: str, model: str, mach: float, alpha_deg: float, beta_deg: float,
                    delta_ail_deg: float, reynolds: float) -> str:
    """File name of a sample's checkpoint, unique per case (9 significant digits)."""
    return (f"{config}_{level}_{model}_M{mach:.9g}_a{alpha_deg:.9g}_b{beta_deg:.9g}_d{delta_ail_deg:.9g}"
            f"_Re{reynolds:.6g}.npz")


def _settings_toml(args: dict) -> str:
    import tomli_w

    return tomli_w.dumps({"saccon_fdm": {"rans_sample": {k: v for k, v in args.items() if v is not None}}})


def _resume(solver, path: Path, toml: str):
    """Load the checkpoint into the solver; its iteration, or None if it does not apply."""
    from cfd.io.restart import load_into, read_restart

    try:
        rst = read_restart(path)
    except (OSError, ValueError, KeyError) as e:
        log.warning("checkpoint %s unreadable (%s): starting afresh", path, e)
        return None
    if rst["settings_toml"] != toml:
        log.warning("checkpoint %s belongs to other settings: starting afresh", path)
        return None
    solver.initialise()
    try:
        load_into(solver.sys, solver.W, rst)
    except ValueError as e:
        log.warning("checkpoint %s does not fit the case (%s): starting afresh", path, e)
        solver.initialise()
        return None
    if rst["cfl"] > 0:
        solver.cfl = rst["cfl"]
    return int(rst["iteration"])


def run_sample(*, config: str = "sle", level: str = "coarse", model: str = "bsl", mach: float = 0.17,
               alpha_deg: float = 10.0, beta_deg: float = 0.0, delta_ail_deg: float = 0.0, reynolds: float = 1.6e6,
               control=None, checkpoint: str | Path | None = None, checkpoint_every: int = 25, threads: int = 1,
               callback=None, initial_state: str | Path | None = None, on_finish=None) -> RansOutcome:
    """Run one steady RANS case of the SACCON and return its outcome (see the module docstring).

    Parameters
    ----------
    config, level, model, mach, reynolds
        See :class:`saccon_fdm.rans.case.RansSettings` (Reynolds number on c_ref).
    alpha_deg, beta_deg, delta_ail_deg : float
        Flow angles and antisymmetric aileron deflection [deg].
    control : SteadyControl, optional
        Default :func:`saccon_fdm.rans.case.saccon_control`.
    checkpoint : path, optional
        Checkpoint file of this sample (written every ``checkpoint_every`` iterations, resumed
        from when present, removed at the end).
    checkpoint_every : int
        Iterations between checkpoints (> 0).
    threads : int
        ``Numerics.threads`` of the solver.
    callback : callable, optional
        ``callback(solver)`` after every iteration (progress); True stops the sample.
    initial_state : path, optional
        A :mod:`cfd.io.restart` file (of a neighbouring case: a warm start) whose state starts
        the sample when no checkpoint of its own applies; ignored (logged) when its shapes
        differ.  The CFL number starts afresh.
    on_finish : callable, optional
        ``on_finish(solver)`` after a run that did not diverge (the converged or last state:
        flow-field pictures, the state of the next warm start).

    Returns
    -------
    RansOutcome
    """
    from cfd.io.restart import write_restart
    from cfd.solver.steady import DivergenceError
    from saccon_fdm.rans.case import saccon_control, saccon_solver

    if isinstance(checkpoint_every, bool) or not isinstance(checkpoint_every, int) or checkpoint_every < 1:
        raise ValueError(f"checkpoint_every = {checkpoint_every!r}: must be an integer >= 1")
    t0 = time.perf_counter()
    span = span_for(beta_deg, delta_ail_deg)
    control = control or saccon_control()
    args = dict(config=config, level=str(level), span=span, alpha_deg=float(alpha_deg), beta_deg=float(beta_deg),
                mach=float(mach), reynolds=float(reynolds), model=model, delta_ail_deg=float(delta_ail_deg))
    solver = saccon_solver(**args, control=control, threads=threads)
    toml = _settings_toml(args)
    done_before = None
    path = Path(checkpoint) if checkpoint is not None else None
    if path is not None and path.exists():
        done_before = _resume(solver, path, toml)
        if done_before is not None:
            left = max(1, control.max_iterations - (done_before + 1))
            solver.ctl = dataclasses.replace(solver.ctl, max_iterations=left)
            log.info("RANS sample %s: continued from the checkpoint at iteration %d", path.name, done_before)
    if done_before is None and initial_state is not None:
        _warm(solver, Path(initial_state))

    def step(s):
        n = len(s.history.iteration)
        if path is not None and n % checkpoint_every == 0:
            path.parent.mkdir(parents=True, exist_ok=True)
            offset = 0 if done_before is None else done_before + 1
            write_restart(path, s.sys, s.W, toml, offset + n - 1, s.cfl, s.history)
        return callback(s) if callback is not None else False

    offset = 0 if done_before is None else done_before + 1
    try:
        result = solver.run(step)
    except DivergenceError as e:
        log.warning("RANS sample diverged: %s", e)
        nan = {c: math.nan for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")}
        out = RansOutcome(nan, {k: math.nan for k in SPLIT_KEYS}, False, f"diverged: {e.reason or e}",
                          offset + int(e.iteration or 0), _drop(solver), time.perf_counter() - t0, span, done_before)
    else:
        f = result.forces
        out = RansOutcome({c: float(f[c]) for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")},
                          {k: float(f.get(k, math.nan)) for k in SPLIT_KEYS}, bool(result.converged),
                          str(result.reason), offset + int(result.iterations), _drop(solver),
                          time.perf_counter() - t0, span, done_before)
        if on_finish is not None:
            on_finish(solver)
    if path is not None and out.reason != "stopped by callback":
        path.unlink(missing_ok=True)
    return out


def _warm(solver, path: Path) -> bool:
    """Start ``solver`` from the state of the restart file ``path``; False (logged) if it does not fit."""
    from cfd.io.restart import load_into, read_restart

    solver.initialise()
    try:
        load_into(solver.sys, solver.W, read_restart(path))
    except (OSError, ValueError, KeyError) as e:
        log.warning("warm start from %s skipped: %s", path, e)
        solver.initialise()
        return False
    log.info("RANS sample: warm start from %s", path.name)
    return True


def _drop(solver) -> float:
    try:
        return float(solver.residual_drop)
    except (AttributeError, TypeError, IndexError, ValueError):
        return float(np.nan)
