"""The steady RANS source: one :func:`saccon_fdm.rans.sample.run_sample` per condition.

``make_source("rans", configuration="sle", level="coarse")`` returns a :class:`RansSource`
(fidelity ``"high"``).  Every condition is one steady RANS case of the SACCON at the wind-tunnel
Reynolds number (1.6e6 on c_ref, held fixed across Mach numbers as the thesis does, Sec. 5.2),
on the half-span grid when beta = delta_ail = 0 and the full-span grid otherwise
(:func:`saccon_fdm.rans.sample.span_for`).  The steady solver has no rotating frame: non-zero
body rates are refused (the rate derivatives come from another source).

Convergence: :meth:`RansSource.evaluate_with_convergence` (the hook of the campaign worker)
returns, beside the coefficients, one record per condition with ``converged``, ``reason``,
``iterations``, ``residual_drop``, the span and the pressure/friction split; the sample store
keeps them in their own columns.  A case that stops at its iteration limit keeps the forces it
reached and is stored as not converged; a diverged case has NaN forces and is stored as failed
with its reason.

Checkpoints: with ``checkpoint_dir`` set (the campaign command sets it to
``<store>.checkpoints/`` next to the store) every running case checkpoints its flow state
there; a killed campaign resumes each case from its checkpoint.
"""
from __future__ import annotations

import logging
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from cfd.fields import check_fields, setting
from cfd.turbulence import MODELS
from saccon_fdm.geometry.parameters import LEADING_EDGES
from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions, AeroSource, Coefficients

__all__ = ["RansSourceSettings", "RansSource", "TUNNEL_REYNOLDS", "LEVEL_INDEX", "make_rans_source"]

log = logging.getLogger(__name__)

TUNNEL_REYNOLDS = 1.6e6
"""Reynolds number on c_ref = 0.479 m of the DNW-NWB tests at M 0.15 (thesis Sec. 5.2)."""

LEVEL_INDEX = {"tiny": 0, "coarse": 1, "medium": 2, "fine": 3}
"""Grid level name -> the integer ``level`` of a sample-store row of source ``"rans"`` (the
name is also in the row's settings)."""


@dataclass(frozen=True)
class RansSourceSettings:
    """Settings of the RANS source (recorded as provenance of every sample).

    Parameters
    ----------
    configuration : str
        ``"sle"`` or ``"rle"``.
    level : str
        Grid level (:data:`saccon_fdm.grids.LEVELS`: ``"tiny"``, ``"coarse"``, ...).
    model : str
        Turbulence model (:data:`cfd.turbulence.MODELS`; thesis: ``"bsl"``).
    reynolds : float
        Reynolds number on c_ref [-], held at the tunnel value for every Mach number.
    max_iterations : int
        Iteration limit of each case.
    residual_drop, force_tolerance : float
        Stopping criteria of :func:`saccon_fdm.rans.case.saccon_control`.
    checkpoint_dir : str, optional
        Folder of the running cases' checkpoints (None: no checkpoints).
    checkpoint_every : int
        Iterations between checkpoints.
    threads : int
        Solver threads per case (``Numerics.threads``).
    """

    configuration: str = setting("sle", choices=LEADING_EDGES, doc="configuration")
    level: str = setting("coarse", choices=tuple(LEVEL_INDEX), doc="grid level")
    model: str = setting("bsl", choices=tuple(sorted(MODELS)), doc="turbulence model")
    reynolds: float = setting(TUNNEL_REYNOLDS, lo=1e4, hi=1e9, doc="Reynolds number on c_ref")
    max_iterations: int = setting(400, lo=1, integer=True, doc="iteration limit of each case")
    residual_drop: float = setting(1e-5, lo=0.0, hi=1.0, doc="residual-drop stopping criterion")
    force_tolerance: float = setting(1e-4, lo=0.0, hi=1.0, doc="force stopping criterion")
    checkpoint_dir: str | None = None
    checkpoint_every: int = setting(25, lo=1, integer=True, doc="iterations between checkpoints")
    threads: int = setting(1, lo=0, integer=True, doc="solver threads per case")

    def __post_init__(self) -> None:
        check_fields(self, "RansSourceSettings")

    @property
    def level_index(self) -> int:
        """The store's integer level of this grid level (:data:`LEVEL_INDEX`)."""
        return LEVEL_INDEX[self.level]

    def as_dict(self) -> dict:
        """The settings as a JSON-ready dict."""
        return asdict(self)


