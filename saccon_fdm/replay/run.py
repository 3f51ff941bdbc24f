"""Replay a planned manoeuvre through the time-accurate RANS solver.

One replay (thesis App. B): read and check the plan (:func:`saccon_fdm.replay.plan_input.read_plan`),
choose the span (half only for a plan checked symmetric), map it to the model
(:class:`saccon_fdm.replay.scale.ModelScale`), build the grid motion
(:func:`saccon_fdm.replay.kinematics.replay_motion`, ``full`` or ``thesis``) and the aileron
deformation, choose the time step (at most ``max_attitude_step_deg`` per step), compute the
converged steady solution on the grid posed at the initial state (written to
``DIR/steady_restart.npz``; a rerun reads it) and advance by BDF2 dual time stepping
(:class:`cfd.solver.dual_time.DualTimeSolver`), checkpointed every ``checkpoint_every`` steps
in ``DIR/replay.npz``: a killed replay rerun with the same command continues from its last
checkpoint and gives the same history as an uninterrupted one (every physical step is a
deterministic function of the two previous states).  The checkpoints at chosen instants are kept
(``keep_checkpoints_s``) and a freeze run starts from the main replay's latest checkpoint before
its freeze instant (``freeze_from``; :mod:`saccon_fdm.replay.checkpoints`).

Outputs in ``DIR``: ``history.csv`` (the solver's records: inner iterations, coefficients in
the axes of the CFD frame, pose), ``replay.csv`` (:data:`REPLAY_COLUMNS`: full-scale time,
the relative wind and rates of each step, and the six coefficients in the wind axes of the
instantaneous relative wind, moments about the CG, normalised by the instantaneous dynamic
pressure, as the tables give them), ``snapshots.npz`` (wall Cp and the flow state at the
requested instants) and ``replay.json`` (summary and provenance).
"""
from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from cfd.motion.settings import InnerIterationSettings
from saccon_fdm.replay.kinematics import KINEMATICS, relative_wind, replay_motion, time_step
from saccon_fdm.replay.plan_input import read_plan, symmetry
from saccon_fdm.replay.scale import ModelScale

__all__ = ["ReplaySettings", "REPLAY_COLUMNS", "run_replay", "replay_rows", "build_replay"]

log = logging.getLogger(__name__)

REPLAY_COLUMNS = ("step", "tau", "t_s", "V_ratio", "alpha_deg", "beta_deg", "p_hat", "q_hat", "r_hat",
                  "delta_ail_deg", "CL", "CD", "CY", "Cl", "Cm", "Cn", "inner_iterations", "inner_converged")
"""Columns of ``replay.csv`` (coefficients about the CG in the instantaneous wind axes)."""


