"""The fused campaign: dense vortex-lattice samples, few RANS samples placed adaptively, and
multi-fidelity Kriging of both in each of the thesis's two table spaces.

``saccon-fdm campaign run --source rans --low-fidelity vlm --budget N --store PATH`` maps onto
:func:`run_fused_campaign`.  In each space ([M, alpha, beta] and [M, alpha, delta_ail], thesis
Eq. 3.47, envelope of :mod:`saccon_fdm.surrogate.envelope`):

1. Low fidelity: the vortex lattice on a regular grid of the space (``low_grid`` points per
   axis), into the store.
2. Hold-out: ``holdout`` direct high-fidelity samples at scrambled-Sobol points (seeded),
   labelled ``campaign = "holdout-<space>"``; they are never fitted, only compared with.
3. Initial high-fidelity design: the box corners (or, when the budget of the space leaves no
   room for an adaptive round after them, a seeded subset of at least 3 corners).
4. Rounds: fit the fused model (:class:`~saccon_fdm.surrogate.multifidelity.MultiFidelityKriging`,
   SMT MFK: low-fidelity trend scaled by rho plus a Kriging of the difference) on the converged
   high-fidelity samples, score the candidates by the fused model's MSE and expected
   improvement (:func:`~saccon_fdm.surrogate.infill.infill_score`, ``"mse+ei"``), take the
   ``batch_size`` best at least ``min_distance`` apart (unit cube) and away from every sample,
   hold-out and failed point, compute them, and repeat until the space's budget is spent.
   (The batch is chosen by score with that exclusion distance and no Kriging believer: SMT's
   MFK offers no refit with fixed hyperparameters.)
5. Accuracy report after every round (and rebuilt from the store by :func:`accuracy_report`):
   on the hold-out samples, the RMS and largest error of each coefficient for (a) the fused
   model, (b) Kriging of the high-fidelity samples alone, (c) the vortex lattice alone,
   against the number of high-fidelity samples fitted.

Non-converged high-fidelity samples (stored ``done`` with ``converged = 0``) and failed ones are
not fitted; they count against the budget, new points keep away from them, and the report
lists them.  Everything is read back from the store each round: a killed campaign resumes where
it stopped (a running RANS sample from its checkpoint, :mod:`saccon_fdm.rans.source`).
"""
from __future__ import annotations

import logging
import math
import time
from concurrent.futures import Executor
from dataclasses import asdict, dataclass, field
from typing import Callable

import numpy as np
from scipy.stats import qmc

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.campaign.runner import CampaignSettings, run_campaign
from saccon_fdm.sources.base import COEFFICIENTS, AeroSource
from saccon_fdm.store.sqlite_store import SampleStore
from saccon_fdm.surrogate.envelope import BASELINE_SPACE, CONTROL_SPACE, TableSpace
from saccon_fdm.surrogate.fit import fit_space
from saccon_fdm.surrogate.infill import infill_score
from saccon_fdm.surrogate.kriging import KrigingSettings
from saccon_fdm.surrogate.samples import HOLDOUT, excluded_rows, holdout_errors, load_samples, regular_grid
from saccon_fdm.surrogate.tables import fit_fused_space

__all__ = ["FusedSettings", "FusedProgress", "run_fused_campaign", "accuracy_report", "load_samples", "HOLDOUT",
           "fused_source_from_store"]

log = logging.getLogger(__name__)

SPACES = (BASELINE_SPACE, CONTROL_SPACE)


