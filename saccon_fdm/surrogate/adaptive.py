"""Adaptive sampling of a table space, as in the thesis (Sec. 3.2 and 5.2).

1. Initial samples at the limits of the envelope (the box corners, optionally also the face
   centres), plus every finished sample of the store that lies in the space (validation runs).
2. Each round: fit Kriging to every coefficient, report leave-one-out errors, stop when the
   largest normalised LOO RMS is at most ``tolerance`` or the budget is spent, else choose a
   batch where the MSE and the expected improvement point (:mod:`saccon_fdm.surrogate.infill`),
   compute it through a campaign (parallel, into the store) and repeat.

Everything is read back from the store each round, so a killed run resumes where it stopped.
If there are too few samples for the requested regression order, the round uses the highest
order the samples allow (logged).
"""

from __future__ import annotations

import logging
import time
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
from scipy.stats import qmc

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.campaign.executors import ExecutorSettings, open_executor
from saccon_fdm.campaign.runner import CampaignProgress, CampaignSettings, run_campaign
from saccon_fdm.sources.base import COEFFICIENTS, AeroSource
from saccon_fdm.store.sqlite_store import SampleStore
from saccon_fdm.surrogate.envelope import TableSpace
from saccon_fdm.surrogate.fit import fit_space, load_space_samples, usable_kriging_settings
from saccon_fdm.surrogate.infill import CRITERIA, select_batch
from saccon_fdm.surrogate.kriging import Kriging, KrigingSettings
from saccon_fdm.surrogate.validation import leave_one_out