@dataclass(frozen=True)
class ReplaySettings(InnerIterationSettings):
    """One replay (validated on construction; times are full-scale seconds).

    The inner (pseudo-time) iteration of each physical step takes the fields and defaults of
    :class:`cfd.motion.settings.InnerIterationSettings`, as the ``[unsteady]`` section and the
    forced oscillations do.

    Parameters
    ----------
    name : str
        Manoeuvre of the plan.
    level : str
        Grid level (``tiny`` for tests, ``coarse``, ...).
    kinematics : {"full", "thesis"}
    span : {"auto", "half", "full"}
        ``auto``: half for a symmetric plan, else full; ``half`` is refused for a plan that is not.
    start_s, end_s : float
        Replayed interval of the plan [s] (end_s 0: the plan's end).
    max_attitude_step_deg : float
        Largest attitude change per physical step (thesis: 1 deg).
    min_steps : int
        At least this many steps over the interval.
    steady_iterations : int
        Cap of the steady start.
    checkpoint_every : int
        Steps between checkpoints.
    reynolds : float
        Reynolds number on the model c_ref (the tables').
    model : str
        Turbulence model.
    freeze_at_s : float or None
        Freeze the state at this plan time and continue ``settle_s`` seconds (the freeze run).
    settle_s : float
        Time after the freeze [s].
    keep_checkpoints_s : tuple of float
        Plan times [s]: the replay keeps, in ``DIR/checkpoints/step_NNNNN.npz``, the checkpoint of the
        last step at or before each (the starts of later freeze runs).
    freeze_from : str
        Folder of the main replay (same plan, settings and time step): the freeze run starts from
        the latest of its checkpoints (``replay.npz``, ``checkpoints/*.npz``) at or before the freeze
        instant instead of recomputing the replay from the steady start; "" = from the steady start.
    snapshots_s : tuple of float
        Plan times whose wall Cp and flow state are kept.
    """

    name: str = "pull-up"
    level: str = "coarse"
    kinematics: str = setting("full", choices=tuple(KINEMATICS))
    span: str = setting("auto", choices=("auto", "half", "full"))
    start_s: float = setting(0.0, lo=0.0, doc="start of the replayed interval [s]")
    end_s: float = setting(0.0, lo=0.0, doc="end of the replayed interval [s]; 0 = the plan's end")
    max_attitude_step_deg: float = setting(1.0, lo=0.0, lo_open=True, doc="attitude change per step [deg]")
    min_steps: int = setting(1, lo=1, integer=True)
    steady_iterations: int = setting(400, lo=0, integer=True, doc="cap of the steady start")
    checkpoint_every: int = setting(5, lo=1, integer=True)
    reynolds: float = setting(1.6e6, lo=0.0, lo_open=True)
    model: str = "bsl"
    freeze_at_s: float | None = setting(None, lo=0.0, doc="None: no freeze run")
    settle_s: float = setting(1.0, lo=0.0, doc="time after the freeze [s]")
    snapshots_s: tuple = field(default_factory=tuple)
    keep_checkpoints_s: tuple = field(default_factory=tuple)
    freeze_from: str = ""

    def __post_init__(self):
        check_fields(self, "ReplaySettings")
        if self.end_s and self.end_s <= self.start_s:
            raise SettingsError(f"ReplaySettings.end_s = {self.end_s!r}: must be > start_s = {self.start_s!r} "
                                "(or 0: the plan's end)")
        if self.freeze_at_s is not None and not self.freeze_at_s >= self.start_s:
            raise SettingsError(f"ReplaySettings.freeze_at_s = {self.freeze_at_s!r}: must be >= start_s = "
                                f"{self.start_s!r}")
        if self.freeze_from and self.freeze_at_s is None:
            raise SettingsError(f"ReplaySettings.freeze_from = {self.freeze_from!r}: only for a freeze run "
                                "(give freeze_at_s)")
        if any(not t >= self.start_s for t in self.keep_checkpoints_s):
            raise SettingsError(f"ReplaySettings.keep_checkpoints_s = {self.keep_checkpoints_s!r}: every time "
                                f"must be >= start_s = {self.start_s!r}")


@dataclass
class Replay:
    """A replay set up and ready to run (:func:`build_replay`); nothing solved yet."""

    settings: ReplaySettings
    plan: object
    span: str
    symmetry: dict
    scale: ModelScale
    motion: object
    delta_ail: object           # callable: CFD time -> aileron [rad]
    interval: tuple
    dt: float
    steps: int
    max_rate: float
    steady: object = None       # SacconSteadySolver (after build_solver)
    solver: object = None       # DualTimeSolver

    def plan_time(self, tau):
        """Plan time [s] of a CFD time (clamped to the plan)."""
        return min(self.interval[0] + self.scale.full_time(tau), self.plan_end)

    @property
    def plan_end(self) -> float:
        """Last plan time [s]."""
        return float(self.plan.time[-1])


