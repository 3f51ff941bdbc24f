"""JSBSim propagation check of a planned manoeuvre.

The exported aircraft (the spec's CG, into a temporary JSBSim root with the comparison planet of
:mod:`saccon_fdm.dynamics.jsbsim_bridge`) is checked three ways:

1. *Derivatives*: at every LGL node JSBSim is initialised at the planned state with its effectors
   at the planned positions; its 12 state derivatives are compared with our equations of motion
   on the exact tables (:class:`~saccon_fdm.dynamics.aero.TableAero`).  Relative error per
   component: |f_J - f| / max(|f|, floor) with floors (1 m/s for positions, 0.1 m/s2 for V,
   0.01 rad/s for alpha, beta and the Euler angles, 0.01 rad/s2 for p, q, r).
2. *Open loop*: JSBSim flies the planned effector commands (set every step from the plan's
   polynomials; the plan's effector rates are within JSBSim's actuator rate limits, so the
   kinematics follow exactly; the turbine's spool lag stays because the plan limits the throttle
   rate) from the planned initial state to tf.
3. *Re-initialised segments*: the same, restarted at the planned state every ``segment_s``
   seconds, so that an unstable mode cannot hide or fake a model mismatch.

State errors are reported per group (position [m], V [m/s], angles [deg], rates [deg/s]) and the
check passes when the derivative error and the segment errors are within :class:`CheckSettings`.
The plan's own discretisation error between the nodes (our equations of motion integrated under
the planned controls, :mod:`saccon_fdm.manoeuvres.accuracy`) is reported beside them, so that a
failing segment error can be told apart: discretisation (the planner's grid) or model (JSBSim
against our equations).
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.dynamics.aero import TableAero
from saccon_fdm.dynamics.eom import STATE_NAMES, RigidBodyModel
from saccon_fdm.dynamics.jsbsim_bridge import ComparisonFDM, write_planet
from saccon_fdm.export.jsbsim import export_jsbsim
from saccon_fdm.manoeuvres.accuracy import SEGMENT_TOLERANCES, discretisation_errors
from saccon_fdm.manoeuvres.plan import ManoeuvrePlan

__all__ = ["DERIVATIVE_FLOORS", "CheckSettings", "CheckResult", "check_plan", "derivative_errors", "state_errors"]

DERIVATIVE_FLOORS = np.array([1.0, 1.0, 1.0, 0.1, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01])
"""Floors of the relative derivative error, per state (SI)."""

_GROUPS = {
    "position_m": (slice(0, 3), 1.0),
    "V_mps": (slice(3, 4), 1.0),
    "angles_deg": ([4, 5, 9, 10, 11], 180.0 / math.pi),
    "rates_deg_s": (slice(6, 9), 180.0 / math.pi),
}


@dataclass(frozen=True)
class CheckSettings:
    """Tolerances and settings of the JSBSim check.

    Attributes
    ----------
    segment_s : float
        Length of the re-initialised segments [s].
    dt : float
        JSBSim time step [s].
    derivative_rtol : float
        Largest allowed relative derivative error (JSBSim vs our EOM at the same state) [-].
    segment_tol : dict
        Largest allowed error at any time within a segment, per group (position_m, V_mps,
        angles_deg, rates_deg_s).
    open_loop_tol : dict, optional
        The same for the open-loop flight over the whole manoeuvre; None reports it without failing
        on it.  Looser than the segments: a plan on the B-spline tables (the default; the polish on
        the exact tables is opt-in) differs from JSBSim's tables by up to the
        :func:`~saccon_fdm.dynamics.aero.table_difference`, and that error grows over 20 s.
    """

    segment_s: float = setting(1.0, lo=0.05, hi=60.0, doc="re-initialised segment length [s]")
    dt: float = setting(1.0 / 240.0, lo=1e-4, hi=0.05, doc="JSBSim time step [s]")
    derivative_rtol: float = 1e-2
    segment_tol: dict = field(default_factory=lambda: dict(SEGMENT_TOLERANCES))
    open_loop_tol: dict | None = field(
        default_factory=lambda: {"position_m": 30.0, "V_mps": 2.0, "angles_deg": 10.0, "rates_deg_s": 5.0}
    )

    def __post_init__(self) -> None:
        check_fields(self, "CheckSettings")
        for name in ("segment_tol", "open_loop_tol"):
            tol = getattr(self, name)
            if tol is not None and set(tol) - set(_GROUPS):
                raise SettingsError(
                    f"CheckSettings.{name} = {tol!r}: unknown groups {sorted(set(tol) - set(_GROUPS))}; "
                    f"allowed {sorted(_GROUPS)}"
                )


@dataclass(frozen=True)
class CheckResult:
    """Outcome of :func:`check_plan` (JSON-ready through :meth:`to_dict`)."""

    name: str
    passed: bool
    failures: list
    max_derivative_rel_error: float
    derivative_rel_error_per_state: dict
    plan_model_derivative_rel_error: float
    max_state_error: dict
    open_loop_state_error: dict
    open_loop_final_error: dict
    plan_discretisation_error: dict
    nodes: int
    check_time_s: float
    settings: dict

    def to_dict(self) -> dict:
        """The result as a JSON-ready dict."""
        return asdict(self)


def _wrap(d: np.ndarray) -> np.ndarray:
    out = d.copy()
    for i in (9, 11):
        out[..., i] = (out[..., i] + math.pi) % (2.0 * math.pi) - math.pi
    return out


def state_errors(a: np.ndarray, b: np.ndarray) -> dict:
    """Largest |a - b| per group over rows of 12-states (angles wrapped) in display units."""
    d = np.abs(_wrap(np.atleast_2d(a) - np.atleast_2d(b)))
    return {g: float(np.max(d[:, idx]) * f) for g, (idx, f) in _GROUPS.items()}


def derivative_errors(jsb: np.ndarray, ours: np.ndarray) -> np.ndarray:
    """Relative errors |f_J - f| / max(|f|, floor), same shape as the inputs."""
    return np.abs(jsb - ours) / np.maximum(np.abs(ours), DERIVATIVE_FLOORS)


def _fly(cmp: ComparisonFDM, result: ManoeuvrePlan, t0: float, t1: float, sample_every: int = 4):
    """Fly JSBSim from the planned state at t0 to t1 with the planned commands; (t, states)."""
    cmp.set_state(result.states([t0])[0], result.controls([t0])[0])
    steps = int(round((t1 - t0) / cmp.dt))
    ts = [t0]
    xs = [cmp.state()]
    for k in range(steps):
        t = t0 + k * cmp.dt
        cmp.command(result.controls([min(t, result.solution.tf)])[0])
        cmp.step()
        if (k + 1) % sample_every == 0 or k + 1 == steps:
            ts.append(t0 + (k + 1) * cmp.dt)
            xs.append(cmp.state())
    return np.array(ts), np.array(xs)


def check_plan(result: ManoeuvrePlan, settings: CheckSettings = CheckSettings()) -> CheckResult:
    """Fly a plan in JSBSim and compare (see the module docstring)."""
    start = time.perf_counter()
    ac, tables = result.problem.aircraft, result.problem.tables
    h_ref = float(-result.states()[0, 2])
    with tempfile.TemporaryDirectory(prefix="saccon_check_") as root:
        export_jsbsim(tables, ac, root)
        write_planet(root, h_ref=h_ref)
        cmp = ComparisonFDM(root, ac.limits, h_ref=h_ref, dt=settings.dt)
        exact = RigidBodyModel(ac, TableAero(tables, on_outside="clamp"))
        plan_model = RigidBodyModel(ac, _plan_aero(result))
        xs, us = result.states(), result.controls()
        rel, rel_plan = [], []
        for x, u in zip(xs, us):
            cmp.set_state(x, u)
            fj = cmp.derivatives()
            rel.append(derivative_errors(fj, exact.numpy_derivatives(x, u)))
            rel_plan.append(derivative_errors(fj, plan_model.numpy_derivatives(x, u)))
        rel, rel_plan = np.array(rel), np.array(rel_plan)
        sol = result.solution
        t_ol, x_ol = _fly(cmp, result, sol.t0, sol.tf)
        open_err = state_errors(x_ol, result.states(np.clip(t_ol, sol.t0, sol.tf)))
        final_err = state_errors(x_ol[-1], result.states([sol.tf])[0])
        seg_err = {g: 0.0 for g in _GROUPS}
        edges = np.arange(sol.t0, sol.tf, settings.segment_s).tolist() + [sol.tf]
        for a, b in zip(edges[:-1], edges[1:]):
            if b - a < 2 * settings.dt:
                continue
            ts, xj = _fly(cmp, result, a, b)
            e = state_errors(xj, result.states(np.clip(ts, sol.t0, sol.tf)))
            seg_err = {g: max(seg_err[g], e[g]) for g in seg_err}
    failures = []
    max_rel = float(rel.max())
    if not max_rel <= settings.derivative_rtol:
        i, j = np.unravel_index(np.argmax(rel), rel.shape)
        failures.append(
            f"derivative of {STATE_NAMES[j]} at node {i}: relative error {max_rel:.3g} > {settings.derivative_rtol:g}"
        )
    for g, tol in settings.segment_tol.items():
        if not seg_err[g] <= tol:
            failures.append(f"segment state error {g} = {seg_err[g]:.4g} > {tol:g}")
    for g, tol in (settings.open_loop_tol or {}).items():
        if not open_err[g] <= tol:
            failures.append(f"open-loop state error {g} = {open_err[g]:.4g} > {tol:g}")
    disc = result.discretisation_error or discretisation_errors(result.problem.phase, result.solution)
    disc_max = {g: max(e[g] for e in disc) for g in disc[0]}
    if not result.solution.success:
        failures.append(f"the plan itself is {result.solution.status!r}")
    return CheckResult(
        name=result.spec.name, passed=not failures, failures=failures, max_derivative_rel_error=max_rel,
        derivative_rel_error_per_state={n: float(v) for n, v in zip(STATE_NAMES, rel.max(axis=0))},
        plan_model_derivative_rel_error=float(rel_plan.max()), max_state_error=seg_err,
        open_loop_state_error=open_err, open_loop_final_error=final_err,
        plan_discretisation_error=disc_max, nodes=int(xs.shape[0]),
        check_time_s=time.perf_counter() - start, settings=asdict(settings))


def _plan_aero(result: ManoeuvrePlan):
    from saccon_fdm.dynamics.aero import InterpolantAero

    return InterpolantAero(result.problem.tables, result.problem.aero_method)
