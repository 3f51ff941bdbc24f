"""Check cases (``checkData/staticShot``): states over the envelope and the expected outputs.

The states are the corners and the centre of the envelope (on breakpoints) plus seeded random
states between breakpoints, with rates, aileron and sideslip; the airspeed and dynamic pressure
follow from the Mach number in the ISA at the flight altitude.  The expected outputs come from
our own table model (:meth:`AeroTableModel.contributions`), not from the DAVE-ML file, so a
receiving simulator that reproduces them reproduces the model.

Tolerances are absolute (as S-119 and DAVEtools read ``tol``): ``rel_tol`` times the output's
scale, which is 1 for coefficients, qbar S for forces and qbar S l for moments.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cfd.fields import check_fields, setting
from saccon_fdm.conventions.reference import ReferenceGeometry
from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions
from saccon_fdm.tables.model import AeroTableModel

__all__ = ["ShotSettings", "StaticShot", "make_shots"]

_RHO0 = 1.225  # ISA sea-level density [kg/m3]
_A0 = 340.294  # ISA sea-level speed of sound [m/s]


@dataclass(frozen=True)
class ShotSettings:
    """How many check cases, where, and with what tolerance.

    Attributes
    ----------
    n_random : int
        Random states between breakpoints (seeded), >= 0.
    seed : int
    rate_max_rad_s : float
        Largest body rate of the random states [rad/s].
    rel_tol : float
        Tolerance relative to each output's scale [-].
    """

    n_random: int = setting(12, lo=0, integer=True, doc="seeded random states between breakpoints")
    seed: int = 2026
    rate_max_rad_s: float = setting(0.4, lo=0.0, hi=2.0, doc="largest body rate of the random states [rad/s]")
    rel_tol: float = setting(1e-9, lo=0.0, hi=1e-2, lo_open=True, hi_open=True, doc="relative to each output's scale")

    def __post_init__(self) -> None:
        check_fields(self, "ShotSettings")


@dataclass(frozen=True)
class StaticShot:
    """One check case.

    Attributes
    ----------
    name : str
    inputs : dict of str -> float
        Input varID -> value (units of :data:`~saccon_fdm.export.daveml.names.INPUTS`).
    coefficients : dict of str -> float
        Coefficient -> expected total.
    loads : dict of str -> float
        Coefficient -> expected force [N] or moment [N m].
    load_scale : dict of str -> float
        Coefficient -> qbar S (forces) or qbar S l (moments).
    """

    name: str
    inputs: dict
    coefficients: dict
    loads: dict
    load_scale: dict


def _states(model: AeroTableModel, settings: ShotSettings) -> list[tuple[str, dict]]:
    env = model.envelope
    lo = {k: v[0] for k, v in env.items()}
    hi = {k: v[1] for k, v in env.items()}
    mid = {k: _nearest_breakpoint(model, k, 0.5 * (lo[k] + hi[k])) for k in env}
    zero = {"p": 0.0, "q": 0.0, "r": 0.0}
    fixed = [
        ("corner low (breakpoints)", {**lo, **zero}),
        ("corner high (breakpoints)", {**hi, **zero}),
        ("centre (breakpoints)", {**mid, **zero}),
        ("centre, rates", {**mid, "p": 0.2, "q": -0.1, "r": 0.05}),
    ]
    rng = np.random.default_rng(settings.seed)
    w = settings.rate_max_rad_s
    random = []
    for i in range(settings.n_random):
        state = {k: float(rng.uniform(lo[k], hi[k])) for k in env}
        state.update({r: float(rng.uniform(-w, w)) for r in ("p", "q", "r")})
        random.append((f"random {i + 1} (between breakpoints)", state))
    return fixed + random


def _nearest_breakpoint(model: AeroTableModel, axis: str, value: float) -> float:
    bp = next(a.array for _, _, t in model.tables() for a in t.axes if a.name == axis)
    return float(bp[np.argmin(np.abs(bp - value))])


def make_shots(
    model: AeroTableModel, reference: ReferenceGeometry, settings: ShotSettings = ShotSettings()
) -> list[StaticShot]:
    """The check cases of ``model`` with forces on ``reference``.

    Returns
    -------
    list of StaticShot
    """
    shots = []
    for name, s in _states(model, settings):
        speed = s["mach"] * _A0
        qbar = 0.5 * _RHO0 * speed**2
        cond = AeroConditions.from_degrees(
            s["mach"], s["alpha_deg"], beta_deg=s["beta_deg"], delta_ail_deg=s["delta_ail_deg"],
            p_hat=s["p"] * reference.span / (2.0 * speed),
            q_hat=s["q"] * reference.chord / (2.0 * speed),
            r_hat=s["r"] * reference.span / (2.0 * speed),
        )
        parts = model.contributions(cond)
        # C = baseline + aileron + dynamic (thesis Eq. 3.47), summed in this order
        coef = {c: float((parts["baseline"][c] + parts["aileron"][c] + parts["dynamic"][c])[0]) for c in COEFFICIENTS}
        length = {"CL": 1.0, "CD": 1.0, "CY": 1.0, "Cl": reference.span, "Cm": reference.chord, "Cn": reference.span}
        scale = {c: qbar * reference.area * length[c] for c in COEFFICIENTS}
        inputs = {
            "mach": s["mach"], "alpha": s["alpha_deg"], "beta": s["beta_deg"], "dail": s["delta_ail_deg"],
            "pb": s["p"], "qb": s["q"], "rb": s["r"], "vt": speed, "qbar": qbar,
        }
        shots.append(StaticShot(name, inputs, coef, {c: scale[c] * coef[c] for c in COEFFICIENTS}, scale))
    return shots