@dataclass(frozen=True)
class FusedSettings:
    """Settings of a fused campaign.

    Parameters
    ----------
    budget : dict
        High-fidelity samples fitted per space (``{"baseline": 80, "control": 25}`` is the
        thesis's RANS budget), hold-out samples not included.
    holdout : int
        Hold-out high-fidelity samples per space (the issue's >= 8 over both: 4 each).
    low_grid : tuple of int
        Low-fidelity grid points per axis of a space (M, alpha, third variable).
    batch_size : int
        High-fidelity samples per round.
    criterion, ei_weight
        Infill criterion (see :func:`~saccon_fdm.surrogate.infill.infill_score`).
    n_candidates : int
        Scrambled Sobol candidates per space (power of 2).
    min_distance : float
        Smallest unit-cube distance of a new point to any other.
    kriging : KrigingSettings
    seed : int
    """

    budget: dict = field(default_factory=lambda: {"baseline": 80, "control": 25})
    holdout: int = setting(4, lo=0, integer=True, doc="hold-out high-fidelity samples per space")
    low_grid: tuple = (3, 19, 7)
    batch_size: int = setting(2, lo=1, integer=True, doc="high-fidelity samples per round")
    criterion: str = "mse+ei"
    ei_weight: float = 0.5
    n_candidates: int = setting(512, lo=1, integer=True, doc="Sobol candidates per space")
    min_distance: float = 0.05
    kriging: KrigingSettings = field(default_factory=KrigingSettings)
    seed: int = 0

    def __post_init__(self) -> None:
        unknown = sorted(set(self.budget) - {s.name for s in SPACES})
        if unknown or not self.budget:
            raise SettingsError(f"FusedSettings.budget = {self.budget!r}: keys must be among ['baseline', 'control']")
        for k, v in self.budget.items():
            if isinstance(v, bool) or not isinstance(v, int) or v < 3:
                raise SettingsError(f"FusedSettings.budget[{k!r}] = {v!r}: must be an integer >= 3")
        check_fields(self, "FusedSettings")
        if len(self.low_grid) != 3 or any(int(n) != n or n < 2 for n in self.low_grid):
            raise SettingsError(f"FusedSettings.low_grid = {self.low_grid!r}: three integers >= 2")

    def as_dict(self) -> dict:
        """The settings as a JSON-ready dict (Kriging settings included)."""
        out = asdict(self)
        out["kriging"] = self.kriging.as_dict()
        return out


@dataclass(frozen=True)
class FusedProgress:
    """Progress of the high-fidelity part: samples finished of the total asked for, ETA [s]."""

    space: str
    n_finished: int
    n_total: int
    elapsed_s: float
    eta_s: float | None
    last_status: str


def _sobol(space: TableSpace, n: int, seed: int) -> np.ndarray:
    if n == 0:
        return np.empty((0, space.n_dim))
    m = max(1, int(math.ceil(math.log2(max(n, 2)))))
    return space.from_unit(qmc.Sobol(space.n_dim, scramble=True, seed=seed).random_base2(m)[:n])


def _fit_models(fit, low, space, kriging):
    """(fused model or None, high-only model or None) on the current samples."""
    X, Y, _ = fit
    XL, YL, _ = low
    fused = high = None
    if len(X) >= 3 and len(XL) >= 3:
        try:
            fused = fit_fused_space(XL, YL, X, Y, space, kriging)
        except ValueError as e:
            log.info("%s: fused model not fitted yet (%s)", space.name, e)
    if len(X) >= 2:
        try:
            high = fit_space(X, Y, space, kriging)
        except ValueError as e:
            log.info("%s: high-fidelity Kriging not fitted yet (%s)", space.name, e)
    return fused, high


def accuracy_report(store: SampleStore, *, high_source: str, low_source: str, configuration: str, high_level: int,
                    low_level: int = 0, low: AeroSource | None = None, kriging: KrigingSettings | None = None,
                    spaces=SPACES) -> dict:
    """Hold-out errors of the fused, high-only and low-fidelity models on the store's samples.

    ``low`` evaluates the low-fidelity source at the hold-out points (default: the registered
    source of that name).  Returns a JSON-serialisable dict per space with the sample counts,
    the errors of each model (None where it cannot be fitted yet) and the excluded samples.
    """
    from saccon_fdm.sources.registry import make_source

    low = low or make_source(low_source, configuration=configuration)
    out = {"high_source": high_source, "low_source": low_source, "spaces": {}}
    for space in spaces:
        out["spaces"][space.name] = _space_report(store, space, high_source, low_source, configuration, high_level,
                                                  low_level, low, kriging)[0]
    return out


def _space_report(store, space, high_source, low_source, configuration, high_level, low_level, low, kriging):
    """(report entry of one space, fused model or None)."""
    from saccon_fdm.store.records import conditions_from_inputs

    hi = load_samples(store, space, source=high_source, configuration=configuration, level=high_level)
    lo = load_samples(store, space, source=low_source, configuration=configuration, level=low_level)
    Xh, Yh, _ = hi["holdout"]
    fused, high = _fit_models(hi["fit"], lo["fit"], space, kriging)
    entry = {"n_high": len(hi["fit"][0]), "n_low": len(lo["fit"][0]), "n_holdout": len(Xh),
             "fused": None, "high_only": None, "low_only": None, "excluded": excluded_rows(hi["excluded"], space)}
    if len(Xh):
        if fused is not None:
            entry["fused"] = holdout_errors(fused.predict(Xh), Yh)
        if high is not None:
            entry["high_only"] = holdout_errors(high.predict(Xh), Yh)
        inputs = space.sample_inputs(Xh, source=low_source, fidelity="low", configuration=configuration)
        pred = low.evaluate(conditions_from_inputs(inputs)).as_dict()
        entry["low_only"] = holdout_errors(np.column_stack([pred[c] for c in COEFFICIENTS]), Yh)
    return entry, fused


