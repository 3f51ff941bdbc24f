"""SACCON forced oscillations by time-accurate RANS and their dynamic derivatives.

One run: the steady RANS solution at ``alpha0`` (:func:`saccon_fdm.rans.case.saccon_solver`;
read from ``DIR/steady_restart.npz`` when present, else computed and written there), then
the grid oscillating rigidly about the pivot (:mod:`cfd.motion`: ``pitch`` on the half
span, ``roll`` and ``yaw`` on the full span) by BDF2 dual time stepping
(:class:`cfd.solver.dual_time.DualTimeSolver`), checkpointed in ``DIR/oscillation.npz`` (a
rerun continues), the force history in ``DIR/history.csv`` and the derivatives of the last
period by the three methods of :mod:`saccon_fdm.oscillation.derivatives` in
``DIR/derivatives.json``.  At the end of every period from the second on (before the last) the
checkpoint is also kept as ``DIR/oscillation_periodP.npz``, the branch points of independence
studies: a run may start from another run's checkpoint at the end of a period with new steps
per period or inner settings (``branch_from``, :mod:`saccon_fdm.oscillation.branch`).

Units: the SACCON grids are in metres and the solver's velocity unit is V_inf, so the time
unit is 1 m / V_inf; ``k = omega l_ref / (2 V_inf)`` with l_ref = c_ref (pitch) or b_ref
(roll, yaw); a frequency in Hz is converted with ``V_inf = M sqrt(gamma R T)`` at
``temperature_k``: ``k = pi f l_ref / V_inf``.

Derivatives reported (combined, thesis Eq. 5.1), for rotations and moments about the pivot:
pitch ``CLq_bar``, ``Cmq_bar`` (and the in-phase ``CLa_bar``, ``Cma_bar``); roll ``Clp_bar``,
``Cnp_bar``, ``CYp_bar`` (with their beta-dot parts: the roll about the body x axis at alpha0
changes beta); yaw ``Clr_bar``, ``Cnr_bar``, ``CYr_bar``.  A run about another pivot than the
MRP also gives them about the MRP (``about_mrp``), and with ``cg_x`` about the CG
(``about_cg``), by the quasi-steady transfer of :mod:`saccon_fdm.oscillation.pivot`.
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from cfd.motion.settings import InnerIterationSettings

from .derivatives import dynamic_derivatives

MODES = {"pitch": ("q", ("CL", "Cm", "CD"), "half"), "roll": ("p", ("Cl", "Cn", "CY"), "full"),
         "yaw": ("r", ("Cl", "Cn", "CY"), "full")}
R_AIR = 287.05


@dataclass(frozen=True)
class OscillationSettings(InnerIterationSettings):
    """One forced-oscillation run (validated on construction; angles in degrees).

    Give exactly one of ``k`` and ``frequency_hz``.  ``pivot_x`` [m] defaults to the moment
    reference point of the model (the thesis's CG rotation point).  The inner-iteration
    fields (``inner_iterations``, ``inner_cfl``, ...) and their defaults are those of
    :class:`cfd.motion.settings.InnerIterationSettings`.
    """

    mode: str = setting("pitch", choices=tuple(MODES))
    alpha0_deg: float = setting(10.0, lo=-15.0, hi=30.0)
    amplitude_deg: float = setting(5.0, lo=0.0, hi=15.0, lo_open=True)
    k: float = setting(0.0, lo=0.0, doc="reduced frequency omega l_ref / (2 V); 0 = give frequency_hz")
    frequency_hz: float = setting(0.0, lo=0.0, doc="frequency [Hz]; 0 = give k")
    mach: float = setting(0.1743, lo=0.05, hi=0.6)
    reynolds: float = setting(1.6e6, lo=1e4, hi=1e9, doc="Reynolds number on c_ref")
    pivot_x: float | None = setting(None, doc="x of the rotation axis [m]; None = the MRP")
    cg_x: float | None = setting(None, doc="x of the CG [m]; the summary also gives the derivatives for rotations "
                                           "and moments about it (quasi-steady transfer)")
    config: str = "sle"
    level: str = "coarse"
    model: str = "bsl"
    periods: int = setting(3, lo=2, integer=True,
                           doc="periods to run (the derivatives use the last one, the first is the transient)")
    steps_per_period: int = setting(64, lo=8, integer=True)
    temperature_k: float = setting(288.15, lo=100.0, hi=400.0)
    steady_iterations: int = setting(400, lo=0, integer=True, doc="cap of the steady start's iterations")
    branch_from: str = setting("", doc="run directory (or checkpoint) whose checkpoint at the end of a period this "
                                       "run starts from (saccon_fdm.oscillation.branch); '' = the steady start")
    checkpoint_every: int = setting(1, lo=1, integer=True,
                                    doc="physical steps between checkpoints (with inner_refactor_every > 0 the "
                                        "factors are renewed after each; a resumed run must keep the value)")

    def __post_init__(self):
        check_fields(self, "oscillation")
        if (self.k > 0) == (self.frequency_hz > 0):
            raise SettingsError(f"oscillation.k = {self.k!r}, oscillation.frequency_hz = {self.frequency_hz!r}: "
                                f"give exactly one (> 0)")

    @property
    def l_ref(self) -> float:
        """Reference length of the reduced frequency [m]: mean chord in pitch, span in roll and yaw."""
        from saccon_fdm.rans.case import B_REF, C_REF
        return C_REF if self.mode == "pitch" else B_REF

    @property
    def reduced_frequency(self) -> float:
        """Reduced frequency ``k = omega l_ref / (2 V)``: the given ``k``, or from the frequency [Hz] and the
        free-stream speed.
        """
        if self.k > 0:
            return float(self.k)
        v = self.mach * math.sqrt(1.4 * R_AIR * self.temperature_k)
        return math.pi * self.frequency_hz * self.l_ref / v


def build(settings: OscillationSettings):
    """The steady SACCON solver and the motion of a run (nothing is solved)."""
    from cfd.motion import make_motion
    from saccon_fdm.rans.case import MRP, saccon_control, saccon_solver

    s = settings
    span = MODES[s.mode][2]
    steady = saccon_solver(s.config, s.level, span, s.alpha0_deg, 0.0, s.mach, s.reynolds, s.model,
                           control=saccon_control(max_iterations=s.steady_iterations))
    px = MRP[0] if s.pivot_x is None else float(s.pivot_x)
    motion = make_motion(s.mode, amplitude_deg=s.amplitude_deg, k=s.reduced_frequency, c_ref=s.l_ref,
                         pivot=(px, 0.0, 0.0))
    return steady, motion


def method_derivatives(h: dict, settings: OscillationSettings, omega: float) -> dict:
    """The combined derivatives of the last period by the three methods: ``{"CLq_bar": {method: value}, ...,
    "CLa_bar": {"lrm": ..., "fourier": ...}, ...}`` (pitch; the rates and coefficients of :data:`MODES`).
    """
    rate, coeffs, _ = MODES[settings.mode]
    A = math.radians(settings.amplitude_deg)
    k = settings.reduced_frequency
    out = {}
    for c in coeffs:
        d = dynamic_derivatives(h["time"], h[c], A, omega, k)
        out[f"{c}{rate}_bar"] = {"single_point": d["single_point"], "lrm": d["lrm"][1], "fourier": d["fourier"][1]}
        out[f"{c}a_bar"] = {"lrm": d["lrm"][0], "fourier": d["fourier"][0]}
    return out


def periodicity(t, y, period: float) -> float:
    """Largest difference between the last period's samples and those one period earlier, over the
    last period's amplitude (half its range); samples matched in time, so the two periods may have
    different steps (a branched run).  NaN without a previous period.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    eps = 1e-9 * period
    last = t > t[-1] - period + eps                  # the half-open periods (t_end - T, t_end] and the one before
    prev = (t > t[-1] - 2 * period + eps) & (t <= t[-1] - period + eps)
    if t[-1] - t[0] < 2 * period - eps or prev.sum() < 2:
        return float("nan")
    amp = 0.5 * (y[last].max() - y[last].min())
    shifted = np.interp(t[prev] + period, t[last], y[last])      # exact where the samples line up
    return float(np.abs(shifted - y[prev]).max() / amp) if amp > 0 else 0.0


def derivatives_from_history(h: dict, settings: OscillationSettings, omega: float, points=None) -> dict:
    """Derivatives of the last period by the three methods, and the periodicity measure.

    Parameters
    ----------
    h : dict of ndarray
        History columns (``time`` and the coefficients; ``CX``, ``CY_body``, ``CZ`` with ``points``).
    omega : float
        Angular frequency [V_inf / m].
    points : dict, optional
        ``{name: x}`` [m]: the derivatives also for rotations and moments about these points
        (:func:`saccon_fdm.oscillation.pivot.derivatives_about`), returned under ``"about"``.
    """
    from .pivot import derivatives_about

    out = method_derivatives(h, settings, omega)
    T = 2 * math.pi / omega
    per = {}
    for c in MODES[settings.mode][1]:
        v = periodicity(h["time"], h[c], T)
        if math.isfinite(v):
            per[c] = v
    res = {"derivatives": out, "periodicity": per, "periodic": bool(per) and all(v < 0.01 for v in per.values())}
    if points:
        res["about"] = {name: derivatives_about(h, settings, omega, x, lambda hh: method_derivatives(hh, settings,
                                                                                                    omega))
                        for name, x in points.items()}
    return res


def summary_points(settings: OscillationSettings) -> dict:
    """The points whose derivatives a run's summary adds (:mod:`saccon_fdm.oscillation.pivot`): the MRP
    (the tables' rate centre) when the run rotates about another pivot, and the CG when ``cg_x`` is given.
    """
    from saccon_fdm.rans.case import MRP
    pts = {}
    if settings.pivot_x is not None and not math.isclose(float(settings.pivot_x), MRP[0], abs_tol=1e-9):
        pts["mrp"] = MRP[0]
    if settings.cg_x is not None:
        pts["cg"] = float(settings.cg_x)
    return pts


def inner_control():
    """The linear-solver settings of the SACCON inner iteration: the SACCON controller's
    (:func:`saccon_fdm.rans.case.saccon_control`; its CFL, stop rule, per-cell CFL and limiter
    freezing are replaced by the inner-iteration fields of the oscillation settings).
    """
    from saccon_fdm.rans.case import saccon_control
    return saccon_control(local_cfl=False, freeze_limiter_after=0)


RESUME_FIELDS = ("checkpoint_every", "inner_refactor_every")
"""Settings a resumed run must share with the run that wrote the checkpoint (the factor renewal
schedule, :mod:`cfd.solver.dual_time`), besides the time step and motion that
:func:`cfd.io.checkpoint.resume` checks."""


def _check_resume_settings(path, settings: OscillationSettings):
    """Refuse to continue the checkpoint ``path`` with another factor renewal schedule."""
    from cfd.io.checkpoint import read_checkpoint
    try:
        old = json.loads(read_checkpoint(path)["provenance"])["oscillation"]
    except (ValueError, KeyError, TypeError):
        return                                    # a checkpoint without the settings: nothing to compare
    for name in RESUME_FIELDS:
        was = old.get(name, 1 if name == "checkpoint_every" else 0)
        if was != getattr(settings, name):
            raise SettingsError(f"oscillation.{name} = {getattr(settings, name)!r}: the checkpoint {path} was "
                                f"written with {was!r}; continue with that value (or start a new run directory)")


def run_oscillation(settings: OscillationSettings, out_dir, callback=None) -> dict:
    """Run (or continue) one forced oscillation; returns the summary (also ``derivatives.json``)."""
    from cfd.io import restart as rst
    from cfd.io.checkpoint import branch, resume, write_checkpoint
    from cfd.motion.grid import MovingGrid
    from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
    from cfd.unsteady.history import read_history, write_history

    from .branch import START, branch_point

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    steady, motion = build(settings)
    system = steady.sys
    ref = steady.ref.__class__(steady.ref.area, steady.ref.length, steady.ref.span, tuple(motion.pivot))
    n = settings.steps_per_period
    start, steps = None, settings.periods * n
    if settings.branch_from or (out / START).exists():      # a branched run (a rerun may omit --branch-from)
        start, step_b, periods_b = branch_point(settings, out, motion.period)
        steps = step_b + (settings.periods - periods_b) * n
    ctl = UnsteadyControl.from_settings(settings, motion.period / n, steps)
    inner = inner_control()
    solver = DualTimeSolver(system, ctl, ref, steady.alpha, steady.beta, MovingGrid(steady.grid.grid, motion), inner,
                           forces_hooks=steady.forces_hooks)
    ck, sr = out / "oscillation.npz", out / "steady_restart.npz"
    prov = json.dumps({"oscillation": asdict(settings), "k": settings.reduced_frequency})
    if ck.exists():
        _check_resume_settings(ck, settings)
        resume(solver, ck)
    elif start is not None:
        system.frozen_limiter = None
        branch(solver, start)
    else:
        if sr.exists():
            W = system.new_state()
            rst.load_into(system, W, rst.read_restart(sr))
        else:
            steady.run()
            W = steady.W
            rst.write_restart(sr, system, W, prov, steady.history.iteration[-1], steady.cfl, steady.history)
        system.frozen_limiter = None             # the limiter follows the flow in time
        solver.initialise(W)
    def step_done(solver, rec):
        p = solver.step // n
        if solver.step % n == 0 and 2 <= p < settings.periods:      # a branch point (the first period is transient)
            write_checkpoint(out / f"oscillation_period{p}.npz", solver, prov)
        return callback is not None and callback(solver, rec)
    try:
        solver.run(callback=step_done, checkpoint=ck, checkpoint_every=settings.checkpoint_every, provenance=prov)
    finally:
        if solver.records:
            write_history(out / "history.csv", solver.records, prov)
    h = read_history(out / "history.csv")
    res = derivatives_from_history(h, settings, motion.omega, summary_points(settings))
    it = h["inner_iterations"]
    summary = {"mode": settings.mode, "alpha0_deg": settings.alpha0_deg, "k": settings.reduced_frequency,
               "periodic": res["periodic"], "periodicity": res["periodicity"], "periods": settings.periods,
               "steps": int(solver.step), "mean_inner_iterations": float(it.mean()),
               "wall_time_s": time.perf_counter() - t0, **res["derivatives"],
               **{f"about_{name}": d for name, d in res.get("about", {}).items()}, "settings": asdict(settings)}
    (out / "derivatives.json").write_text(json.dumps(summary, indent=1))
    return summary