class RansSource(AeroSource):
    """Steady RANS of the SACCON as an :class:`AeroSource` (high fidelity).

    Parameters
    ----------
    settings : RansSourceSettings, optional

    Examples
    --------
    >>> src = RansSource(RansSourceSettings(level="tiny", max_iterations=5))   # doctest: +SKIP
    >>> src.evaluate(AeroConditions.from_degrees(0.17, 10.0)).CL               # doctest: +SKIP
    """

    name = "rans"
    fidelity = "high"

    def __init__(self, settings: RansSourceSettings | None = None) -> None:
        settings = settings or RansSourceSettings()
        if not isinstance(settings, RansSourceSettings):
            raise TypeError(f"settings: expected RansSourceSettings, got {type(settings).__name__}")
        self._settings = settings

    @property
    def rans_settings(self) -> RansSourceSettings:
        """The source's settings."""
        return self._settings

    def settings(self) -> dict:
        """The settings that determine the coefficients (without the checkpoint folder and thread count)."""
        out = self._settings.as_dict()
        out.pop("checkpoint_dir")          # where it ran, not what it computed
        out.pop("threads")
        return out

    def with_checkpoints(self, directory: str | Path) -> "RansSource":
        """The same source with its checkpoints in ``directory``."""
        from dataclasses import replace

        return RansSource(replace(self._settings, checkpoint_dir=str(directory)))

    def _evaluate(self, conditions: AeroConditions) -> Coefficients:
        return self.evaluate_with_convergence(conditions)[0]

    def evaluate_with_convergence(self, conditions: AeroConditions):
        """Coefficients and one convergence record per condition (see the module docstring)."""
        if not isinstance(conditions, AeroConditions):
            raise TypeError(f"conditions: expected AeroConditions, got {type(conditions).__name__}")
        for rate in ("p_hat", "q_hat", "r_hat"):
            v = getattr(conditions, rate)
            if np.any(v != 0.0):
                raise ValueError(f"RansSource: {rate} = {v.tolist()}: the steady RANS source takes no body rates "
                                 f"(allowed: 0); use a source with rate derivatives")
        values = {c: np.empty(len(conditions)) for c in COEFFICIENTS}
        records = []
        for i in range(len(conditions)):
            outcome = self.run_one(float(conditions.mach[i]), math.degrees(conditions.alpha[i]),
                                   math.degrees(conditions.beta[i]), math.degrees(conditions.delta_ail[i]))
            for c in COEFFICIENTS:
                values[c][i] = outcome.coefficients[c]
            records.append({**outcome.convergence(), "wall_time_s": outcome.wall_time_s})
        return Coefficients.from_mapping(values), records

    def run_one(self, mach: float, alpha_deg: float, beta_deg: float = 0.0, delta_ail_deg: float = 0.0, callback=None,
                initial_state=None, on_finish=None):
        """One case; a :class:`saccon_fdm.rans.sample.RansOutcome` (``initial_state``, ``on_finish``:
        see :func:`~saccon_fdm.rans.sample.run_sample`).
        """
        from saccon_fdm.rans.case import saccon_control
        from saccon_fdm.rans.sample import checkpoint_name, run_sample

        s = self._settings
        alpha_deg, beta_deg, delta_ail_deg = (round(float(x), 9) + 0.0 for x in (alpha_deg, beta_deg, delta_ail_deg))
        control = saccon_control(max_iterations=s.max_iterations, residual_drop=s.residual_drop,
                                 force_tolerance=s.force_tolerance)
        checkpoint = None
        if s.checkpoint_dir is not None:
            checkpoint = Path(s.checkpoint_dir) / checkpoint_name(s.configuration, s.level, s.model, mach, alpha_deg,
                                                                  beta_deg, delta_ail_deg, s.reynolds)
        return run_sample(config=s.configuration, level=s.level, model=s.model, mach=mach, alpha_deg=alpha_deg,
                          beta_deg=beta_deg, delta_ail_deg=delta_ail_deg, reynolds=s.reynolds, control=control,
                          checkpoint=checkpoint, checkpoint_every=s.checkpoint_every, threads=s.threads,
                          callback=callback, initial_state=initial_state, on_finish=on_finish)


def make_rans_source(configuration: str = "sle", **options) -> RansSource:
    """The factory of ``make_source("rans", ...)`` (:mod:`saccon_fdm.sources.registry`)."""
    return RansSource(RansSourceSettings(configuration=configuration, **options))