def run_fused_campaign(high: AeroSource, low: AeroSource, store: SampleStore, settings: FusedSettings, *,
                       configuration: str = "sle", high_level: int = 1, low_level: int = 0,
                       executor: Executor | None = None, progress: Callable[[FusedProgress], None] | None = None,
                       on_round: Callable[[str, dict], None] | None = None) -> dict:
    """Run (or resume) the fused campaign (see the module docstring).

    Parameters
    ----------
    high, low : AeroSource
        High-fidelity source (``"rans"``) and low-fidelity source (``"vlm"``).
    store : SampleStore
    settings : FusedSettings
    configuration, high_level, low_level
        Labels of the store rows.
    executor : Executor, optional
        Where the samples run (default: run_campaign's two local processes).
    progress : callable, optional
        :class:`FusedProgress` after every high-fidelity sample.
    on_round : callable, optional
        ``on_round(space_name, report_of_the_space)`` after every round.

    Returns
    -------
    dict
        The :func:`accuracy_report` of the final state plus ``"history"`` (one entry per round:
        space, number of high-fidelity samples, errors) and the settings.
    """
    t0 = time.perf_counter()
    history, last = [], {}
    total = sum(settings.budget.values()) + settings.holdout * len(settings.budget)
    state = {"finished_before": None}

    def count_high():
        df = store.to_dataframe(source=high.name, configuration=configuration, level=high_level)
        return int(df.status.isin(["done", "failed"]).sum())

    state["finished_before"] = count_high()

    def compute(source, points, space, level, label):
        if not len(points):
            return
        inputs = space.sample_inputs(points, source=source.name, fidelity=source.fidelity,
                                     configuration=configuration, level=level)
        camp = CampaignSettings(configuration=configuration, level=level, batch_size=1 if source is high else 64,
                                label=label)

        def tick(p):
            if progress is None or source is not high:
                return
            done_now = count_high()
            ran = done_now - state["finished_before"]
            elapsed = time.perf_counter() - t0
            left = max(0, total - done_now)
            progress(FusedProgress(space.name, done_now, total, elapsed, elapsed / ran * left if ran > 0 else None,
                                   p.status))

        run_campaign(source, inputs, store, settings=camp, executor=executor, progress=tick)

    for k, space in enumerate(SPACES):
        if space.name not in settings.budget:
            continue
        budget = settings.budget[space.name]
        # 1. low fidelity, dense
        compute(low, regular_grid(space, settings.low_grid), space, low_level, f"low-{space.name}")
        # 2. hold-out
        hold_pts = _sobol(space, settings.holdout, settings.seed + 101 + k)
        compute(high, hold_pts, space, high_level, HOLDOUT + space.name)
        # 3. initial design
        corners = space.corners()
        if budget < len(corners) + settings.batch_size:      # leave room for at least one adaptive round
            n_init = max(3, budget - settings.batch_size)
            corners = corners[np.random.default_rng(settings.seed + k).choice(len(corners), n_init, replace=False)]
        hi = load_samples(store, space, source=high.name, configuration=configuration, level=high_level)
        n_used = len(hi["fit"][0]) + int((hi["excluded"].campaign != HOLDOUT + space.name).sum())
        have = np.vstack([hi["fit"][0], hi["excluded"][list(space.variables)].to_numpy(dtype=float)])
        missing = [
            p
            for p in corners
            if not len(have) or np.min(np.linalg.norm(space.to_unit(have) - space.to_unit(p), axis=1)) > 1e-9
        ]
        compute(high, np.array(missing[:max(0, budget - n_used)]), space, high_level, f"fused-{space.name}")
        candidates = space.from_unit(
            qmc.Sobol(space.n_dim, scramble=True, seed=settings.seed + k).random(settings.n_candidates)
        )
        # samples of a killed run that were queued or running: compute them first
        _resume_queued(store, high, space, configuration, high_level, executor)
        # 4. rounds
        while True:
            hi = load_samples(store, space, source=high.name, configuration=configuration, level=high_level)
            others = hi["excluded"][hi["excluded"].campaign != HOLDOUT + space.name]
            n_used = len(hi["fit"][0]) + len(others)
            report, fused = _space_report(store, space, high.name, low.name, configuration, high_level, low_level,
                                          low, settings.kriging)
            last[space.name] = report
            history.append({"space": space.name, "n_high": report["n_high"], "fused": report["fused"],
                            "high_only": report["high_only"], "low_only": report["low_only"]})
            if on_round is not None:
                on_round(space.name, report)
            room = budget - n_used
            if room <= 0:
                break
            if fused is None:
                log.warning(
                    "%s: no fused model from %d samples; placing by distance only", space.name, len(hi["fit"][0])
                )
            pts = _select(fused, candidates, space, np.vstack([hi["fit"][0], hi["holdout"][0],
                                                              hi["excluded"][list(space.variables)].to_numpy(dtype=float)]),
                          min(settings.batch_size, room), settings)
            if not len(pts):
                log.warning("%s: no candidate left %g from the samples; stopping", space.name, settings.min_distance)
                break
            compute(high, pts, space, high_level, f"fused-{space.name}")
    final = {"high_source": high.name, "low_source": low.name, "spaces": last}
    final.update(history=history, settings=settings.as_dict(), configuration=configuration, high_level=high_level,
                 elapsed_s=time.perf_counter() - t0, counts=store.counts())
    return final


