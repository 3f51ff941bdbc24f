"""A written plan, checked for a replay, and its spline between the optimiser's nodes.

:func:`read_plan` reads the directory written by ``saccon-fdm plan NAME --out DIR``
(:func:`saccon_fdm.manoeuvres.stored.load_plan`) and refuses, naming what is wrong:

- a directory without the plan file, or a plan of another manoeuvre;
- a plan of another aircraft (the aircraft summary in the file against the one rebuilt
  from its spec on the given tables: span, area, chord, mass, CG) or planned on other
  tables (their label);
- a plan leaving the envelope of the tables (Mach, alpha, beta, delta_ail at the nodes
  and on the spline between them).

:class:`PlanSpline` interpolates the plan's states between its Legendre-Gauss-Lobatto
nodes by cubic splines (not-a-knot) through the distinct node times (the segment
interface nodes, present twice, are taken once), the spline interpolation of the
replay input of thesis Sec. 5.4.  :func:`symmetry` measures the plan's lateral activity:
a replay may use the half span only when it is below :data:`SYMMETRY_TOLERANCES`.

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), Sec. 5.4 (spline of the
optimiser's states for the replay), App. B.
C. de Boor, A Practical Guide to Splines, Springer, 1978 (not-a-knot cubic splines).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["STATES", "SYMMETRY_TOLERANCES", "PlanSpline", "ReplayPlan", "read_plan", "symmetry"]

STATES = ("x", "y", "z", "V", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi",
          "eta_theta", "delta_ail", "eta_psi", "eta_T")
"""The planner's 16 states (SI units, angles [rad], NED position with z down)."""

SYMMETRY_TOLERANCES = {"beta": math.radians(0.05), "phi": math.radians(0.05), "delta_ail": math.radians(0.05),
                       "p": math.radians(0.05), "r": math.radians(0.05), "psi": math.radians(0.05), "y": 0.5}
"""Largest |beta|, |phi|, |delta_ail| [rad], |p|, |r| [rad/s], heading change [rad] and lateral
drift [m] of a plan replayed on the half span."""

_AIRCRAFT_KEYS = ("span_m", "area_m2", "c_ref_m", "mass_kg", "cg_x_model_m")


@dataclass(frozen=True)
class ReplayPlan:
    """A plan accepted for a replay.

    Attributes
    ----------
    name : str
        Manoeuvre name.
    time : ndarray, shape (n,)
        Distinct node times [s].
    states : ndarray, shape (n, 16)
        States at those times (:data:`STATES`).
    cg_x_model : float
        CG aft of the apex at model scale [m] (the pivot of the grid motion and the moment point).
    plan : saccon_fdm.manoeuvres.plan.ManoeuvrePlan
        The plan as rebuilt by :func:`~saccon_fdm.manoeuvres.stored.load_plan`.
    path : str
        The plan file.
    """

    name: str
    time: np.ndarray
    states: np.ndarray
    cg_x_model: float
    plan: object
    path: str

    @property
    def tables(self):
        """The table set the plan was flown on."""
        return self.plan.problem.tables

    def spline(self) -> "PlanSpline":
        """The cubic spline of the states between the nodes."""
        return PlanSpline(self.time, self.states)


class PlanSpline:
    """Cubic splines (not-a-knot) of the 16 states through the distinct node times.

    ``value(name, t)`` and ``rate(name, t)`` give a state and its time derivative at full-scale
    times t [s] (SI units, angles in radians); ``integral(name, t)`` the integral from the first
    node.
    """

    def __init__(self, time, states):
        from scipy.interpolate import CubicSpline
        self.t0, self.t1 = float(time[0]), float(time[-1])
        self._s = CubicSpline(np.asarray(time, float), np.asarray(states, float), axis=0)
        self._i = self._s.antiderivative()

    def _col(self, f, name, t):
        return f(np.asarray(t, float))[..., STATES.index(name)]

    def value(self, name, t):
        """State ``name`` at times t [s]."""
        return self._col(self._s, name, t)

    def rate(self, name, t):
        """Time derivative of state ``name`` at t [unit / s]."""
        return self._col(self._s.derivative(), name, t)

    def integral(self, name, t):
        """Integral of state ``name`` from the first node to t [unit s]."""
        return self._col(self._i, name, t) - self._col(self._i, name, self.t0)

    def all(self, t):
        """All states at times t, shape (len(t), 16)."""
        return self._s(np.asarray(t, float))