__all__ = [
    "AdaptiveSettings",
    "RoundReport",
    "AdaptiveResult",
    "fit_space",
    "load_space_samples",
    "run_adaptive_sampling",
    "usable_kriging_settings",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class AdaptiveSettings:
    """Settings of adaptive sampling in one table space.

    Parameters
    ----------
    budget : int
        Most samples (done or failed) the space may hold, existing ones included (thesis: 80
        for [M, alpha, beta], 25 for [M, alpha, delta_ail]).
    batch_size : int
        Points per round (so a parallel campaign computes several at once).
    tolerance : float
        Stop when every coefficient's LOO RMS over its sample range is at most this [-]
        (checked from the second round on).
    criterion : str
        ``"mse"``, ``"ei"`` or ``"mse+ei"`` (see :mod:`saccon_fdm.surrogate.infill`).
    ei_weight : float
        Weight of the EI in ``"mse+ei"``.
    initial : str
        ``"corners"`` (2^d points) or ``"corners+faces"`` (2^d + 2d points).
    n_candidates : int
        Size of the scrambled Sobol candidate set (a power of 2).
    candidate_grid : tuple of tuples, optional
        Breakpoints of each space variable (table units); when given, the candidates are the
        grid points instead of a Sobol set (samples then sit on table entries, and a source
        that caches per Mach number sees only the Mach breakpoints).
    min_distance : float
        Smallest distance between samples in the unit cube.
    coefficients : tuple of str
        Outputs modelled and reported.
    kriging : KrigingSettings
        Regression, correlation (thesis: Gaussian, second order).
    seed : int
        Seed of the candidate set.
    """

    budget: int = setting(lo=1, integer=True)
    batch_size: int = setting(4, lo=1, integer=True)
    tolerance: float = setting(0.0, lo=0.0)
    criterion: str = "mse+ei"
    ei_weight: float = 0.5
    initial: str = "corners"
    n_candidates: int = setting(1024, lo=1, integer=True)
    min_distance: float = 0.02
    coefficients: tuple[str, ...] = COEFFICIENTS
    kriging: KrigingSettings = field(default_factory=KrigingSettings)
    seed: int = 0
    candidate_grid: tuple[tuple[float, ...], ...] | None = None

    def __post_init__(self) -> None:
        if self.candidate_grid is not None:
            grid = tuple(tuple(float(v) for v in axis) for axis in self.candidate_grid)
            if any(len(axis) < 2 for axis in grid):
                raise SettingsError(f"AdaptiveSettings.candidate_grid = {self.candidate_grid!r}: every axis needs at "
                                    "least 2 breakpoints")
            object.__setattr__(self, "candidate_grid", grid)
        check_fields(self, "AdaptiveSettings")
        if self.n_candidates & (self.n_candidates - 1):
            raise SettingsError(f"AdaptiveSettings.n_candidates = {self.n_candidates}: must be a power of 2 "
                                "(Sobol set)")
        if self.criterion not in CRITERIA:
            raise KeyError(f"AdaptiveSettings.criterion = {self.criterion!r}: valid: {sorted(CRITERIA)}")
        if self.initial not in ("corners", "corners+faces"):
            raise KeyError(f"AdaptiveSettings.initial = {self.initial!r}: valid: ['corners', 'corners+faces']")
        unknown = [c for c in self.coefficients if c not in COEFFICIENTS]
        if unknown:
            raise KeyError(f"AdaptiveSettings.coefficients: unknown {unknown}; valid: {list(COEFFICIENTS)}")


@dataclass(frozen=True)
class RoundReport:
    """What one round saw and did.

    ``loo`` maps coefficient -> {"rms", "max_abs", "normalised_rms"}; ``proposed`` are the
    points chosen this round (table units, shape (b, d)); ``regression`` is the order used.
    """

    round: int
    n_samples: int
    n_failed: int
    loo: dict
    max_normalised_rms: float
    regression: str
    proposed: np.ndarray
    scores: np.ndarray
    elapsed_s: float

    def as_dict(self) -> dict:
        """The report as a JSON-ready dict."""
        return {"round": self.round, "n_samples": self.n_samples, "n_failed": self.n_failed, "loo": self.loo,
                "max_normalised_rms": self.max_normalised_rms, "regression": self.regression,
                "proposed": self.proposed.tolist(), "elapsed_s": self.elapsed_s}


@dataclass
class AdaptiveResult:
    """Outcome of :func:`run_adaptive_sampling`: the last model, the rounds and why it stopped."""

    space: TableSpace
    model: Kriging | None
    rounds: list[RoundReport]
    stop_reason: str
    X: np.ndarray
    Y: np.ndarray
    sample_ids: list[int]


def run_adaptive_sampling(
    source: AeroSource,
    store: SampleStore | str | Path,
    space: TableSpace,
    settings: AdaptiveSettings,
    *,
    campaign: CampaignSettings | None = None,
    executor: Executor | ExecutorSettings | None = None,
    progress: Callable[[CampaignProgress], None] | None = None,
    on_round: Callable[[RoundReport], None] | None = None,
) -> AdaptiveResult:
    """Sample ``space`` adaptively with ``source`` until the tolerance or the budget.

    Parameters
    ----------
    source : AeroSource
    store : SampleStore or path
    space : TableSpace
        :data:`~saccon_fdm.surrogate.envelope.BASELINE_SPACE` or ``CONTROL_SPACE``.
    settings : AdaptiveSettings
    campaign : CampaignSettings, optional
        Configuration, level and batch size of the sample evaluations.
    executor : Executor or ExecutorSettings, optional
        Opened once for all rounds (default 2 local processes).
    progress : callable, optional
        Per-sample progress (see :func:`~saccon_fdm.campaign.run_campaign`).
    on_round : callable, optional
        Called with each :class:`RoundReport` (the CLI prints it).

    Returns
    -------
    AdaptiveResult
    """
    if not isinstance(settings, AdaptiveSettings):
        raise TypeError(f"run_adaptive_sampling: settings must be AdaptiveSettings, got {type(settings).__name__}")
    campaign = campaign or CampaignSettings(batch_size=settings.batch_size, label=f"adaptive-{space.name}")
    own_store = not isinstance(store, SampleStore)
    store = SampleStore(store) if own_store else store
    try:
        if isinstance(executor, Executor):
            return _loop(source, store, space, settings, campaign, executor, progress, on_round)
        with open_executor(executor if isinstance(executor, ExecutorSettings) else ExecutorSettings()) as ex:
            return _loop(source, store, space, settings, campaign, ex, progress, on_round)
    finally:
        if own_store:
            store.close()


def _loop(source, store, space, settings, campaign, executor, progress, on_round) -> AdaptiveResult:
    def load():
        return load_space_samples(store, space, source=source.name, configuration=campaign.configuration,
                                  level=campaign.level, coefficients=settings.coefficients)

    def compute(points):
        inputs = space.sample_inputs(points, source=source.name, fidelity=source.fidelity,
                                     configuration=campaign.configuration, level=campaign.level)
        run_campaign(source, inputs, store, settings=campaign, executor=executor, progress=progress)

    # 1. initial design at the limits of the envelope (samples already in the store are kept)
    initial = space.corners() if settings.initial == "corners" else np.vstack([space.corners(), space.face_centres()])
    X, Y, ids, failed = load()
    room = settings.budget - len(X) - len(failed)
    have = space.to_unit(np.vstack([X, failed])) if len(X) + len(failed) else np.empty((0, space.n_dim))
    missing = [p for p in initial if not len(have) or np.min(np.linalg.norm(have - space.to_unit(p), axis=1)) > 1e-9]
    if missing and room > 0:
        compute(np.array(missing[:room]))
    # 2. rounds
    if settings.candidate_grid is not None:
        if len(settings.candidate_grid) != space.n_dim:
            raise ValueError(
                f"candidate_grid has {len(settings.candidate_grid)} axes, space {space.name} has {space.n_dim}"
            )
        grids = np.meshgrid(*[np.asarray(a) for a in settings.candidate_grid], indexing="ij")
        candidates = np.column_stack([g.ravel() for g in grids])
        candidates = candidates[space.contains(candidates)]
    else:
        U = qmc.Sobol(space.n_dim, scramble=True, seed=settings.seed).random(settings.n_candidates)
        candidates = space.from_unit(U)
    rounds: list[RoundReport] = []
    model = None
    while True:
        t0 = time.perf_counter()
        X, Y, ids, failed = load()
        n_used = len(X) + len(failed)
        if len(X) < 3:
            reason = f"too few finished samples to fit ({len(X)})"
            break
        model = fit_space(X, Y, space, settings.kriging)
        loo = leave_one_out(model, settings.coefficients)
        worst = float(np.max(loo.normalised_rms))
        room = settings.budget - n_used
        # the tolerance is trusted only after one adaptive round: LOO on the corners alone is
        # blind (each corner has a twin that differs only in a variable the output ignores)
        if worst <= settings.tolerance and len(rounds) >= 1:
            reason, proposed, scores = (
                f"tolerance reached (max normalised LOO RMS {worst:.3g} <= {settings.tolerance})",
                None,
                None,
            )
        elif room <= 0:
            reason, proposed, scores = f"budget spent ({n_used} of {settings.budget})", None, None
        else:
            reason = None
            proposed, scores = select_batch(
                model,
                candidates,
                min(settings.batch_size, room),
                criterion=settings.criterion,
                ei_weight=settings.ei_weight,
                min_distance=settings.min_distance,
                exclude=failed,
            )
        report = RoundReport(len(rounds), len(X), len(failed), loo.as_dict(), worst, model.settings.regression,
                             proposed if proposed is not None else np.empty((0, space.n_dim)),
                             scores if scores is not None else np.empty(0), time.perf_counter() - t0)
        rounds.append(report)
        log.info(
            "adaptive %s round %d: %d samples, max normalised LOO RMS %.3g", space.name, report.round, len(X), worst
        )
        if on_round is not None:
            on_round(report)
        if reason is not None:
            break
        if len(proposed) == 0:
            reason = "no candidate left farther than min_distance from the samples"
            break
        compute(proposed)
    log.info("adaptive %s stopped: %s", space.name, reason)
    return AdaptiveResult(space, model, rounds, reason, X, Y, ids)