def _resume_queued(store, high, space, configuration, level, executor) -> None:
    df = space.select(store.to_dataframe(source=high.name, configuration=configuration, level=level))
    queued = df[df.status.isin(["pending", "running"])]
    for label, group in queued.groupby("campaign", dropna=False):
        samples = [s.inputs for s in store.get(group.id.astype(int).tolist())]
        log.info("%s: %d queued samples of an earlier run", space.name, len(samples))
        run_campaign(high, samples, store, executor=executor,
                     settings=CampaignSettings(configuration=configuration, level=level, batch_size=1,
                                               label=None if label != label else label))


def _select(model, candidates, space, taken, n, settings) -> np.ndarray:
    """The ``n`` best candidates by the infill score, ``min_distance`` apart and from ``taken``."""
    unit = space.to_unit(candidates)
    near = space.to_unit(taken) if len(taken) else np.empty((0, space.n_dim))
    if model is not None:
        score = infill_score(model, candidates, settings.criterion, settings.ei_weight)
    else:                                   # farthest from the samples
        score = np.min(np.linalg.norm(unit[:, None] - near[None], axis=2), axis=1) if len(near) else np.ones(len(unit))
    picks = []
    for i in np.argsort(-score):
        pts = np.vstack([near] + [unit[j][None] for j in picks]) if (len(near) or picks) else np.empty((0, space.n_dim))
        if len(pts) and np.min(np.linalg.norm(pts - unit[i], axis=1)) < settings.min_distance:
            continue
        picks.append(int(i))
        if len(picks) == n:
            break
    return candidates[picks]


def fused_source_from_store(store: SampleStore, *, high_source: str = "rans", low_source: str = "vlm",
                            configuration: str = "sle", high_level: int = 1, low_level: int = 0,
                            kriging: KrigingSettings | None = None, rate_source: AeroSource | None = None):
    """The fused tables of a campaign store as a :class:`~saccon_fdm.surrogate.tables.KrigingSource`
    (fidelity ``"fused"``): each space's MFK on the converged, non-hold-out high-fidelity samples
    and the low-fidelity samples, the hold-out samples left out as in the accuracy report.
    """
    from saccon_fdm.surrogate.tables import KrigingSource, SpaceFit

    fits = {}
    for space in SPACES:
        hi = load_samples(store, space, source=high_source, configuration=configuration, level=high_level)
        lo = load_samples(store, space, source=low_source, configuration=configuration, level=low_level)
        fused, _ = _fit_models(hi["fit"], lo["fit"], space, kriging)
        if fused is None:
            raise ValueError(f"fused_source_from_store: the {space.name} space has {len(hi['fit'][0])} converged "
                             f"{high_source!r} and {len(lo['fit'][0])} {low_source!r} samples: too few to fuse; "
                             f"run the campaign first")
        X, Y, ids = hi["fit"]
        fits[space.name] = SpaceFit(space, fused, tuple(ids), X, Y, tuple(lo["fit"][2]), source=high_source,
                                    low_source=low_source)
    return KrigingSource(fits, fidelity="fused", rate_source=rate_source)
