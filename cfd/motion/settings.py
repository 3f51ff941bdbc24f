"""Case-file sections of time-accurate runs: ``[unsteady]`` and ``[motion]``.

Both are optional: a case file without ``[unsteady]`` is a steady case.  They are
validated like the other sections (:func:`cfd.settings.from_dict`): unknown keys and bad
values raise :class:`cfd.settings.SettingsError` naming the field, the value and what is
allowed.  Times are non-dimensional (L / V_inf, V_inf = 1, L the grid unit); a frequency
in Hz is turned into ``k`` or ``omega`` by the caller, who knows V_inf and L.

Example::

    [unsteady]
    steps_per_period = 64
    periods = 3
    inner_iterations = 20
    inner_residual_drop = 1e-3
    inner_force_tolerance = 1e-5
    steady_restart = "naca_restart.npz"     # or "" : the steady start is computed first

    [motion]
    type = "pitch"
    amplitude_deg = 1.0
    k = 0.1
    pivot = [0.25, 0.0, 0.0]
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..fields import check_fields
from ..fields import setting as _f
from .rigid import MOTIONS


@dataclass(frozen=True)
class InnerIterationSettings:
    """The pseudo-time (inner) iteration of every physical step of dual time stepping.

    The one declaration of these fields: :class:`cfd.solver.dual_time.UnsteadyControl`, the
    ``[unsteady]`` section (:class:`UnsteadySettings`) and the SACCON forced oscillations
    (:class:`saccon_fdm.oscillation.run.OscillationSettings`) inherit them, defaults included.
    """

    inner_iterations: int = _f(20, lo=1, integer=True, doc="cap of pseudo-time iterations per step")
    inner_residual_drop: float = _f(1e-3, lo=0.0, lo_open=True, hi=1.0,
                                    doc="residual drop of a converged step (from its first inner iteration)")
    inner_force_tolerance: float = _f(1e-5, lo=0.0, doc="change of CL, CD, Cm between inner iterations; 0 = off")
    inner_force_after_drop: float = _f(0.5, lo=0.0, lo_open=True,
                                       doc="the force-change test counts only once the step's residual drop is at "
                                           "most this (a value >= divergence_growth: the force test alone)")
    inner_cfl: float = _f(1e3, lo=0.0, lo_open=True, doc="pseudo-time CFL number (the largest, with a ramp)")
    inner_cfl_start: float = _f(0.0, lo=0.0, doc="pseudo CFL of each step's first inner iteration; 0 = inner_cfl")
    inner_cfl_growth: float = _f(1.0, lo=1.0, doc="growth of the pseudo CFL per inner iteration")
    inner_local_cfl: bool = _f(True, choices=(True, False),
                               doc="per-cell CFL reduction where an update is clipped, kept from step to step")
    inner_freeze_limiter: int = _f(0, lo=-1, integer=True,
                                   doc="freeze the limiter after this many inner iterations of each step "
                                       "(0 = at its first one); -1 = never")
    inner_refactor_every: int = _f(0, lo=0, integer=True,
                                   doc="inner iterations one set of linear-solver factors serves, across physical "
                                       "steps (renewed sooner when GMRES misses its tolerance, and at the first "
                                       "step after every checkpoint); 0 = fresh factors at every step")
    order: int = _f(2, choices=(1, 2), doc="BDF order (the first step is BDF1)")
    divergence_growth: float = _f(1e4, lo=1.0, lo_open=True,
                                  doc="inner residual growth over a step's first inner iteration that stops the run")


INNER_FIELDS = tuple(f.name for f in dataclasses.fields(InnerIterationSettings))
"""Names of the inner-iteration fields (copied between the settings classes by :func:`inner_settings`)."""


def inner_settings(obj) -> dict:
    """The inner-iteration fields of any settings object that has them, as keywords."""
    return {name: getattr(obj, name) for name in INNER_FIELDS}


@dataclass(frozen=True)
class UnsteadySettings(InnerIterationSettings):
    """Dual time stepping: physical time step, number of steps and the inner iterations (``[unsteady]``)."""

    dt: float = _f(0.0, lo=0.0, doc="physical time step [L/V_inf]; 0 = the motion's period / steps_per_period")
    steps: int = _f(0, lo=0, integer=True, doc="physical steps; 0 = periods * steps_per_period")
    steps_per_period: int = _f(64, lo=4, integer=True)
    periods: float = _f(3.0, lo=0.0, lo_open=True)
    checkpoint_every: int = _f(10, lo=1, integer=True, doc="steps between checkpoints")
    steady_restart: str = _f("", doc="steady restart file to start from ('' = compute the steady start first)")

    def __post_init__(self):
        check_fields(self, "unsteady")


@dataclass(frozen=True)
class MotionSettings:
    """Prescribed grid motion (``[motion]``): type, mean angle, amplitude and frequency."""

    type: str = _f("pitch", choices=tuple(sorted(MOTIONS)))
    mean_deg: float = _f(0.0, lo=-90.0, hi=90.0)
    amplitude_deg: float = _f(1.0, lo=0.0, hi=45.0)
    amplitude: float = _f(0.0, doc="plunge amplitude [L]")
    k: float = _f(0.0, lo=0.0, doc="reduced frequency omega c_ref / (2 V_inf); 0 = give omega")
    omega: float = _f(0.0, lo=0.0, doc="angular frequency [V_inf / L]; 0 = give k")
    c_ref: float = _f(1.0, lo=0.0, lo_open=True, doc="reference length of k [L]")
    phase_deg: float = _f(0.0)
    pivot: tuple = _f((0.0, 0.0, 0.0), doc="centre of rotation [L]")
    velocity: tuple = _f((0.0, 0.0, 0.0), doc="translation velocity [V_inf]")
    table: str = _f("", doc="trajectory: CSV file with columns t, x, y, z, psi_deg, theta_deg, phi_deg")


def make_motion_from_settings(m: MotionSettings, base_dir="."):
    """The motion object of a ``[motion]`` section."""
    from pathlib import Path

    import numpy as np

    from ..fields import SettingsError
    from . import make_motion
    if len(m.pivot) != 3:
        raise SettingsError(f"motion.pivot = {m.pivot!r}: must have 3 numbers")
    try:
        if m.type in ("pitch", "roll", "yaw", "plunge"):
            if (m.k > 0) == (m.omega > 0):
                raise SettingsError(f"motion.k = {m.k!r}, motion.omega = {m.omega!r}: give exactly one of them (> 0)")
            fr = {"k": m.k} if m.k > 0 else {"omega": m.omega}
            if m.type == "plunge":
                return make_motion("plunge", amplitude=m.amplitude, c_ref=m.c_ref, phase_deg=m.phase_deg,
                                   pivot=m.pivot, **fr)
            return make_motion(m.type, amplitude_deg=m.amplitude_deg, mean_deg=m.mean_deg, c_ref=m.c_ref,
                               phase_deg=m.phase_deg, pivot=m.pivot, **fr)
        if m.type == "translation":
            return make_motion("translation", velocity=m.velocity, pivot=m.pivot)
        if not m.table:
            raise SettingsError("motion.table = '': type 'trajectory' needs a CSV time table")
        a = np.loadtxt(Path(base_dir) / m.table, delimiter=",", comments="#", ndmin=2)
        if a.shape[1] != 7:
            raise SettingsError(f"motion.table = {m.table!r}: {a.shape[1]} columns, expected 7 "
                                f"(t, x, y, z, psi_deg, theta_deg, phi_deg)")
        return make_motion("trajectory", time=a[:, 0], position=a[:, 1:4], euler_deg=a[:, 4:7], pivot=m.pivot)
    except ValueError as e:
        if isinstance(e, SettingsError):
            raise
        raise SettingsError(str(e)) from e