def build_replay(settings: ReplaySettings, plan_dir, tables=None, plan=None) -> Replay:
    """Check the plan and set up the motion, scale and time step (no CFD object built).

    ``plan``: a :class:`~saccon_fdm.replay.plan_input.ReplayPlan` read before from ``plan_dir``
    (reused instead of reading it again).
    """
    from saccon_fdm.replay.motion import Frozen

    s = settings
    rp = plan if plan is not None else read_plan(plan_dir, s.name, tables)
    sym = symmetry(rp)
    span = ("half" if sym["symmetric"] else "full") if s.span == "auto" else s.span
    if span == "half" and not sym["symmetric"]:
        bad = {k: v for k, v in sym.items() if k != "symmetric"}
        raise ValueError(f"span = 'half': plan {rp.name!r} is not symmetric (largest lateral values {bad}); "
                         "use span 'full' or 'auto'")
    end = s.end_s or float(rp.time[-1])
    if not rp.time[0] - 1e-9 <= s.start_s < end <= rp.time[-1] + 1e-9:
        raise ValueError(f"start_s, end_s = {s.start_s}, {end}: must lie within the plan "
                         f"[{rp.time[0]}, {rp.time[-1]}] s")
    freeze = s.freeze_at_s
    if freeze is not None and not s.start_s <= freeze <= end:
        raise ValueError(f"freeze_at_s = {freeze!r}: must lie within [start_s, end_s] = [{s.start_s}, {end}]")
    sp = rp.spline()
    scale = ModelScale(float(sp.value("V", s.start_s)), float(-sp.value("z", s.start_s)), s.reynolds)
    motion = replay_motion(rp, scale, s.kinematics, span == "half", (s.start_s, end))
    duration = scale.cfd_time(end - s.start_s)
    stop_s = end if freeze is None else freeze
    dt, steps, wmax = time_step(motion, duration, s.max_attitude_step_deg, min_steps=s.min_steps)
    if freeze is not None:                      # the main replay's steps up to the freeze, then the settling
        tau_f = scale.cfd_time(freeze - s.start_s)
        motion = Frozen(motion, tau_f)
        steps = int(math.ceil(tau_f / dt - 1e-9)) + int(math.ceil(scale.cfd_time(s.settle_s) / dt - 1e-9))
    half = span == "half"
    start = s.start_s
    t_ail = (lambda tau: 0.0) if half else \
        (lambda tau: float(sp.value("delta_ail", min(start + scale.full_time(min(tau, motion.t1)), stop_s))))
    return Replay(s, rp, span, sym, scale, motion, t_ail, (s.start_s, end), dt, steps, wmax)


def replay_rows(replay: Replay, records) -> list:
    """Rows of :data:`REPLAY_COLUMNS` from the solver's step records (module docstring)."""
    from saccon_fdm.conventions.axes import body_forces_to_wind
    from saccon_fdm.rans.case import B_REF, C_REF

    rows = []
    half = replay.span == "half"
    for r in records:
        p = replay.motion.pose(float(r["time"]))
        v, a, b = relative_wind(p)
        pr, qr, rr = p.body_rates
        k = 1.0 / (v * v)                                   # free-stream -> instantaneous dynamic pressure
        cl, cd, cy = body_forces_to_wind(r["CX"], r["CY_b"], r["CZ"], a, b)
        row = {"step": int(r["step"]), "tau": float(r["time"]), "t_s": replay.plan_time(float(r["time"])),
               "V_ratio": v, "alpha_deg": math.degrees(a), "beta_deg": math.degrees(b),
               "p_hat": pr * B_REF / (2 * v), "q_hat": qr * C_REF / (2 * v), "r_hat": rr * B_REF / (2 * v),
               "delta_ail_deg": math.degrees(replay.delta_ail(float(r["time"]))),
               "CL": cl * k, "CD": cd * k, "CY": 0.0 if half else cy * k, "Cl": 0.0 if half else r["Cl"] * k,
               "Cm": r["Cm"] * k, "Cn": 0.0 if half else r["Cn"] * k,
               "inner_iterations": int(r["inner_iterations"]), "inner_converged": bool(r["inner_converged"])}
        rows.append(row)
    return rows


def build_solver(replay: Replay):
    """The steady SACCON solver (free stream along +x) and the dual-time solver on the moving grid."""
    from cfd.forces import Reference
    from cfd.motion.grid import MovingGrid
    from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
    from saccon_fdm.oscillation.run import inner_control
    from saccon_fdm.rans.case import saccon_control, saccon_solver
    from saccon_fdm.replay.deflection import AileronDeformation

    s = replay.settings
    config = replay.plan.tables.configuration
    steady = saccon_solver(config, s.level, replay.span, 0.0, 0.0, replay.scale.mach, s.reynolds, s.model,
                           control=saccon_control(max_iterations=s.steady_iterations))
    ref = Reference(steady.ref.area, steady.ref.length, steady.ref.span, tuple(replay.motion.pivot))
    ail = np.array([replay.delta_ail(t) for t in np.linspace(0.0, replay.dt * replay.steps, 50)])
    deform = None if replay.span == "half" or not np.any(ail != 0.0) else \
        AileronDeformation(steady.grid, replay.delta_ail)
    ctl = UnsteadyControl.from_settings(s, replay.dt, replay.steps)
    inner = inner_control()
    solver = DualTimeSolver(steady.sys, ctl, ref, 0.0, 0.0, MovingGrid(steady.grid.grid, replay.motion, deform),
                            inner)
    replay.steady, replay.solver = steady, solver
    return steady, solver