def _distinct(time, states):
    keep = np.concatenate([[True], np.diff(time) > 1e-12])
    return time[keep], states[keep]


def _check_aircraft(path, record, plan):
    mine = plan.problem.aircraft.summary()
    theirs = record.get("aircraft", {})
    for k in _AIRCRAFT_KEYS:
        if k in theirs and not math.isclose(float(theirs[k]), float(mine[k]), rel_tol=1e-9, abs_tol=1e-9):
            raise ValueError(f"plan = {path!r}: aircraft {k} = {theirs[k]!r}, but the aircraft of these tables and "
                             f"this spec has {mine[k]!r}: the plan is of another aircraft")


def check_envelope(path, spline: PlanSpline, tables, samples: int = 400) -> None:
    """Raise ValueError when the plan leaves the tables' envelope (nodes and spline)."""
    from saccon_fdm.conventions.atmosphere import speed_of_sound
    env = tables.envelope
    t = np.linspace(spline.t0, spline.t1, samples)
    mach = spline.value("V", t) / speed_of_sound(-spline.value("z", t))
    values = {"mach": mach, "alpha_deg": np.degrees(spline.value("alpha", t)),
              "beta_deg": np.degrees(spline.value("beta", t)),
              "delta_ail_deg": np.degrees(spline.value("delta_ail", t))}
    for key, v in values.items():
        lo, hi = env[key]
        i = int(np.argmax(np.maximum(lo - v, v - hi)))
        if v[i] < lo - 1e-9 or v[i] > hi + 1e-9:
            raise ValueError(f"plan = {path!r}: {key} = {v[i]:.4g} at t = {t[i]:.3f} s lies outside the table "
                             f"envelope [{lo:g}, {hi:g}]")


def read_plan(directory, name: str | None = None, tables=None) -> ReplayPlan:
    """Read and check a written plan (see the module docstring).

    Parameters
    ----------
    directory : str or Path
        The plan's folder (or its ``*_plan.json``).
    name : str, optional
        The manoeuvre expected in it.
    tables : AeroTableModel, optional
        The tables it must have been planned on (default: the embedded set).
    """
    import json
    from pathlib import Path

    from saccon_fdm.manoeuvres.stored import load_plan, plan_file
    from saccon_fdm.optimal import LGLGrid
    from saccon_fdm.tables.io import load_tables

    root = Path(directory)
    if not root.exists():
        raise ValueError(f"plan = {str(directory)!r}: no such directory; write one with "
                         "'saccon-fdm plan NAME --out DIR'")
    path = plan_file(root, name)
    record = json.loads(path.read_text())
    sol = record.get("solution")
    if sol is None:
        raise ValueError(f"plan = {str(path)!r}: no 'solution' block; plan it again")
    if tuple(sol["state_names"]) != STATES:
        raise ValueError(f"plan = {str(path)!r}: states {sol['state_names']}, expected {list(STATES)}")
    tables = tables if tables is not None else load_tables(None)
    if record.get("tables") not in (None, tables.provenance.label):
        raise ValueError(f"plan = {str(path)!r} was planned on tables {record['tables']!r}; "
                         f"the tables given are {tables.provenance.label!r}")
    # the envelope on the stored nodes first (cheap), then the rebuilt problem
    grid = LGLGrid(tuple(sol["breakpoints"]), tuple(sol["nodes_per_segment"]))
    time, states = _distinct(grid.times(sol["t0"], sol["tf"]), np.asarray(sol["states"], float))
    check_envelope(str(path), PlanSpline(time, states), tables)
    plan = load_plan(path, tables, name)
    _check_aircraft(str(path), record, plan)
    return ReplayPlan(plan.spec.name, time, states, float(plan.problem.aircraft.cg_x_model), plan, str(path))

def symmetry(rp: ReplayPlan, samples: int = 400) -> dict:
    """The plan's largest lateral excursions (keys of :data:`SYMMETRY_TOLERANCES`) and ``symmetric``."""
    sp = rp.spline()
    t = np.linspace(sp.t0, sp.t1, samples)
    out = {k: float(np.abs(sp.value(k, t)).max()) for k in ("beta", "phi", "delta_ail", "p", "r")}
    out["psi"] = float(np.abs(sp.value("psi", t) - sp.value("psi", sp.t0)).max())
    out["y"] = float(np.abs(sp.value("y", t) - sp.value("y", sp.t0)).max())
    out["symmetric"] = all(out[k] <= tol for k, tol in SYMMETRY_TOLERANCES.items())
    return out

