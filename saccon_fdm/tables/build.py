"""Build the table set from any aerodynamic source on a grid of breakpoints.

The baseline is the source at zero rates and zero aileron; the aileron table is the increment
C(M, alpha, 0, delta) - C(M, alpha, 0, 0) (thesis Eq. 3.47); the dynamic derivatives are
central differences in the non-dimensional rates at beta = 0, delta = 0 and one Mach number
(thesis Sec. 5.3 neglects the Mach dependence of the dynamic derivatives below M 0.3).
"""

from __future__ import annotations

import logging
from dataclasses import asdict, dataclass

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.provenance import Provenance
from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions, AeroSource
from saccon_fdm.tables.model import DYNAMIC_TERMS, AeroTableModel
from saccon_fdm.tables.table import Table, TableAxis

__all__ = ["TableBreakpoints", "build_tables"]

log = logging.getLogger(__name__)


def _grid(lo: float, hi: float, step: float) -> tuple:
    n = int(round((hi - lo) / step))
    return tuple(np.round(np.linspace(lo, hi, n + 1), 10))


@dataclass(frozen=True)
class TableBreakpoints:
    """Breakpoints of the table set (the table envelope of docs/conventions.md by default).

    Attributes
    ----------
    mach : tuple of float
        Mach breakpoints [-], within 0.1-0.3.
    alpha_deg, beta_deg, delta_ail_deg : tuple of float
        Angle breakpoints [deg].
    dynamic_mach : float
        Mach number of the dynamic-derivative evaluation [-].
    rate_step : float
        Half-step of the central differences in p^, q^, r^ [-].
    """

    mach: tuple = (0.1, 0.2, 0.3)
    alpha_deg: tuple = _grid(-15.0, 30.0, 1.0)
    beta_deg: tuple = _grid(-15.0, 15.0, 1.0)
    delta_ail_deg: tuple = _grid(-15.0, 15.0, 1.0)
    dynamic_mach: float = setting(0.2, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    rate_step: float = setting(0.01, lo=0.0, hi=0.1, lo_open=True)

    def __post_init__(self) -> None:
        for name in ("mach", "alpha_deg", "beta_deg", "delta_ail_deg"):
            TableAxis(name, "-", getattr(self, name))  # validates monotonic, >= 2 points
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        if 0.0 not in self.delta_ail_deg:
            raise SettingsError(
                f"TableBreakpoints.delta_ail_deg = {self.delta_ail_deg}: must contain 0 (the increment is zero there)"
            )
        check_fields(self, "TableBreakpoints")

    @classmethod
    def coarse(cls) -> "TableBreakpoints":
        """A small grid for fast tests."""
        return cls(
            mach=(0.1, 0.3), alpha_deg=_grid(-15, 30, 5), beta_deg=_grid(-15, 15, 5), delta_ail_deg=_grid(-15, 15, 5)
        )


def _evaluate_grid(source: AeroSource, mach, alpha_deg, third_deg, third: str) -> dict[str, np.ndarray]:
    m, a, x = np.meshgrid(mach, alpha_deg, third_deg, indexing="ij")
    kwargs = {"mach": m.ravel(), "alpha_deg": a.ravel(), f"{third}_deg": x.ravel()}
    cond = AeroConditions.from_degrees(**kwargs)
    out = source.evaluate(cond).as_dict()
    return {c: out[c].reshape(m.shape) for c in COEFFICIENTS}


def build_tables(
    source: AeroSource, breakpoints: TableBreakpoints | None = None, configuration: str = "sle", notes: str = ""
) -> AeroTableModel:
    """Evaluate ``source`` on the breakpoints and assemble the table model.

    Parameters
    ----------
    source : AeroSource
        Any source (its fidelity label is carried into the provenance).
    breakpoints : TableBreakpoints, optional
        Defaults to the full envelope at 1 deg spacing.
    configuration : str
        Configuration label recorded with the tables.

    Returns
    -------
    AeroTableModel
    """
    bp = breakpoints or TableBreakpoints()
    ax_m = TableAxis("mach", "-", bp.mach)
    ax_a = TableAxis("alpha_deg", "deg", bp.alpha_deg)
    ax_b = TableAxis("beta_deg", "deg", bp.beta_deg)
    ax_d = TableAxis("delta_ail_deg", "deg", bp.delta_ail_deg)

    log.info("baseline: %d conditions", len(bp.mach) * len(bp.alpha_deg) * len(bp.beta_deg))
    base = _evaluate_grid(source, bp.mach, bp.alpha_deg, bp.beta_deg, "beta")
    log.info("aileron: %d conditions", len(bp.mach) * len(bp.alpha_deg) * len(bp.delta_ail_deg))
    ail = _evaluate_grid(source, bp.mach, bp.alpha_deg, bp.delta_ail_deg, "delta_ail")
    i0 = bp.delta_ail_deg.index(0.0)
    ail = {c: v - v[:, :, i0 : i0 + 1] for c, v in ail.items()}

    # central differences in each rate at (dynamic_mach, alpha, beta = 0, delta = 0)
    a = np.asarray(bp.alpha_deg)
    h = bp.rate_step
    dynamic = {}
    for rate in ("p_hat", "q_hat", "r_hat"):
        plus = source.evaluate(AeroConditions.from_degrees(bp.dynamic_mach, a, **{rate: h})).as_dict()
        minus = source.evaluate(AeroConditions.from_degrees(bp.dynamic_mach, a, **{rate: -h})).as_dict()
        for name, (coef, r) in DYNAMIC_TERMS.items():
            if r == rate:
                dynamic[name] = Table(name, [ax_a], (plus[coef] - minus[coef]) / (2.0 * h))

    settings = {"source": source.settings(), "breakpoints": asdict(bp)}
    provenance = Provenance.new(source.name, source.fidelity, settings, notes=notes)
    return AeroTableModel(
        baseline={c: Table(c, [ax_m, ax_a, ax_b], base[c]) for c in COEFFICIENTS},
        aileron={c: Table(c, [ax_m, ax_a, ax_d], ail[c]) for c in COEFFICIENTS},
        dynamic=dynamic,
        provenance=provenance,
        configuration=configuration,
    )