def _steady_start(replay: Replay, out: Path, prov: str):
    """The steady solution on the grid posed at CFD time 0 (read from ``steady_restart.npz`` when present)."""
    from cfd.io import restart as rst

    steady, solver = replay.steady, replay.solver
    system = steady.sys
    solver.place_grid(0.0)
    steady.volume = system.to_vector([m.volume[None] for m in system.metrics])[:, 0]
    sr = out / "steady_restart.npz"
    if sr.exists():
        W = system.new_state()
        rst.load_into(system, W, rst.read_restart(sr))
        return W, None
    res = steady.run()
    rst.write_restart(sr, system, steady.W, prov, steady.history.iteration[-1] if steady.history.iteration else 0,
                      steady.cfl, steady.history)
    return steady.W, res


def _snapshot_due(replay: Replay, rec, dt) -> list:
    t = float(rec["time"])
    return [ts for ts in replay.settings.snapshots_s
            if abs(replay.scale.cfd_time(ts - replay.interval[0]) - t) <= 0.5 * dt + 1e-12]


def run_replay(settings: ReplaySettings, plan_dir, out_dir, tables=None, callback=None,
               replay: Replay | None = None) -> dict:
    """Run (or continue) a replay; returns the summary (also ``replay.json``).

    Parameters
    ----------
    settings : ReplaySettings
    plan_dir : str or Path
        The plan's folder.
    out_dir : str or Path
        The replay's folder (a rerun continues from its checkpoint).
    tables : AeroTableModel, optional
        The tables of the plan (default: the embedded set).
    callback : callable, optional
        ``callback(solver, record)`` after each step; True stops the run (after its checkpoint).
    replay : Replay, optional
        The set-up of :func:`build_replay` for these settings and plan (built when None).
    """
    from cfd.io.checkpoint import resume
    from cfd.unsteady.history import write_history
    from saccon_fdm.provenance import code_version
    from saccon_fdm.replay.checkpoints import freeze_start, resume_frozen, run_keeping
    from saccon_fdm.replay.snapshots import write_snapshot

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    replay = replay if replay is not None else build_replay(settings, plan_dir, tables)
    build_solver(replay)
    solver = replay.solver
    info = {"replay": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(settings).items()},
            "plan": replay.plan.path, "span": replay.span, "scale": replay.scale.as_dict(), "dt": replay.dt,
            "steps": replay.steps, "max_rate_per_step_deg": math.degrees(replay.max_rate * replay.dt),
            "code_version": code_version()}
    prov = json.dumps(info)
    ck = out / "replay.npz"
    steady_res = None
    start_ck = None if ck.exists() or not settings.freeze_from else freeze_start(replay, settings.freeze_from)
    if ck.exists():
        resume(solver, ck)
    elif start_ck is not None:
        resume_frozen(solver, start_ck)
        info["freeze_start_checkpoint"] = str(start_ck)
        prov = json.dumps(info)
    else:
        W, steady_res = _steady_start(replay, out, prov)
        replay.steady.sys.frozen_limiter = None          # the limiter follows the flow in time
        solver.initialise(W)

    def step_done(sol, rec):
        for ts in _snapshot_due(replay, rec, replay.dt):
            write_snapshot(out / "snapshots.npz", f"replay_t{ts:g}", sol.sys, sol.W, replay, float(rec["time"]))
        return callback is not None and callback(sol, rec)

    try:
        run_keeping(replay, out, step_done, ck, prov)
    finally:
        if solver.records:
            write_history(out / "history.csv", solver.records, prov)
            rows = replay_rows(replay, solver.records)
            write_history(out / "replay.csv", [{k: r[k] for k in REPLAY_COLUMNS} for r in rows], prov)
    it = np.array([r["inner_iterations"] for r in solver.records]) if solver.records else np.zeros(1)
    wall = np.array([r["wall_time"] for r in solver.records]) if solver.records else np.zeros(1)
    summary = {**info, "name": replay.plan.name, "steps_done": int(solver.step),
               "complete": solver.step >= replay.steps,
               "mean_inner_iterations": float(it.mean()), "mean_step_wall_s": float(wall.mean()),
               "inner_converged_fraction": float(np.mean([r["inner_converged"] for r in solver.records]))
               if solver.records else 0.0,
               "symmetry": replay.symmetry, "cells": int(solver.sys.ncells),
               "steady_start": None if steady_res is None else {"converged": bool(steady_res.converged),
                                                                "iterations": int(steady_res.iterations)},
               "wall_time_s": time.perf_counter() - t0}
    (out / "replay.json").write_text(json.dumps(summary, indent=1, default=float))
    return summary
